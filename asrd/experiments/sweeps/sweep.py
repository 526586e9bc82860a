"""Running a plan: skip finished runs, resume partial ones, start the rest, report progress.

Resume is the default. For every run of the plan the sweep folder is scanned (``store.scan``):
- a run in a finished process (``DONE``) is skipped and its files are not touched;
- a run in an unfinished process is resumed by re-running that same process (the trainer
  continues from its latest checkpoint), whatever grouping the current invocation would choose;
- a run in a failed process is reported and left alone unless ``retry_failed``;
- every other run is packed into new processes, whose manifests are written before any training.

A finished run whose files do not read back (``asrd.runs.check_run_folder``) stops the sweep
with ``RunFolderError`` before anything is written. A sweep holds the lock of the sweep folder
while it reads the folder and writes manifests, so two sweeps started on one folder at once (a
second terminal, a requeued job) never both create a process for the same run; the second then
finds the first one's processes and waits on their locks (``store.locked``), and a process
that is done by then is not trained again.
"""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from asrd import runs as asrd_runs
from asrd.device import Runtime
from asrd.experiments.sweeps import grid, store
from asrd.runs import RunFolderError, shown
from asrd.experiments.sweeps.backends import Checkpoints, LocalBackend, Outcome
from asrd.experiments.sweeps.slurm import SlurmBackend


@dataclass
class SweepState:
    """What a plan needs from a sweep folder right now."""

    done: list[str] = field(default_factory=list)            # run ids already finished
    failed: dict[str, store.ProcRecord] = field(default_factory=dict)  # run id -> failed process
    to_run: list[store.ProcRecord] = field(default_factory=list)       # processes to (re)start
    new: list[grid.Process] = field(default_factory=list)     # processes that do not exist yet

    def runs_in(self, procs: list[store.ProcRecord]) -> int:
        return sum(len(p.run_ids) for p in procs)


def assess(plan: grid.Plan, sweep_dir: Path, retry_failed: bool = False) -> SweepState:
    """Classify every run of the plan against the sweep folder (reads only; finished runs are checked)."""
    index = store.scan(sweep_dir)
    state = SweepState()
    to_run: dict[str, store.ProcRecord] = {}
    fresh: list[grid.Run] = []
    for run in plan.runs:
        loc = index.get(run.run_id)
        if loc is None:
            fresh.append(run)
        elif loc.proc.finished:
            state.done.append(run.run_id)
        elif loc.proc.failed and not retry_failed:
            state.failed[run.run_id] = loc.proc
        else:
            to_run[loc.proc.process_id] = loc.proc
    state.to_run = list(to_run.values())
    state.new = grid.group(fresh, plan.budget)
    return state


@dataclass
class SweepResult:
    total_runs: int
    done_runs: int
    failed: list[dict[str, Any]]
    seconds: float

    @property
    def ok(self) -> bool:
        return not self.failed and self.done_runs == self.total_runs


def read_sweep_info(sweep_dir: Path) -> dict[str, Any]:
    """``sweep.json`` (empty before the first sweep), checked; ``RunFolderError`` names it if it is bad."""
    path = Path(sweep_dir) / "sweep.json"
    if not path.exists():
        return {}
    info = asrd_runs.read_json(path)
    if not isinstance(info, dict):
        raise RunFolderError(path, f"garbled: expected a JSON object, got {shown(info)}")
    budgets = info.get("budgets", [])
    if not (isinstance(budgets, list) and all(isinstance(b, str) for b in budgets)):
        raise RunFolderError(path, f"budgets: expected a list of budget names, got {shown(budgets)}")
    if not isinstance(info.get("last_budget", ""), str):
        raise RunFolderError(path, f"last_budget: expected a budget name, got {shown(info['last_budget'])}")
    return info


def save_spec_copy(plan: grid.Plan, sweep_dir: Path, info: dict[str, Any]) -> None:
    """Keep the spec and the budgets swept into ``sweep_dir`` (``spec.yaml``; ``sweep.json``, from ``info``)."""
    target = sweep_dir / "spec.yaml"
    if plan.spec.path.resolve() != target.resolve():
        shutil.copyfile(plan.spec.path, target)
    budgets = [b for b in info.get("budgets", []) if b != plan.budget.name] + [plan.budget.name]
    info = {**info, "artefact": plan.spec.artefact, "spec": str(plan.spec.path), "budgets": budgets,
            "last_budget": plan.budget.name}
    asrd_runs.atomic_write_text(sweep_dir / "sweep.json", json.dumps(info, indent=2))


def last_budget(sweep_dir: Path) -> str | None:
    return read_sweep_info(sweep_dir).get("last_budget")


def run_sweep(plan: grid.Plan, sweep_dir: Path, jobs: int = 1, backend: str = "local",
              retry_failed: bool = False, console: Console | None = None,
              slurm_parameters: dict[str, Any] | None = None, runtime: Runtime | None = None,
              checkpoints: Checkpoints = (None, None)) -> SweepResult:
    """Bring every run of ``plan`` to DONE in ``sweep_dir``; failed trainings are recorded, not raised.
    Every process trains on ``runtime`` (``asrd.device.Runtime``; None: its folder's recorded one, else
    the CPU) and checkpoints as ``checkpoints`` says (every so many rounds, after so many minutes of wall
    time; None: as its configuration does); neither is part of a run's id.

    A sweep folder that does not read back raises ``RunFolderError`` before anything is written.
    Drivers on one folder plan (and with Slurm, submit) one at a time, under the folder's lock, so
    a second driver finds the first one's processes (and jobs) instead of making its own.
    """
    console = console or Console(stderr=True)
    t0 = time.time()
    sweep_dir = Path(sweep_dir)
    if backend not in ("local", "slurm"):
        raise ValueError(f"backend: expected local or slurm, got {backend!r}")
    sweep_dir.mkdir(parents=True, exist_ok=True)
    slurm = SlurmBackend(sweep_dir / "submitit", jobs, slurm_parameters or {}, say=console.print, runtime=runtime,
                         checkpoints=checkpoints) if backend == "slurm" else None
    with store.locked(sweep_dir / store.LOCK):
        info = read_sweep_info(sweep_dir)
        state = assess(plan, sweep_dir, retry_failed)
        save_spec_copy(plan, sweep_dir, info)
        records = list(state.to_run)
        for proc in state.new:
            records.append(store.write_manifest(sweep_dir, proc, plan.budget.name))
        for rec in records:
            store.clear_failure(rec.path)
        dirs = [str(rec.path) for rec in records]
        submitted = slurm.submit(dirs) if slurm else {}
    wanted = {r.run_id for r in plan.runs}
    members_of = {str(rec.path): sum(1 for rid in rec.run_ids if rid in wanted) for rec in records}
    total = len(plan.runs)
    done = len(state.done)
    failures: list[dict[str, Any]] = [
        {"process": rec.process_id, **rec.failure()} for rec in {id(p): p for p in state.failed.values()}.values()
    ]
    console.print(f"[bold]sweep[/] {plan.spec.artefact} ({plan.budget.describe()}): {total} runs, "
                  f"{done} done, {len(state.failed)} failed earlier, {sum(members_of.values())} to train "
                  f"in {len(records)} processes -> {sweep_dir}")
    for f in failures:
        console.print(f"[red]failed earlier[/] {f['process']}: {f.get('error')} (log: {f.get('log')}); "
                      "rerun with --retry-failed")
    running: set[str] = set()
    live = console.is_terminal
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                        TextColumn("ETA"), TimeRemainingColumn(), console=console, disable=not live)
    task = progress.add_task("", total=total, completed=done)
    counts = {"done": done, "failed": len(state.failed)}

    def describe() -> str:
        left = total - counts["done"] - counts["failed"]
        n_running = sum(members_of[d] for d in running)
        return (f"runs: [green]{counts['done']} done[/] [yellow]{n_running} running[/] "
                f"{left - n_running} queued [red]{counts['failed']} failed[/]")

    def on_start(d: str) -> None:
        running.add(d)
        progress.update(task, description=describe())

    def on_done(d: str, outcome: Outcome) -> None:
        running.discard(d)
        k = members_of[d]
        name = Path(d).name
        if outcome["status"] == "done":
            counts["done"] += k
            progress.update(task, advance=k, description=describe())
            if not live:
                console.print(f"done {name} ({k} runs, {outcome.get('seconds', 0):.0f}s); "
                              f"{counts['done']}/{total} runs done")
        else:
            counts["failed"] += k
            failures.append({"process": name, "error": outcome.get("error"), "log": outcome.get("log")})
            progress.update(task, description=describe())
            console.print(f"[red]failed[/] {name} ({k} runs): {outcome.get('error')} (log: {outcome.get('log')})")

    with progress:
        progress.update(task, description=describe())
        if slurm:
            slurm.wait(submitted, on_start, on_done)
        else:
            LocalBackend(jobs, runtime, checkpoints).run(dirs, on_start, on_done)
    final = assess(plan, sweep_dir)
    result = SweepResult(total_runs=total, done_runs=len(final.done), failed=failures, seconds=time.time() - t0)
    console.print(f"[bold]sweep finished[/]: {result.done_runs}/{total} runs done, "
                  f"{len(final.failed)} runs failed, {time.time() - t0:.0f}s")
    return result
