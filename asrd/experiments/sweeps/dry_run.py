"""What ``asrd sweep --dry-run`` shows, computed: a plan against its sweep folder, run nothing.

``dry_run`` classifies the plan's runs against the folder (``sweep.assess``: done, failed, to
resume, new), estimates each process's peak memory (``memory.of_process``), and gives the cells of
its tables as text: one row per process (with the member axes that vary in it, and its seeds
where there are several), per unfinished process (how far it has trained, ``process_progress``),
per run (only where asked), and per budget of the spec (its runs, processes and agent-env-steps).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from asrd.experiments.sweeps import grid, memory
from asrd.experiments.sweeps import sweep as sweep_mod
from asrd.experiments.sweeps.budgets import MEMBER_AXES
from asrd.experiments.sweeps.progress import process_progress, steps_text

Row = tuple[str, ...]


@dataclass(frozen=True)
class DryRun:
    """A plan against its sweep folder: the folder's state, each process's expected peak memory in
    bytes (in the plan's order), and the rows of the tables of processes, unfinished processes,
    runs (None unless asked for) and budgets."""

    state: sweep_mod.SweepState
    peak_bytes: tuple[int, ...]
    processes: tuple[Row, ...]
    unfinished: tuple[Row, ...]
    runs: tuple[Row, ...] | None
    budgets: tuple[Row, ...]


def member_axes_text(process: grid.Process) -> str:
    """``axis=v1,v2`` for every member axis of the process (its seeds only where it has several)."""
    axes = []
    for axis in ("seed",) + MEMBER_AXES:
        values = sorted({repr(r.member[axis]) for r in process.runs})
        if len(values) > 1 or axis != "seed":
            axes.append(f"{axis}={','.join(values)}")
    return " ".join(axes)


def dry_run(plan: grid.Plan, sweep_dir: Path, list_runs: bool = False) -> DryRun:
    """The dry run of ``plan`` into ``sweep_dir`` (reads only); with ``list_runs``, one row per run."""
    state = sweep_mod.assess(plan, sweep_dir)
    peaks = tuple(memory.of_process(p.env, p.algo, p.overrides, len(p.runs)).peak_bytes for p in plan.processes)
    processes = tuple((p.process_id, p.env, p.algo, str(len(p.runs)), steps_text(p.steps), memory.format_size(peak),
                       member_axes_text(p)) for p, peak in zip(plan.processes, peaks))
    unfinished = tuple((rec.process_id, str(len(rec.run_ids)),
                        *process_progress(rec.path, int(rec.manifest["steps"]), len(rec.run_ids)))
                       for rec in state.to_run)
    run_rows = tuple((r.run_id, r.env, r.algo, str(r.seed),
                      *(f"{v:g}" if isinstance(v, float) else str(v) for v in (r.member[a] for a in MEMBER_AXES)),
                      steps_text(r.steps)) for r in plan.runs) if list_runs else None
    budgets = []
    for name in plan.spec.budget_names:
        budget = plan.spec.budget(name)
        expanded = grid.expand(plan.spec, budget)
        budgets.append((name, str(len(expanded.runs)), str(len(expanded.processes)),
                        f"{expanded.agent_env_steps:,}", budget.describe()))
    return DryRun(state, peaks, processes, unfinished, run_rows, tuple(budgets))
