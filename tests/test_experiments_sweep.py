"""Sweeps with the real trainer: SIGKILL and resume, failures and retry, and ``asrd reproduce
table1 --budget smoke`` end to end (the first and the last take about a minute on a free core and
are marked slow; the Slurm backend: ``test_slurm.py``)."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console

from asrd import runs
from asrd.experiments.sweeps import grid, store, sweep
from asrd.experiments.sweeps.spec import load_spec
from lock_waiters import unlocked, wait_for

ROOT = Path(__file__).resolve().parents[1]
ASRD = [sys.executable, "-m", "asrd_cli.main"]

KILL_SPEC = """
artefact: killtest
title: kill and resume
seeds: [0, 1, 2]
overrides: {test_frequency: 1, n_test_episodes: 1, checkpoint_every: 1}
blocks:
  - {env: drawbridge, algo: hac, quantile: [null]}
render: {kind: curves, panels: algo, lines: [quantile]}
budgets:
  tiny: {steps: 6000, members_per_process: 1}
"""

SMALL_SPEC = """
artefact: small
title: small sweep
seeds: [0, 1]
overrides: {test_frequency: 1, n_test_episodes: 1}
blocks:
  - {env: drawbridge, algo: [hac, hits], quantile: [null, 0.25]}
render: {kind: curves, panels: algo, lines: [quantile]}
budgets:
  tiny: {steps: 1000, members_per_process: 2}
"""


def _manifest_runs(sweep_dir: Path) -> list[str]:
    ids = []
    for p in sorted((sweep_dir / "procs").iterdir()):
        ids += [r["run_id"] for r in json.loads((p / "process.json").read_text())["runs"]]
    return ids


def _snapshot(proc: Path) -> dict[str, int]:
    return {f.name: f.stat().st_mtime_ns for f in proc.iterdir() if f.is_file() and not f.name.startswith(".")}




def _trainer_pid(proc_dir: Path) -> int:
    """The pid of the worker training ``proc_dir``: ``run_process`` logs it in its start line."""
    starts = re.findall(r"^\[asrd sweep\] \S+ start \S+ pid=(\d+)$", (proc_dir / "train.log").read_text(), re.MULTILINE)
    assert starts, (proc_dir / "train.log").read_text()
    return int(starts[-1])


@pytest.mark.slow
def test_sigkill_then_resume_loses_and_duplicates_nothing(tmp_path: Path) -> None:
    spec_path = tmp_path / "kill.yaml"
    spec_path.write_text(KILL_SPEC)
    out = tmp_path / "sweep"
    cmd = ASRD + ["sweep", str(spec_path), "--budget", "tiny", "--out", str(out), "-j", "1"]

    def runs_now() -> tuple[list[Path], list[Path]]:
        """(finished process folders, unfinished ones with a checkpoint)."""
        dirs = sorted((out / "procs").glob("*")) if (out / "procs").exists() else []
        return ([d for d in dirs if runs.is_done(d)],
                [d for d in dirs if not runs.is_done(d) and runs.list_checkpoints(d)])

    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # Kill once one run is finished and another has a checkpoint but is unfinished. The worker
        # training that one is stopped (SIGSTOP) first and the state looked at again, so the sweep dies
        # in exactly the state seen, however fast the run goes on; if the run finished between the two
        # looks, the worker goes on and the next run gives the next chance.
        while True:
            wait_for(lambda: all(runs_now()) or proc.poll() is not None,  # 900 s: on a loaded machine the
                      "a finished and an unfinished run with a checkpoint", 900)  # first run alone takes minutes
            assert proc.poll() is None, "the sweep finished before it could be killed mid-run"
            partial = runs_now()[1]
            if not partial:
                continue  # it finished after the first look: wait for the next one
            assert len(partial) == 1, partial  # -j 1: one run trains at a time
            unfinished = partial[0]
            worker = _trainer_pid(unfinished)
            os.kill(worker, signal.SIGSTOP)
            if unfinished in runs_now()[1]:
                break
            os.kill(worker, signal.SIGCONT)
        os.kill(proc.pid, signal.SIGKILL)  # the sweep only; its (stopped) worker must die with it
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    # the worker is gone once the kernel has dropped its process folder's lock (it never returns otherwise)
    locks = [d / store.LOCK for d in (out / "procs").iterdir() if (d / store.LOCK).exists()]
    try:
        wait_for(lambda: all(unlocked(lock) for lock in locks), "the killed sweep's worker to die with it", 120)
    except AssertionError:
        os.kill(worker, signal.SIGKILL)  # it still holds its lock, so it is alive: do not leave it stopped
        raise
    before = {d.name: _snapshot(d) for d in (out / "procs").iterdir() if runs.is_done(d)}
    partial_dirs = [d for d in (out / "procs").iterdir() if not runs.is_done(d) and runs.list_checkpoints(d)]
    assert before and partial_dirs
    ids_before = _manifest_runs(out)

    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900)  # bounds a hang only, as above
    assert result.returncode == 0, result.stderr

    spec = load_spec(spec_path)
    plan = grid.expand(spec, spec.budget("tiny"))
    ids_after = _manifest_runs(out)
    assert sorted(ids_after) == sorted(r.run_id for r in plan.runs)  # none lost, none duplicated
    assert set(ids_before) <= set(ids_after)
    for d in (out / "procs").iterdir():
        assert runs.is_done(d)
        rows = runs.read_metrics(d)
        rounds = [r["round"] for r in rows]
        assert rounds == sorted(set(rounds)), "duplicated evaluation rows after resume"
        assert rows[-1]["env_steps"] == 6000
    for name, snap in before.items():
        assert _snapshot(out / "procs" / name) == snap, f"finished run {name} was touched"
    resumed_log = (partial_dirs[0] / "train.log").read_text()
    assert resumed_log.count("start") == 2 and resumed_log.count(" end") == 1  # killed once, resumed once


def _small_plan(tmp_path: Path) -> tuple[grid.Plan, Path]:
    """SMALL_SPEC's tiny budget and a sweep folder for it (not made yet)."""
    spec_path = tmp_path / "small.yaml"
    spec_path.write_text(SMALL_SPEC)
    spec = load_spec(spec_path)
    return grid.expand(spec, spec.budget("tiny")), tmp_path / "sweep"


def test_failure_is_recorded_and_retried(tmp_path: Path) -> None:
    plan, out = _small_plan(tmp_path)
    # a real trainer failure: the folder already holds a run with another configuration
    victim = store.write_manifest(out, plan.processes[0], "tiny")
    other = grid.Process(victim.manifest["env"], victim.manifest["algo"], {**plan.processes[0].overrides, "steps": 7},
                         plan.processes[0].runs).resolve()
    runs.write_config(victim.path, other.to_dict())
    console = Console(file=open(tmp_path / "log.txt", "w"), width=200)
    res = sweep.run_sweep(plan, out, jobs=2, console=console)
    assert not res.ok and res.done_runs == len(plan.runs) - len(plan.processes[0].runs)
    failure = json.loads((victim.path / store.FAILED).read_text())
    assert "another configuration" in failure["error"] and failure["log"].endswith("train.log")
    text = (tmp_path / "log.txt").read_text()
    assert "failed" in text and str(victim.path / "train.log") in text
    # without --retry-failed the failure stays recorded and nothing is rerun
    stamp = (victim.path / store.FAILED).stat().st_mtime_ns
    res = sweep.run_sweep(plan, out, jobs=1, console=console)
    assert (victim.path / store.FAILED).stat().st_mtime_ns == stamp and not res.ok
    # fix the cause, then retry: everything finishes, in the same process folder
    (victim.path / "config.yaml").unlink()
    res = sweep.run_sweep(plan, out, jobs=1, console=console, retry_failed=True)
    assert res.ok and runs.is_done(victim.path) and not (victim.path / store.FAILED).exists()
    assert sorted(_manifest_runs(out)) == sorted(r.run_id for r in plan.runs)


def test_a_sweeps_checkpoint_cadence_reaches_every_process_and_leaves_the_run_ids(tmp_path: Path) -> None:
    """``run_sweep(checkpoints=...)`` (``asrd sweep --checkpoint-every/--checkpoint-minutes``) sets how
    often every process checkpoints, one resumed from a checkpoint written at the configuration's
    cadence as well as the new ones, and the runs keep their ids."""
    from asrd.trainer import open_run

    plan, out = _small_plan(tmp_path)
    earlier = store.write_manifest(out, plan.processes[0], "tiny")
    trainer = open_run(plan.processes[0].resolve(), earlier.path)  # an earlier sweep's piece of training
    trainer.run(stop_after_rounds=1)
    trainer.save_checkpoint()
    console = Console(file=open(tmp_path / "log.txt", "w"), width=200)
    res = sweep.run_sweep(plan, out, jobs=1, console=console, checkpoints=(1, 0.0))
    assert res.ok and sorted(_manifest_runs(out)) == sorted(r.run_id for r in plan.runs)
    procs = sorted((out / "procs").iterdir())
    assert len(procs) == len(plan.processes) > 1
    for proc in procs:
        assert runs.read_starts(proc)[-1]["checkpoints"] == {"every_rounds": 1, "minutes": 0.0}, proc.name
    assert [s["checkpoints"]["every_rounds"] for s in runs.read_starts(earlier.path)] == [20, 1]


@pytest.mark.slow
def test_reproduce_table1_smoke_end_to_end(tmp_path: Path) -> None:
    cmd = ASRD + ["reproduce", "table1", "--budget", "smoke", "-j", "2", "--yes"]
    result = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=600,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert result.returncode == 0, result.stderr + result.stdout
    out = tmp_path / "results" / "table1" / "smoke"
    for name in ("table.md", "table.tex", "cells.csv", "seeds.csv", "cells.png", "cells.pdf",
                 "curves.png", "curves.pdf", "budget.txt"):
        assert (out / name).stat().st_size > 0, name
    md = (out / "table.md").read_text()
    assert "budget 'smoke'" in md and "restricts seeds and/or cells" in md
    assert "(98.5 ± 1.8)" in md  # Drawbridge HAC q=0.1 multiplier 1, the paper's number
    assert len((out / "seeds.csv").read_text().splitlines()) == 1 + 64
    # a second reproduce finds everything done and trains nothing
    again = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert again.returncode == 0 and "64 of 64 runs done; 0 missing" in again.stdout
