"""Failures during training: a member whose values turn non-finite stops alone; a write that fails
stops the run with one line naming the file, and the previous checkpoint stays intact."""

from __future__ import annotations

import errno
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from asrd import runs
from asrd.config import resolve
from asrd.trainer import Trainer, load_trainer
from asrd_cli.main import app
from test_trainer import SMALL, _final_state, assert_same, member_view


def arrays_in(state: Any) -> list[np.ndarray]:
    """Every float tensor and float array inside a checkpoint state, as numpy arrays."""
    if isinstance(state, dict):
        return [a for v in state.values() for a in arrays_in(v)]
    if isinstance(state, (list, tuple)):
        return [a for v in state for a in arrays_in(v)]
    if isinstance(state, torch.Tensor) and state.is_floating_point():
        return [state.numpy()]
    if isinstance(state, np.ndarray) and np.issubdtype(state.dtype, np.floating):
        return [state]
    return []


def all_finite(path: Path) -> bool:
    return all(np.isfinite(a).all() for a in arrays_in(torch.load(path, weights_only=False)))


def test_a_member_with_a_non_finite_parameter_stops_and_the_other_finishes_unchanged(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 5000}, [{"seed": 3}, {"seed": 4}])
    clean = Trainer(cfg)
    clean.run()
    messages: list[str] = []
    poisoned = Trainer(cfg, tmp_path, warn=messages.append)
    runs.write_config(tmp_path, cfg.to_dict())
    poisoned.run(stop_after_rounds=2)  # checkpoint at round 2
    with torch.no_grad():
        poisoned.low.critic.flat[2, 0] = float("nan")  # member 1's first low-level critic
    poisoned.run(stop_after_rounds=1)  # its next low-level gradient step meets the NaN
    stopped = poisoned.members[1]
    step = stopped.total_step
    assert stopped.stop_reason == f"member 1 (seed 4): non-finite low-level loss or parameters at env step {step}"
    assert stopped.last_good_checkpoint == 2
    assert messages == [f"{stopped.stop_reason}; it stopped (its last good checkpoint is "
                        f"{runs.checkpoint_path(tmp_path, 2)}), the other members go on"]
    poisoned.run()

    assert_same(member_view(clean, 0), member_view(poisoned, 0))
    assert poisoned.members[1].total_step == step < cfg.steps
    summary = runs.read_summary(tmp_path)
    assert summary["member_status"] == [
        {"status": "finished"},
        {"status": "stopped", "message": stopped.stop_reason, "last_good_checkpoint": "checkpoints/round_0000002.pt"}]
    assert runs.is_done(tmp_path)
    runs.check_run_folder(tmp_path)  # finished, though the stopped member has no evaluation at the end
    latest, *older = runs.list_checkpoints(tmp_path)
    assert all_finite(latest.path)
    assert [ref.round_index for ref in older][-1:] == [2] and len(older) == 2  # the newest two and the last good one
    assert torch.load(latest.path, weights_only=False)["members"][1] == {
        "stop_reason": stopped.stop_reason, "last_good_checkpoint": 2, "total_step": step,
        "train_episodes": stopped.train_episodes}
    good = runs.checkpoint_path(tmp_path, 2)
    assert good in [ref.path for ref in older] and all_finite(good)
    assert len(torch.load(good, weights_only=False)["members"][1]["replay_low"]["transitions"]["data"]["goal"]) > 0
    assert load_trainer(tmp_path).members[1].stop_reason == stopped.stop_reason  # stays stopped on resume


def test_cli_train_with_a_diverging_learning_rate_names_each_member_in_one_line(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, [
        "train", "--env", "drawbridge", "--algo", "hac", "--steps", "3000", "--seeds", "0-1", "--quiet",
        "--set", "low.lr=1e6", "--set", "low.batch_size=64", "--set", "top.batch_size=32",
        "--set", "test_frequency=2", "--set", "checkpoint_every=1", "--out", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    errors = [ln for ln in result.output.splitlines() if ln.startswith("error:")]
    statuses = runs.read_summary(tmp_path)["member_status"]
    assert [s["status"] for s in statuses] == ["stopped", "stopped"]
    assert errors == ["error: " + "; ".join(s["message"] for s in statuses) + f" (see {tmp_path / 'summary.json'})"]
    for i, s in enumerate(statuses):
        assert s["message"].startswith(f"member {i} (seed {i}): non-finite low-level loss or parameters at env step ")
        # the warning printed when the member stopped is one line, also where the output is not a terminal
        warning = [ln for ln in result.output.splitlines() if ln.startswith(s["message"])]
        assert len(warning) == 1 and warning[0].endswith("the other members go on"), result.output
    assert all(all_finite(ref.path) for ref in runs.list_checkpoints(tmp_path))


TRAIN = ["train", "--env", "drawbridge", "--algo", "hac", "--quiet",
         *[a for key, value in SMALL.items() for a in ("--set", f"{key}={value}")]]


@pytest.fixture(scope="module")
def straight_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("straight")
    assert CliRunner().invoke(app, [*TRAIN, "--out", str(out)]).exit_code == 0
    return out


@pytest.mark.parametrize("name", ["checkpoints/round_0000004.pt", "metrics.csv", "subgoals/part_0000004.npz"])
def test_a_write_that_fails_stops_the_run_in_one_line_and_what_was_written_before_is_intact(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, straight_run: Path, name: str) -> None:
    """The disk fills up while the round-4 checkpoint writes this file (``fsync`` reports ENOSPC).
    The run stops with one line naming the file; the round-2 checkpoint resumes it to the same
    end as a run that never failed."""
    target = tmp_path / name
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        if os.readlink(f"/proc/self/fd/{fd}").startswith(f"{target.parent}/.{target.name}.") and \
                runs.checkpoint_path(tmp_path, 2).exists():
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync)
    result = CliRunner().invoke(app, [*TRAIN, "--out", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.output.splitlines()[-1] == (f"error: {target}: could not write it (No space left on device); "
                                              "what was written before is intact")
    assert not runs.checkpoint_path(tmp_path, 4).exists() and not list(tmp_path.rglob(".*.tmp"))
    assert [ref.round_index for ref in runs.list_checkpoints(tmp_path)] == [2]
    monkeypatch.undo()
    assert CliRunner().invoke(app, ["train", "--resume", str(tmp_path), "--quiet"]).exit_code == 0
    assert_same(_final_state(straight_run), _final_state(tmp_path))
