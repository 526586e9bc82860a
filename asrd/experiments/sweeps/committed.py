"""What the committed results hold: every sweep folder under ``results/<artefact>/<budget>/sweep``.

Runs are identified by the hash of their configuration (``asrd.experiments.sweeps.grid``), so a run that
two artefacts share (Figure 4 at goal tolerance × 1 and Table 1's UR5Reacher cells, say) is found
wherever it was committed. ``coverage`` tells, for a plan, which runs these folders already hold
and how the missing ones would be grouped into trainer processes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from asrd import runs
from asrd.experiments.sweeps import grid, store
from asrd.experiments.sweeps.spec import Spec


PROGRESS = "progress"  # results/progress/<name>/sweep: snapshots of unfinished runs, not results


def committed_sweeps(results_dir: Path = Path("results")) -> list[Path]:
    """Every archived sweep folder under ``results_dir`` (those with a ``procs/`` folder), except the
    progress snapshots under ``results_dir/progress``."""
    return sorted(p for p in Path(results_dir).glob("*/*/sweep")
                  if store.procs_dir(p).is_dir() and p.parent.parent.name != PROGRESS)


@dataclass(frozen=True)
class Coverage:
    """The runs of a plan that the given sweep folders hold finished, and the rest."""

    plan: grid.Plan
    done: tuple[grid.Run, ...]
    missing: tuple[grid.Run, ...]
    # finished runs whose member stopped before its budget (a non-finite loss, say): their cells are
    # not complete until they are trained again (paper/campaign.sh does not reuse their processes)
    stopped: tuple[grid.Run, ...] = ()

    @property
    def missing_processes(self) -> list[grid.Process]:
        return grid.group(list(self.missing), self.plan.budget)

    @property
    def done_agent_env_steps(self) -> int:
        return sum(r.steps for r in self.done)

    @property
    def missing_agent_env_steps(self) -> int:
        return sum(r.steps for r in self.missing)


def coverage(plan: grid.Plan, sweep_dirs: Sequence[Path]) -> Coverage:
    """Which runs of ``plan`` are finished in ``sweep_dirs``; a finished run whose files do not read
    back raises ``RunFolderError`` naming the file."""
    index = store.scan_all(sweep_dirs)
    done = tuple(r for r in plan.runs if r.run_id in index and index[r.run_id].proc.finished)
    ids = {r.run_id for r in done}
    statuses: dict[Path, list] = {}
    stopped = []
    for r in done:
        loc = index[r.run_id]
        if loc.proc.path not in statuses:
            statuses[loc.proc.path] = runs.read_summary(loc.proc.path).get("member_status", [])
        member_status = statuses[loc.proc.path]
        if loc.index < len(member_status) and member_status[loc.index].get("status") == "stopped":
            stopped.append(r)
    return Coverage(plan, done, tuple(r for r in plan.runs if r.run_id not in ids), tuple(stopped))


def most_complete_budget(spec: Spec, sweep_dirs: Sequence[Path]) -> str | None:
    """The budget of ``spec`` whose finished runs in ``sweep_dirs`` hold the most agent-env-steps.

    Ties go to the budget with more runs finished, then to the spec's order. None if no budget
    has a finished run.
    """
    best: tuple[int, int] = (0, 0)
    name = None
    for budget_name in spec.budget_names:
        cov = coverage(grid.expand(spec, spec.budget(budget_name)), sweep_dirs)
        score = (cov.done_agent_env_steps, len(cov.done))
        if score > best:
            best, name = score, budget_name
    return name
