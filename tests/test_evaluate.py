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


def test_summarize_averages_a_window_of_evaluations(tmp_path: Path) -> None:
    from asrd import runs

    cfg = resolve("drawbridge", "hits", {"steps": 1000}, [{"seed": 7}])
    runs.write_config(tmp_path, cfg.to_dict())
    rows = [{"member": 0, "round": i, "env_steps": s, "train_episodes": i, "eval_success": e, "train_success": t,
             "eval_return": -1.0, "n_subgoals": 5.0, "mean_subgoal_distance": 0.1, "steps_per_s": 1.0,
             "wall_time_s": 1.0, "eps_0": 0.1, "eps_1": 0.05, "eps_2": 0.2}
            for i, (s, e, t) in enumerate([(500, 1.0, 0.0), (850, 0.0, 0.5), (900, 1.0, 1.0), (1000, 1.0, 0.5)])]
    runs.write_metrics(tmp_path, rows, 3)
    out = tmp_path / "window.md"
    result = CliRunner().invoke(app, ["summarize", str(tmp_path), "--from-step", "800", "--out", str(out)])
    assert result.exit_code == 0, result.output
    line = [ln for ln in out.read_text().splitlines() if ln.startswith(f"| {tmp_path.name} ")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[5] == "3" and cells[6] == "0.667" and cells[7] == "0.667"
    default = CliRunner().invoke(app, ["summarize", str(tmp_path)])  # the paper's last 10%: 900 and 1000
    assert "| 2 | 1.000 | 0.750 |" in default.output


def test_summarize_by_phases_reads_the_metrics_and_the_subgoal_record(tmp_path: Path) -> None:
    import numpy as np

    from asrd import runs

    cfg = resolve("drawbridge", "hac", {"steps": 1000}, [{"seed": 3, "quantile": 0.1}])
    runs.write_config(tmp_path, cfg.to_dict())
    rows = [{"member": 0, "round": i, "env_steps": s, "train_episodes": i, "eval_success": e, "train_success": t,
             "eval_return": -1.0, "n_subgoals": 5.0, "mean_subgoal_distance": 0.1, "steps_per_s": 1.0,
             "wall_time_s": 1.0, "eps_0": 0.1, "eps_1": 0.05, "eps_2": 0.2}
            for i, (s, e, t) in enumerate([(400, 1.0, 0.5), (1000, 0.0, 0.25)])]
    runs.write_metrics(tmp_path, rows, 3)
    runs.write_subgoal_part(tmp_path, 1, {
        "member": np.zeros(4, np.int16), "env_step": np.array([100, 200, 700, 800], np.int64),
        "achieved": np.array([True, False, False, False]), "delta": np.zeros((4, 3), np.float32),
        "epsilon": np.full((4, 3), 0.05, np.float32)})
    result = CliRunner().invoke(app, ["summarize", str(tmp_path), "--phases", "2"])
    assert result.exit_code == 0, result.output
    assert "member 0 (seed 3, quantile 0.1" in result.output
    assert ("| 0–500 | 100.0 (1) | 50.0 | 50.0 | 100.0, 100.0, 100.0 | 250.0 | 5.00 | — | 0.050, 0.050, 0.050 | "
            "0.000 |") in result.output
    assert "| 500–1,000 | 0.0 (1) | 25.0 | 0.0 | 100.0, 100.0, 100.0 | 250.0 | 5.00 | -1.0 |" in result.output
    both = CliRunner().invoke(app, ["summarize", str(tmp_path), "--phases", "2", "--from-step", "10"])
    assert both.exit_code != 0 and "--phases" in both.output and "Traceback" not in both.output


def _finished_folder(path: Path, members: list[dict], finals: list[float | None], wall: float, cpu: float) -> Path:
    from asrd import runs

    cfg = resolve("drawbridge", "hac", {"steps": 1000}, members)
    runs.write_config(path, cfg.to_dict())
    rows = [{"member": m, "round": 1, "env_steps": 1000, "train_episodes": 1, "eval_success": finals[m],
             "train_success": 0.0, "eval_return": -1.0, "n_subgoals": 5.0, "mean_subgoal_distance": 0.1,
             "steps_per_s": 1.0, "wall_time_s": 1.0, "eps_0": 0.1, "eps_1": 0.05, "eps_2": 0.2}
            for m in range(len(members)) if finals[m] is not None]  # a failed member (None) left no rows
    runs.write_metrics(path, rows, 3)
    runs.write_summary(path, {"env": "drawbridge", "algo": "hac", "steps": 1000, "final_success": finals,
                              "members": members, "env_steps": [1000] * len(members),
                              "member_status": [{"status": "finished" if f is not None else "stopped"} for f in finals],
                              "wall_time_s": wall, "cpu_time_s": cpu, "peak_rss_mb": 100.0})
    runs.mark_done(path)
    return path


def test_summarize_by_method_groups_the_seeds_of_several_folders(tmp_path: Path) -> None:
    both = _finished_folder(tmp_path / "both", [{"seed": 0, "quantile": 0.1}, {"seed": 1}], [0.5, 1.0], 4.0, 2.0)
    alone = _finished_folder(tmp_path / "alone", [{"seed": 2}], [0.0], 1.0, 1.0)
    result = CliRunner().invoke(app, ["summarize", str(both), str(alone), "--by-method", "--out", str(tmp_path / "m.md")])
    assert result.exit_code == 0, result.output
    rows = {r[0]: r for r in ([c.strip() for c in ln.strip("|").split("|")]
                              for ln in (tmp_path / "m.md").read_text().splitlines() if ln.startswith("| Drawbridge"))}
    assert set(rows) == {"Drawbridge HAC ASRD q = 0.1, N 1000", "Drawbridge HAC fixed SRD"}
    asrd, fixed = rows["Drawbridge HAC ASRD q = 0.1, N 1000"], rows["Drawbridge HAC fixed SRD"]
    assert asrd[1:4] == ["0", "50.0 ± 0.0", "—"] and asrd[6:8] == ["500", "1,000"]  # 2000 steps in 4 s, 2 CPU s
    assert fixed[1:3] == ["1, 2", "50.0 ± 50.0"] and fixed[8] == "alone, both"
    assert fixed[6:8] == ["600", "1,000"]  # both folders: 3000 agent-env-steps in 5 s, 3 CPU s
    # to 95 %: seed 1 got there at its evaluation at 1000 steps, seeds 0 and 2 never did; one of two is not more
    # than half
    assert asrd[4:6] == ["not reached (0/1 seeds)", "—"] and fixed[4:6] == ["not reached (1/2 seeds)", "—"]
    per_group = _finished_folder(tmp_path / "per-group", [{"seed": 0, "quantile": [0.1, 0.2, 0.3]}], [1.0], 1.0, 1.0)
    labels = CliRunner().invoke(app, ["summarize", str(per_group), "--by-method"])
    assert ("| Drawbridge HAC ASRD q = 0.1, 0.2, 0.3, N 1000 | 0 | 100.0 ± 0.0 | — | 1 k (1/1 seeds) | 1 |"
            in labels.output), labels.output
    failed = _finished_folder(tmp_path / "failed", [{"seed": 4, "quantile": 0.5}], [None], 1.0, 1.0)
    none_finished = CliRunner().invoke(app, ["summarize", str(failed), "--by-method"])
    assert "| Drawbridge HAC ASRD q = 0.5, N 1000 | none finished | " in none_finished.output, none_finished.output
    assert " | — | — | 1,000 | 1,000 | failed |" in none_finished.output  # no seed to reach 95 % with
    (tmp_path / "unfinished").mkdir()
    _finished_folder(tmp_path / "unfinished", [{"seed": 5}], [1.0], 1.0, 1.0)
    (tmp_path / "unfinished" / "DONE").unlink()
    bad = CliRunner().invoke(app, ["summarize", str(both), str(tmp_path / "unfinished"), "--by-method"])
    assert bad.exit_code != 0 and "Traceback" not in bad.output
    assert bad.output.strip().splitlines()[-1].startswith(f"error: {tmp_path / 'unfinished'}: unfinished (no DONE)")
    mixed = CliRunner().invoke(app, ["summarize", str(both), "--by-method", "--phases", "2"])
    assert mixed.exit_code != 0 and mixed.output.startswith("error: --by-method")


def test_the_first_arrival_at_95_percent_is_taken_where_more_than_half_of_the_seeds_had_got_there() -> None:
    from asrd.experiments.results import methods

    rows = [{"member": m, "env_steps": s, "eval_success": e, "wall_time_s": s / 10}
            for m, s, e in [(0, 100, 0.5), (1, 100, 0.95), (0, 200, 1.0), (0, 300, 0.9), (1, 200, 0.2)]]
    assert methods.first_reach(rows, 0) == (200, 20.0) and methods.first_reach(rows, 1) == (100, 10.0)
    assert methods.first_reach(rows, 1, success=1.0) is None
    assert methods.more_than_half([300, None, 100, 200, None]) == 300  # 3 of 5 by 300, 2 by 200
    assert methods.more_than_half([300, None, None, 100]) == float("inf")  # only half ever got there
    assert methods.more_than_half([50]) == 50
