"""What ``asrd sweep --dry-run`` shows, computed: a plan against its sweep folder, run nothing.

``dry_run`` classifies the plan's runs against the folder (``sweep.assess``: done, failed, to
resume, new), estimates each process's peak memory (``memory.of_process``), and gives the cells of
its tables as text: one row per process (with the member axes that vary in it, and its seeds
where there are several), per unfinished process (how far it has trained, ``process_progress``),
per run (only where asked), and per budget of the spec (its runs, processes and agent-env-steps).

``to_finish`` is what the plan still needs here: each unfinished process's wall time left at its
pace so far, and for a process that has not trained yet (started or new) an estimate from the
whole-run speed of its env and algorithm (``cost.combined``: committed runs and this folder's
finished ones, else the benchmark's scaled to whole runs), summed and scheduled on ``jobs`` cores.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from asrd.experiments.sweeps import cost, grid, memory, store
from asrd.experiments.sweeps import sweep as sweep_mod
from asrd.experiments.sweeps.budgets import MEMBER_AXES
from asrd.experiments.sweeps.committed import committed_sweeps
from asrd.experiments.sweeps.progress import progress_row, read_progress, steps_text

Row = tuple[str, ...]


@dataclass(frozen=True)
class ToFinish:
    """What the unfinished and new processes of a plan still need: how many there are, how many of
    them are estimated (not trained yet), the core-seconds in all and the wall seconds on ``jobs``
    cores (None where a process's env and algorithm have no measured speed), and the factor the
    benchmark's speeds were scaled by (None: not used or not known)."""

    processes: int
    estimated: int
    core_seconds: float | None
    seconds_on_jobs: float | None
    jobs: int
    calibration: float | None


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
    to_finish: ToFinish


def member_axes_text(process: grid.Process) -> str:
    """``axis=v1,v2`` for every member axis of the process (its seeds only where it has several)."""
    axes = []
    for axis in ("seed",) + MEMBER_AXES:
        values = sorted({repr(r.member[axis]) for r in process.runs})
        if len(values) > 1 or axis != "seed":
            axes.append(f"{axis}={','.join(values)}")
    return " ".join(axes)


def whole_run_speeds(sweep_dir: Path, results_dir: Path) -> tuple[cost.Speeds, float | None]:
    """The speeds ``cost.combined`` gives from the committed runs under ``results_dir``, the finished
    processes of ``sweep_dir`` and the benchmark table there, with the benchmark's scaling factor."""
    sources = committed_sweeps(results_dir)
    if store.procs_dir(sweep_dir).is_dir():
        sources.append(sweep_dir)
    benchmark = cost.measured_speeds(Path(results_dir) / "benchmarks" / "throughput.md")
    measured = cost.run_speeds(sources)
    return cost.combined(benchmark, measured), cost.calibration(benchmark, measured)


def dry_run(plan: grid.Plan, sweep_dir: Path, list_runs: bool = False, jobs: int = 1,
            results_dir: Path = Path("results")) -> DryRun:
    """The dry run of ``plan`` into ``sweep_dir`` (reads only); with ``list_runs``, one row per run;
    ``jobs`` cores for the time to finish, with speeds from ``results_dir``'s committed runs."""
    state = sweep_mod.assess(plan, sweep_dir)
    peaks = tuple(memory.of_process(p.env, p.algo, p.overrides, len(p.runs)).peak_bytes for p in plan.processes)
    processes = tuple((p.process_id, p.env, p.algo, str(len(p.runs)), steps_text(p.steps), memory.format_size(peak),
                       member_axes_text(p)) for p, peak in zip(plan.processes, peaks))
    speeds, factor = whole_run_speeds(sweep_dir, results_dir)
    unfinished, left, estimated = [], [], 0
    for rec in state.to_run:
        steps, members = int(rec.manifest["steps"]), len(rec.run_ids)
        progress = read_progress(rec.path, members)
        seconds = progress.seconds_left(steps)
        estimate = None
        if seconds is None:
            estimate = cost.seconds_for(rec.manifest["env"], rec.manifest["algo"], members, steps, speeds)
            seconds, estimated = estimate, estimated + 1
        left.append(seconds)
        unfinished.append((rec.process_id, str(members), *progress_row(progress, steps, estimate)))
    left += [cost.process_seconds(p, speeds) for p in state.new]
    estimated += len(state.new)
    known = None if any(s is None for s in left) else [float(s) for s in left if s is not None]
    to_finish = ToFinish(len(left), estimated, None if known is None else sum(known),
                         None if known is None else cost.schedule_seconds(known, jobs), jobs,
                         factor if estimated else None)
    run_rows = tuple((r.run_id, r.env, r.algo, str(r.seed),
                      *(f"{v:g}" if isinstance(v, float) else str(v) for v in (r.member[a] for a in MEMBER_AXES)),
                      steps_text(r.steps)) for r in plan.runs) if list_runs else None
    budgets = []
    for name in plan.spec.budget_names:
        budget = plan.spec.budget(name)
        expanded = grid.expand(plan.spec, budget)
        budgets.append((name, str(len(expanded.runs)), str(len(expanded.processes)),
                        f"{expanded.agent_env_steps:,}", budget.describe()))
    return DryRun(state, peaks, processes, tuple(unfinished), run_rows, tuple(budgets), to_finish)
