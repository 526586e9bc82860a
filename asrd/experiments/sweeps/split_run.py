"""One run's members trained as several processes side by side, then merged into one run folder.

A trainer process batches its members onto one core. A run whose members must be decided on
together (successive halving's rungs) or that is wanted in one folder (a confirmation) can still
use every core: its K members are split round-robin into P *parts* (member i goes to part i mod P),
each part a trainer run folder of its own, ``FOLDER/part_<p>/``, trained by its own process.

Members share no data and no random stream (the member-independence property of the trainer),
so a member trains bit-identically in whichever part it is. The parts train in *segments*: each
segment resumes every part from its checkpoint, ends the budgets of the members it is told to
stop (``Trainer.end_budget``), trains each member still training there until it has taken at least
``until`` env steps (or to the end), holding it there (``Trainer.hold_at``) while the others catch
up, and checkpoints. A segment killed at any point is run again from the parts' checkpoints and
reaches the same state; a part already past ``until`` trains nothing.

``merge`` writes the parts as one run folder of all K members, in the run's member order:
``config.yaml`` of the whole run, ``metrics.csv`` and ``learner.csv`` rows in (round, member)
order (``round`` is a member's own round: the order one trainer of all K members writes them in
where no member was held, and each member's rows in its own order always), the subgoal records per
round, every part's starts and a ``summary.json`` with one entry per member (wall time: the
slowest part's; CPU time: the sum). The merged folder holds no checkpoint: a part's own folder
does, for ``asrd evaluate``.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import json
import multiprocessing
import time
import traceback
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from asrd import runs
from asrd.config import ConfigError, RunConfig, from_dict
from asrd.device import Runtime
from asrd.experiments.sweeps import backends, store
from asrd.process import configure_training_process
from asrd.trainer import ProgressHook, Trainer, open_run

SPLIT = "split.json"
MetricRow = dict[str, Any]


class SplitRunError(RuntimeError):
    """A part's trainer failed; the message names the part and its log."""


def parts_folder(run_dir: Path) -> Path:
    """Where the parts of the run folder ``run_dir`` train: ``<run_dir>.parts/`` beside it."""
    run_dir = Path(run_dir)
    return run_dir.with_name(run_dir.name + ".parts")


def in_parts(run_dir: Path, processes: int) -> bool:
    """Whether ``run_dir`` trains in parts: ``processes`` > 1, or its parts exist already (a rerun
    with another ``-j`` is refused by ``check_split``). A run that trains in one process is not split
    when it resumes."""
    if (parts_folder(run_dir) / SPLIT).exists():
        return True
    if processes > 1 and runs.is_run_folder(run_dir) and not runs.is_done(run_dir):
        raise ConfigError(f"-j: {run_dir} trains in one process; resume it without -j, or use a new --out")
    return processes > 1


def train_run(cfg: RunConfig, run_dir: Path, processes: int = 1, progress: ProgressHook | None = None,
              runtime: Runtime | None = None) -> None:
    """Train (or resume) ``cfg`` to the end into the run folder ``run_dir`` on ``runtime``: in one
    process, or in ``processes`` parts side by side that are then merged into it (``progress`` is one
    process's)."""
    if runs.is_done(run_dir):
        return
    if in_parts(run_dir, processes):
        split = SplitRun(cfg, parts_folder(run_dir), processes, runtime)
        split.train([], None)
        split.merge(run_dir)
    else:
        trainer = open_run(cfg, run_dir, runtime=runtime)
        try:
            trainer.run(progress)
        finally:
            trainer.close()


def check_split(cfg: RunConfig, folder: Path, processes: int) -> list[list[int]]:
    """The parts of ``cfg`` in ``processes`` processes; a ``folder`` that holds another split is refused."""
    parts = member_parts(cfg.n_members, processes)
    recorded = Path(folder) / SPLIT
    if recorded.exists():
        info = runs.read_json(recorded)
        found = info.get("parts") if isinstance(info, dict) else None
        if not (isinstance(found, list) and all(isinstance(x, list) for x in found)):
            raise runs.RunFolderError(recorded, f"parts: expected a list of member lists, got {runs.shown(found)}")
        if found != parts:
            raise ConfigError(f"-j: {folder} holds this run split into {len(found)} processes; rerun it with "
                              f"-j {len(found)}, or use a new --out")
    return parts


def member_parts(n_members: int, processes: int) -> list[list[int]]:
    """Round-robin: member i goes to part i mod P (no part is empty)."""
    return [list(range(p, n_members, processes)) for p in range(min(processes, n_members))]


def part_config(cfg: RunConfig, members: Sequence[int]) -> RunConfig:
    """The run's configuration with only the given members, in that order."""
    return dataclasses.replace(cfg, members=tuple(cfg.members[i] for i in members))


def train_segment(part_dir: str, config: dict[str, Any], ended: list[int], until: int | None,
                  runtime: Runtime | None = None) -> None:
    """In a worker process: one segment of one part (see the module docstring), on ``runtime``.
    ``ended`` are the part's own member indices."""
    path = Path(part_dir)
    runs.make_folder(path)
    with store.locked(path / store.LOCK):
        if runs.is_done(path):
            return
        configure_training_process()
        with backends.redirect_output(path / store.LOG):
            try:
                trainer = open_run(from_dict(config), path, runtime=runtime)
                try:
                    _segment(trainer, ended, until)
                finally:
                    trainer.close()
            except BaseException:
                traceback.print_exc()
                raise


def _segment(trainer: Trainer, ended: list[int], until: int | None) -> None:
    """End the budgets of ``ended``, train whole rounds until the members still training are held at
    ``until`` env steps (None: to the end), and leave a checkpoint of where it stopped (or DONE)."""
    for i in ended:
        trainer.end_budget(i)
    trainer.hold_at = until
    rounds = 0
    while trainer.training_members():
        trainer.run(stop_after_rounds=1)  # a round that leaves no member training checkpoints itself
        rounds += 1
    if not trainer.active_members():
        trainer.finish()
    elif rounds and trainer.last_checkpoint != trainer.round:
        trainer.save_checkpoint()
    print(f"[asrd split] {time.strftime('%H:%M:%S')} segment until {until or 'the end'}: {rounds} rounds, "
          f"env steps {[m.total_step for m in trainer.members]}", flush=True)


@dataclasses.dataclass
class SplitRun:
    """The parts of one run in ``folder``: which members each holds, their folders, segments, merge."""

    cfg: RunConfig
    folder: Path
    processes: int
    runtime: Runtime | None = None  # what every part trains on (None: its recorded one, else the CPU)

    def __post_init__(self) -> None:
        self.folder = Path(self.folder)
        self.parts = check_split(self.cfg, self.folder, self.processes)
        if not (self.folder / SPLIT).exists():
            runs.make_folder(self.folder)
            runs.atomic_write_text(self.folder / SPLIT, json.dumps({"parts": self.parts}) + "\n")

    def part_dir(self, p: int) -> Path:
        return self.folder / f"part_{p}"

    def train(self, ended: Sequence[int], until: int | None) -> None:
        """One segment of every part, side by side; ``ended`` are the run's member indices whose
        budgets end now (or ended before)."""
        stop = set(ended)
        failed: SplitRunError | None = None
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=len(self.parts), mp_context=ctx,
                                    initializer=backends.die_with_parent) as pool:
            futures = {pool.submit(train_segment, str(self.part_dir(p)), part_config(self.cfg, members).to_dict(),
                                   [j for j, i in enumerate(members) if i in stop], until, self.runtime): p
                       for p, members in enumerate(self.parts)}
            for fut in cf.as_completed(futures):
                p = futures[fut]
                try:
                    fut.result()
                except Exception as err:  # the part's traceback is in its log; the others finish their segment
                    failed = failed or SplitRunError(f"{self.part_dir(p)}: {type(err).__name__}: {err} "
                                                     f"(log: {self.part_dir(p) / store.LOG})")
        if failed is not None:
            raise failed

    def metrics(self) -> list[MetricRow]:
        """Every part's ``metrics.csv`` rows with the run's member indices, in (round, member) order."""
        return [row for row, _ in self._rows_with_learner(learner=False)]

    def _rows_with_learner(self, learner: bool = True) -> list[tuple[MetricRow, list[dict[str, Any]]]]:
        merged = []
        for p, members in enumerate(self.parts):
            path = self.part_dir(p)
            rows = runs.read_metrics(path)
            learner_rows = runs.read_learner(path) if learner else []
            if learner and len(learner_rows) != 2 * len(rows):
                raise runs.RunFolderError(path / "learner.csv", f"expected 2 rows (top, low) per row of "
                                          f"metrics.csv ({2 * len(rows)}), got {len(learner_rows)}")
            for n, row in enumerate(rows):
                own = [{**lr, "member": members[lr["member"]]} for lr in learner_rows[2 * n:2 * n + 2]]
                merged.append(({**row, "member": members[row["member"]]}, own))
        return sorted(merged, key=lambda pair: (pair[0]["round"], pair[0]["member"]))

    def merge(self, run_dir: Path) -> None:
        """Write the finished parts as one run folder of all members (see the module docstring)."""
        run_dir = Path(run_dir)
        part_dirs = [self.part_dir(p) for p in range(len(self.parts))]
        for path in part_dirs:
            if not runs.is_done(path):
                raise runs.RunFolderError(path, "unfinished: a part has not ended (no DONE)")
        runs.make_folder(run_dir)
        versions = runs.read_config(part_dirs[0])["versions"]
        runs.write_config(run_dir, {**self.cfg.to_dict(), "versions": versions})
        pairs = self._rows_with_learner()
        n_groups = sum(1 for k in pairs[0][0] if k.startswith("eps_")) if pairs else 0
        runs.write_metrics(run_dir, [row for row, _ in pairs], n_groups)
        runs.write_learner(run_dir, [lr for _, own in pairs for lr in own])
        self._merge_subgoals(run_dir)
        starts = [{**start, "part": p} for p, path in enumerate(part_dirs) for start in runs.read_starts(path)]
        runs.atomic_write_text(run_dir / runs.STARTS, "".join(json.dumps(s, sort_keys=True) + "\n"
                                                             for s in starts))
        runs.write_summary(run_dir, self._summary(part_dirs))
        runs.mark_done(run_dir)

    def _merge_subgoals(self, run_dir: Path) -> None:
        """One subgoal part per round any part wrote, members in the run's order (one trainer's order)."""
        by_round: dict[int, list[dict[str, np.ndarray]]] = {}
        for p, members in enumerate(self.parts):
            lookup = np.asarray(members, np.int16)
            for round_index, path in runs.subgoal_parts(self.part_dir(p)):
                arrays = runs.read_subgoal_part(path)
                by_round.setdefault(round_index, []).append({**arrays, "member": lookup[arrays["member"]]})
        for round_index, chunks in sorted(by_round.items()):
            joined = {k: np.concatenate([c[k] for c in chunks]) for k in runs.SUBGOAL_FIELDS}
            order = np.argsort(joined["member"], kind="stable")
            runs.write_subgoal_part(run_dir, round_index, {k: v[order] for k, v in joined.items()})

    def _summary(self, part_dirs: list[Path]) -> dict[str, Any]:
        n = self.cfg.n_members
        per_member: dict[str, list[Any]] = {"final_success": [None] * n, "env_steps": [0] * n,
                                            "member_status": [None] * n}
        summaries = [runs.read_summary(path) for path in part_dirs]
        for members, summary, path in zip(self.parts, summaries, part_dirs):
            for key, values in per_member.items():
                if not (isinstance(summary.get(key), list) and len(summary[key]) == len(members)):
                    raise runs.RunFolderError(path / "summary.json", f"{key}: expected one value per member "
                                              f"({len(members)}), got {runs.shown(summary.get(key))}")
                for i, value in zip(members, summary[key]):
                    values[i] = value
        first = summaries[0]
        return {"env": first["env"], "algo": first["algo"], "steps": first["steps"], **per_member,
                "members": [dict(vars(m)) for m in self.cfg.members],
                "wall_time_s": max(s["wall_time_s"] for s in summaries),
                "cpu_time_s": sum(s["cpu_time_s"] for s in summaries),
                "peak_rss_mb": max(s["peak_rss_mb"] for s in summaries),
                "processes": len(summaries), "metric": first["metric"]}
