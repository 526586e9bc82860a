"""A run split over processes side by side: the same members, rows and decisions as one process."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd import runs
from asrd.experiments.report import build as report
from asrd.experiments.sweeps import split_run
from asrd.experiments.studies import tune
from asrd_cli.main import app
from lock_waiters import unlocked, wait_for
from test_tune import TIMING, TINY

SPLIT = {**TINY, "steps": 6000, "checkpoint_every": 2}  # rounds of up to 1000 steps: rungs 1.8 k steps apart
ARGS = ["tune-q", "--env", "drawbridge", "--algo", "hac", "--quantiles", "0.1,0.5,0.75", "--seeds", "0",
        "--rungs", "0.4,0.7"] + [f"--set={k}={v}" for k, v in SPLIT.items()]


def test_members_go_round_robin_to_the_parts_and_no_part_is_empty() -> None:
    assert split_run.member_parts(5, 2) == [[0, 2, 4], [1, 3]]
    assert split_run.member_parts(2, 3) == [[0], [1]]
    assert split_run.member_parts(4, 1) == [[0, 1, 2, 3]]


def _rows_by_member(rows: list[dict]) -> dict[int, list[dict]]:
    out: dict[int, list[dict]] = {}
    for row in rows:
        out.setdefault(row["member"], []).append({k: v for k, v in row.items() if k not in TIMING})
    return out


def _subgoals_by_member(run_dir: Path) -> dict[int, dict[str, np.ndarray]]:
    sub = runs.read_subgoals(run_dir)
    return {int(m): {k: sub[k][sub["member"] == m] for k in runs.SUBGOAL_FIELDS} for m in np.unique(sub["member"])}


@pytest.fixture(scope="module")
def one_process(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tuning and its confirmation (seeds 1-2) trained in one process."""
    out = tmp_path_factory.mktemp("one") / "tune"
    result = CliRunner().invoke(app, ARGS + ["--confirm-seeds", "1-2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def _assert_same_tuning(split: Path, one: Path) -> None:
    """Same decisions, tables and env steps; every member's rows and subgoal records equal, the
    rejected ones' too (a member is held at a rung in whichever process it is)."""
    mine, theirs = json.loads((split / "tune.json").read_text()), json.loads((one / "tune.json").read_text())
    assert mine == theirs
    runs.check_run_folder(split / tune.RUN)
    rows, ref = _rows_by_member(runs.read_metrics(split / tune.RUN)), _rows_by_member(runs.read_metrics(one / tune.RUN))
    assert set(rows) == set(ref) == {0, 1, 2}
    assert all(runs.same_rows(rows[m], ref[m]) for m in rows)
    sub, sub_ref = _subgoals_by_member(split / tune.RUN), _subgoals_by_member(one / tune.RUN)
    assert all(np.array_equal(sub[m][k], sub_ref[m][k]) for m in sub_ref for k in runs.SUBGOAL_FIELDS)
    assert runs.read_summary(split / tune.RUN)["env_steps"] == runs.read_summary(one / tune.RUN)["env_steps"]
    confirm, confirm_ref = (_rows_by_member(runs.read_metrics(d / tune.CONFIRM)) for d in (split, one))
    assert confirm.keys() == {0, 1} and all(runs.same_rows(confirm[m], confirm_ref[m]) for m in confirm)
    learner = runs.read_learner(split / tune.RUN)
    assert len(learner) == 2 * sum(len(r) for r in rows.values())
    assert [(r["member"], r["level"]) for r in learner[:2]] == [(0, "top"), (0, "low")]


def test_a_tuning_in_two_processes_decides_and_trains_as_one_process(tmp_path: Path, one_process: Path) -> None:
    out = tmp_path / "tune"
    result = CliRunner().invoke(app, ARGS + ["--confirm-seeds", "1-2", "-j", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    _assert_same_tuning(out, one_process)
    parts = json.loads((split_run.parts_folder(out / tune.RUN) / split_run.SPLIT).read_text())["parts"]
    assert parts == [[0, 2], [1]]
    summary = runs.read_summary(out / tune.RUN)
    assert summary["processes"] == 2 and len(summary["env_steps"]) == 3
    assert runs.read_summary(out / tune.CONFIRM)["processes"] == 2
    # the report's compute section counts the processes each merged folder took
    (tmp_path / "results" / "tune").mkdir(parents=True)
    (tmp_path / "results" / "tune" / "drawbridge-hac").symlink_to(out, target_is_directory=True)
    [compute] = report.beyond_compute(tmp_path / "results")
    assert compute.split(" | ")[1] == "5 members in 4 processes"
    # a rerun trains nothing and rebuilds the same tables
    tables = (out / "tune.json").read_text()
    again = CliRunner().invoke(app, ARGS + ["--confirm-seeds", "1-2", "-j", "2", "--out", str(out)])
    assert again.exit_code == 0 and (out / "tune.json").read_text() == tables




def _kill_when(proc: subprocess.Popen, ready, parts: Path) -> None:
    """SIGKILL the tuning's process group (its driver and trainers) in a state where ``ready()`` holds,
    and return once every trainer is gone: the kernel has dropped its part folder's lock.

    The group is stopped (SIGSTOP) before ``ready()`` is looked at again, so it dies in exactly the state
    seen however fast it trains; if it moved past that state between the two looks, it goes on and the
    wait starts again."""
    try:
        while True:
            wait_for(lambda: ready() or proc.poll() is not None, "the tuning to reach the state to kill it in",
                      900)  # on a loaded machine the parts' first rounds alone take minutes
            assert proc.poll() is None, "the tuning ended before it could be killed"
            os.killpg(proc.pid, signal.SIGSTOP)
            if ready():
                break
            os.killpg(proc.pid, signal.SIGCONT)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # stopped or not, nothing of it is left running
        except ProcessLookupError:  # the whole group had ended already
            pass
        proc.wait()
    locks = [part / runs.RUN_LOCK for part in parts.glob("part_*") if (part / runs.RUN_LOCK).exists()]
    assert locks
    wait_for(lambda: all(unlocked(lock) for lock in locks), "the killed trainers to be gone", 120)


@pytest.mark.slow  # a tuning in two processes, killed, then resumed to the end: well over half a minute
def test_a_killed_split_tuning_resumes_to_the_same_result_and_a_broken_part_is_named(
        tmp_path: Path, one_process: Path) -> None:
    out = tmp_path / "tune"
    command = [sys.executable, "-m", "asrd_cli.main", *ARGS, "--confirm-seeds", "1-2", "-j", "2", "--out", str(out)]
    part0 = split_run.parts_folder(out / tune.RUN) / "part_0"
    # killed (driver and both trainers) once part 0 has a checkpoint past its first one
    proc = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _kill_when(proc, lambda: len(runs.list_checkpoints(part0)) >= 2, part0.parent)
    assert not runs.is_done(out / tune.RUN)
    # rerun with another split: refused, nothing changed
    other = CliRunner().invoke(app, ARGS + ["-j", "3", "--out", str(out)])
    assert other.exit_code == 2 and other.output.strip() == (
        f"error: -j: {split_run.parts_folder(out / tune.RUN)} holds this run split into 2 processes; "
        "rerun it with -j 2, or use a new --out")
    # every checkpoint of part 0 garbled: one line naming the part and its log
    saved = {ref.path: ref.path.read_bytes() for ref in runs.list_checkpoints(part0)}
    for path in saved:
        path.write_bytes(b"garbled")
    broken = CliRunner().invoke(app, ARGS + ["-j", "2", "--out", str(out)])
    errors = [line for line in broken.output.splitlines() if line.startswith("error: ")]
    assert broken.exit_code == 2 and len(errors) == 1 and "Traceback" not in broken.output
    assert errors[0].startswith(f"error: {part0}: CheckpointError: checkpoints: no readable checkpoint")
    assert errors[0].endswith(f"(log: {part0 / 'train.log'})")
    for path, data in saved.items():
        path.write_bytes(data)
    # resumed: the same result as one process
    assert subprocess.run(command, capture_output=True).returncode == 0
    _assert_same_tuning(out, one_process)


def test_a_one_process_tuning_in_progress_is_not_resumed_in_parts(tmp_path: Path) -> None:
    from asrd.trainer import open_run

    plan = tune.TunePlan("drawbridge", "hac", (0.1, 0.5), (0,), (0.5,), None, SPLIT)
    open_run(plan.config(), tmp_path / "tune" / tune.RUN).run(stop_after_rounds=2)
    result = CliRunner().invoke(app, ARGS[:6] + ["0.1,0.5", "--seeds", "0", "--rungs", "0.5", "-j", "2",
                                                 "--out", str(tmp_path / "tune")]
                                + [f"--set={k}={v}" for k, v in SPLIT.items()])
    assert result.exit_code == 2 and result.output.strip() == (
        f"error: -j: {tmp_path / 'tune' / tune.RUN} trains in one process; resume it without -j, or use a new --out")
