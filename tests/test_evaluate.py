"""``asrd evaluate``: deterministic evaluation of a run folder, and a GIF with the subgoal drawn."""

from __future__ import annotations

from pathlib import Path

from PIL import Image
from typer.testing import CliRunner

from asrd.config import resolve
from asrd.evaluation import evaluate_run
from asrd.trainer import load_trainer, train
from asrd_cli.main import app


def test_evaluate_cli_reports_success_and_writes_gif(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hits", {"steps": 1500, "test_frequency": 2, "n_test_episodes": 1}, [{"seed": 0}, {"seed": 1}])
    train(cfg, tmp_path / "run")
    gif = tmp_path / "episode.gif"
    result = CliRunner().invoke(app, ["evaluate", str(tmp_path / "run"), "--episodes", "2", "--gif", str(gif)])
    assert result.exit_code == 0, result.output
    assert "deterministic episodes" in result.output and "1,500" in result.output
    with Image.open(gif) as img:
        assert img.n_frames >= 2
        assert img.size[0] > 100 and img.size[1] > 50


def test_evaluation_is_deterministic_and_leaves_training_state_alone(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hac", {"steps": 1200, "test_frequency": 1, "n_test_episodes": 1}, [{"seed": 4}])
    train(cfg, tmp_path)
    trainer = load_trainer(tmp_path)
    srd_before = trainer.members[0].srd.state_dict()
    steps_before = trainer.members[0].total_step
    a = evaluate_run(trainer, 2)
    b = evaluate_run(load_trainer(tmp_path), 2)
    assert [e.mean_return for e in a] == [e.mean_return for e in b]
    assert trainer.members[0].total_step == steps_before
    assert trainer.members[0].srd.count == srd_before["count"]  # evaluation adds no ASRD samples


def test_tensorboard_logging_writes_eval_scalars(tmp_path: Path) -> None:
    import pytest

    event_accumulator = pytest.importorskip("tensorboard.backend.event_processing.event_accumulator")
    result = CliRunner().invoke(app, ["train", "--env", "drawbridge", "--algo", "hac", "--steps", "2000",
                                      "--set", "test_frequency=1", "--set", "n_test_episodes=1", "--quantile", "0.2",
                                      "--window", "3", "--tensorboard", "--quiet", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    acc = event_accumulator.EventAccumulator(str(tmp_path / "tensorboard" / "member_0"))
    acc.Reload()
    tags = acc.Tags()["scalars"]
    assert "charts/eval_success_rate" in tags and "asrd/epsilon_0" in tags
    steps = [e.step for e in acc.Scalars("charts/eval_success_rate")]
    assert steps == sorted(steps) and steps[-1] == 2000
