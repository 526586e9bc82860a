"""Any gymnasium goal env through ``--env-id``: Gymnasium-Robotics' mazes, a user's own env, the flat baseline."""

from __future__ import annotations

import importlib.util
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from PIL import Image
from typer.testing import CliRunner

import envs
from asrd import runs
from asrd.config import ConfigError, resolve
from asrd.trainer import Trainer, read_run_config, train
from asrd_cli.main import app

if importlib.util.find_spec("gymnasium_robotics") is None:  # not imported here: asrd picks the GL backend first
    pytest.skip("needs the robotics extra", allow_module_level=True)

ROOT = Path(__file__).resolve().parents[1]
MAZE = "PointMaze_UMaze-v3"
TINY = {"test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 2, "low.batch_size": 64,
        "top.batch_size": 32, "low.grad_steps_per_env_step": 0.05, "top.grad_steps_per_env_step": 0.05}


def asrd(*args: str):
    return CliRunner().invoke(app, list(args))


def one_line_error(result) -> str:
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    lines = [ln for ln in result.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), lines
    return lines[0]


def test_pointmaze_through_env_id_writes_a_complete_run_folder_that_evaluates(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = asrd("train", "--env-id", MAZE, "--algo", "hac", "--seeds", "0-1", "--quantile", "0.3", "--window", "3",
                  "--steps", "600", *[a for k, v in TINY.items() for a in ("--set", f"{k}={v}")], "--quiet",
                  "--out", str(out))
    assert result.exit_code == 0, result.output
    config = runs.read_config(out)
    assert config["env"] == MAZE and config["env_settings"]["kwargs"] == {"continuing_task": False}
    assert config["top_budget"] == 12 and config["versions"]["gymnasium-robotics"] != "not installed"
    rows = runs.read_metrics(out)
    assert {r["member"] for r in rows} == {0, 1} and rows[-1]["env_steps"] == 600
    assert {"eps_0", "eps_1"} <= rows[0].keys() and "eps_2" not in rows[0]
    subgoals = runs.read_subgoals(out)
    assert subgoals["delta"].shape[1] == 2 and len(subgoals["member"]) > 0
    assert runs.list_checkpoints(out) and runs.is_done(out)
    assert len(runs.read_summary(out)["final_success"]) == 2
    assert read_run_config(out) == resolve(MAZE, "hac", {**TINY, "steps": 600},
                                           [{"seed": s, "quantile": 0.3, "window": 3} for s in (0, 1)])
    gif = tmp_path / "episode.gif"
    result = asrd("evaluate", str(out), "--episodes", "2", "--gif", str(gif))
    assert result.exit_code == 0, result.output
    assert "PointMaze_UMaze-v3" in result.output and "600" in result.output
    with Image.open(gif) as img:
        assert img.n_frames > 2 and img.size == (480, 480)
    summary = asrd("summarize", str(out))
    assert summary.exit_code == 0 and "| run | 1 | 1 | 0.3 |" in summary.output


def _checkpoint_state(run_dir: Path) -> dict[str, np.ndarray]:
    import torch

    state = torch.load(runs.list_checkpoints(run_dir)[0].path, weights_only=False)
    metrics = [[v for k, v in r.items() if k not in ("steps_per_s", "wall_time_s")] for r in runs.read_metrics(run_dir)]
    return {"low_actor": state["low"]["actor"].numpy(), "top_critic": state["top"]["critic"].numpy(),
            "replay": state["members"][0]["replay_low"]["transitions"]["data"]["goal"],
            "metrics": np.array(metrics), "subgoals": runs.read_subgoals(run_dir)["delta"]}


def test_resumed_pointmaze_run_equals_the_uninterrupted_one(tmp_path: Path) -> None:
    """The guarantee of envs.external: checkpoints between episodes restore every random generator."""
    cfg = resolve(MAZE, "hits", {**TINY, "steps": 1500}, [{"seed": 1, "quantile": 0.5, "window": 4}, {"seed": 2}])
    train(cfg, tmp_path / "straight")
    interrupted = Trainer(cfg, tmp_path / "resumed")
    runs.write_config(tmp_path / "resumed", cfg.to_dict())
    interrupted.run(stop_after_rounds=3)  # checkpoint at round 2; round 3 is lost as if killed
    assert runs.list_checkpoints(tmp_path / "resumed")[0].round_index == 2
    result = asrd("train", "--resume", str(tmp_path / "resumed"), "--quiet")
    assert result.exit_code == 0, result.output
    straight, resumed = _checkpoint_state(tmp_path / "straight"), _checkpoint_state(tmp_path / "resumed")
    for key in straight:
        np.testing.assert_array_equal(straight[key], resumed[key], err_msg=key)


def test_the_adapter_terminates_at_the_mazes_own_success_and_keeps_the_achieved_goal_first() -> None:
    cfg = resolve(MAZE, "hac", {})
    env = envs.env_class(cfg.env, cfg.env_settings)()
    obs, _ = env.reset(seed=3)
    inner = env.env.unwrapped
    assert np.array_equal(obs["observation"][:2], obs["achieved_goal"])
    goal = obs["desired_goal"]
    assert env.compute_reward(goal, goal) == 0.0 and env.compute_reward(goal + 0.5, goal) == -1.0
    batch = env.compute_reward(np.stack([goal, goal + 0.44 / np.sqrt(2), goal + 0.46]), np.stack([goal] * 3))
    assert batch.tolist() == [0.0, 0.0, -1.0]  # the maze's own radius, 0.45, inclusive
    inner.point_env.data.qpos[:2] = goal  # put the ball on the goal: the next step succeeds and ends the episode
    obs, reward, terminated, truncated, info = env.step(np.zeros(2))
    assert terminated and not truncated and reward == 0.0 and info["is_success"] and info["success"]


@pytest.mark.parametrize("env_id, dims, length", [(MAZE, "4 / 2 / 2", "300"), ("AntMaze_UMaze-v5", "27 / 2 / 8", "700")])
def test_inspect_accepts_the_two_mazes(env_id: str, dims: str, length: str) -> None:
    result = asrd("envs", "inspect", env_id)
    assert result.exit_code == 0, result.output
    assert dims in result.output and length in result.output and "0.45, 0.45" in result.output
    assert "compute_reward" in result.output and f"{env_id.lower().replace('-', '_')}_hits.yaml" in result.output


def test_the_maze_presets_bound_every_start_and_goal_cell() -> None:
    for env_id in (MAZE, "AntMaze_UMaze-v5"):
        cfg = resolve(env_id, "hits", {})
        view = envs.hierarchy_view(cfg.env, cfg.env_settings)
        env = envs.env_class(cfg.env, cfg.env_settings)()
        maze = env.env.unwrapped.maze
        cells = np.array(maze.unique_goal_locations + maze.unique_reset_locations)
        half_cell = maze.maze_size_scaling / 2
        assert np.all(cells - half_cell >= view.subgoal_low - 1e-9) and np.all(cells + half_cell <= view.subgoal_high + 1e-9)


def test_inspect_rejects_a_non_goal_env_in_one_line() -> None:
    line = one_line_error(asrd("envs", "inspect", "Pendulum-v1"))
    assert "Pendulum-v1 is not a goal env" in line and "achieved_goal" in line


def test_inspect_rejects_unbounded_goals_without_a_preset_and_names_the_key() -> None:
    line = one_line_error(asrd("envs", "inspect", "goal_envs:UnboundedGoalEnv", "--set", "env_settings.episode_length=20"))
    assert "env_settings.subgoal_low" in line and "unbounded" in line
    result = asrd("envs", "inspect", "goal_envs:UnboundedGoalEnv", "--set", "env_settings.episode_length=20",
                  "--set", "env_settings.subgoal_low=-2", "--set", "env_settings.subgoal_high=[2, 3]")
    assert result.exit_code == 0, result.output
    assert "-2, -2" in result.output and "2, 3" in result.output


@pytest.mark.parametrize("args, field", [
    (["train", "--env-id", "NoSuchEnv-v0"], "env: unknown env 'NoSuchEnv-v0'"),
    (["train", "--env-id", "no_such_module:Env"], "cannot import module 'no_such_module'"),
    (["train", "--env-id", "goal_envs:PointGoalEnv"], "env_settings.episode_length"),
    (["train", "--env-id", MAZE, "--goal-tolerance-scale", "0.5"], "members[0].goal_tolerance_scale"),
    (["train", "--env-id", MAZE, "--set", "env_settings.epsilon0=[0.1, 0.2, 0.3]"], "env_settings.epsilon0"),
    (["train", "--env-id", MAZE, "--set", "env_settings.colour=red"], "env_settings.colour"),
    (["train", "--env-id", MAZE, "--set", "env_settings.kwargs={maze_colour: red}"], "env_settings.kwargs"),
    (["train", "--env", "drawbridge", "--set", "env_settings.epsilon0=1"], "env_settings.epsilon0"),
])
def test_bad_external_env_input_gives_one_line_errors(args: list[str], field: str) -> None:
    assert field in one_line_error(asrd(*args))


def test_epsilon0_and_the_goal_tolerance_scale_use_the_envs_distance_threshold() -> None:
    cfg = resolve("goal_envs:PointGoal-v0", "hac", {}, [{"seed": 0, "goal_tolerance_scale": 2.0}])
    assert cfg.top_budget == 5 and cfg.child_failure_penalty == -5.0  # ⌈√20⌉ from the spec's episode length 20
    np.testing.assert_array_equal(envs.hierarchy_view(cfg.env, cfg.env_settings).epsilon0, [0.15, 0.15])
    env = envs.env_class(cfg.env, cfg.env_settings)(goal_tolerance_scale=2.0)
    goal = np.zeros(2)
    assert env.compute_reward(np.array([0.2, 0.0]), goal) == 0.0 and env.compute_reward(np.array([0.31, 0.0]), goal) == -1.0
    with pytest.raises(ConfigError, match="steps"):
        resolve("goal_envs:PointGoal-v0", "hac", {"steps": 0})


def readme_example() -> tuple[str, list[str]]:
    """The user module and the commands of the README section on running ASRD on your own env."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## ASRD on your own goal env"):]
    module = re.search(r"```python\n(.+?)```", section, re.S).group(1)
    commands = re.search(r"```bash\n(.+?)```", section, re.S).group(1).strip().splitlines()
    return module, commands


def test_the_readme_example_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    module, commands = readme_example()
    (tmp_path / "mymod.py").write_text(module)
    monkeypatch.chdir(tmp_path)
    outputs = []
    for line in commands:
        argv = shlex.split(line)
        assert argv[0] == "asrd"
        result = asrd(*argv[1:])
        assert result.exit_code == 0, (line, result.output)
        outputs.append(result.output)
    assert "distance_threshold" in outputs[0] and "0.1, 0.1" in outputs[0] and 'info["is_success"]' in outputs[0]
    assert runs.is_done(tmp_path / "runs" / "myenv") and runs.read_config(tmp_path / "runs" / "myenv")["env"] == "mymod:MyEnv"
    assert "5 deterministic episodes" in outputs[2]


def test_flat_baseline_writes_a_run_folder_that_summarize_and_plot_read(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "sac"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "flat_baseline.py"), "--env-id", "goal_envs:PointGoal-v0",
           "--seeds", "3,4", "--steps", "70", "--set", "test_frequency=2", "--set", "n_test_episodes=2", "--out", str(out)]
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    done = subprocess.run(cmd, cwd=Path(__file__).parent, capture_output=True, text=True, timeout=600,
                          env={**os.environ, "TMPDIR": str(scratch)})
    assert done.returncode == 0, done.stderr
    assert list(scratch.glob("SB3-*")) == []  # SB3's default logger would leave a folder per seed
    config = runs.read_config(out)
    assert config["algo"] == "sac_her" and [m["seed"] for m in config["members"]] == [3, 4]
    assert config["sac"]["learning_starts"] == 20 and config["steps"] == 70
    rows = runs.read_metrics(out)
    for member in (0, 1):
        mine = [r for r in rows if r["member"] == member]
        # every 2nd training episode of 20 steps (at 40 env steps), then once when the budget ends mid-episode
        assert [r["env_steps"] for r in mine] == [40, 70] and [r["train_episodes"] for r in mine] == [2, 4]
        # a flat agent has no subgoals; success is a share of the 2 deterministic evaluation episodes
        assert all(np.isnan(r["n_subgoals"]) and r["eval_success"] in (0.0, 0.5, 1.0) for r in mine)
    assert list(rows[0]) == list(runs.METRIC_COLUMNS) and runs.is_done(out)
    assert len(runs.read_summary(out)["final_success"]) == 2
    summary = asrd("summarize", str(out))
    assert summary.exit_code == 0 and "| sac | 1 | 4 | None | 63–70 | 1 |" in summary.output
    hits = tmp_path / "hits"
    train(resolve("goal_envs:PointGoal-v0", "hits", {**TINY, "steps": 70}, [{"seed": 3}]), hits)
    for extra in ([], ["--x", "wall_time_s", "--panels", "none"]):
        plot = asrd("plot", "curves", str(out), str(hits), "--out", str(tmp_path / "curves.png"), *extra)
        assert plot.exit_code == 0, plot.output
        assert (tmp_path / "curves.png").stat().st_size > 1000
    again = subprocess.run(cmd, cwd=Path(__file__).parent, capture_output=True, text=True, timeout=300)  # bounds a hang only
    assert again.returncode == 0 and "already finished" in again.stdout


def flat_baseline_module():
    spec = importlib.util.spec_from_file_location("flat_baseline", ROOT / "benchmarks" / "flat_baseline.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


FLAT_SETTINGS = {"test_frequency": 2, "n_test_episodes": 2}


def test_flat_baseline_trained_in_chunks_equals_one_go(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    flat = flat_baseline_module()
    cfg = resolve("goal_envs:PointGoal-v0", "hits", {**FLAT_SETTINGS, "steps": 150}, [{"seed": 5}])
    settings = flat.sac_settings(cfg.steps, envs.episode_length(cfg.env, cfg.env_settings))
    params = []
    for every in (1000, 30):
        member = flat.Member(cfg, 0, 5, settings, tmp_path / f"every{every}.pkl")
        member.train(lambda: None, every)
        assert member.model.num_timesteps == 150 and member.model._n_updates == 130  # one per step from step 21
        params.append({k: v.clone() for k, v in member.model.policy.state_dict().items()})
        assert (tmp_path / f"every{every}.pkl").exists() == (every < 150)
    assert params[0].keys() == params[1].keys()
    assert all(torch.equal(params[0][k], params[1][k]) for k in params[0])


TIME_COLUMNS = ("steps_per_s", "wall_time_s")


def _without_time(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIME_COLUMNS} for r in rows]


def test_a_killed_flat_baseline_resumes_bit_identically(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("stable_baselines3")
    flat = flat_baseline_module()
    # the evaluation env's state after each evaluation episode: it holds the goals the next ones draw
    eval_states: list = []
    episode = flat.Member._episode

    def episode_then_record(self):
        result = episode(self)
        eval_states.append(repr(self.eval_env.get_state()))
        return result

    monkeypatch.setattr(flat.Member, "_episode", episode_then_record)
    args = ("goal_envs:PointGoal-v0", [3], tmp_path / "whole", 150, FLAT_SETTINGS)
    flat.run(*args, checkpoint_every=1000)
    whole_rows = runs.read_metrics(tmp_path / "whole")
    whole_states, eval_states[:] = list(eval_states), []

    write = flat.Member.save

    def save_then_die(self) -> None:  # a kill right after the first checkpoint is on disk
        write(self)
        raise KeyboardInterrupt

    monkeypatch.setattr(flat.Member, "save", save_then_die)
    out = tmp_path / "killed"
    with pytest.raises(KeyboardInterrupt):
        flat.run(args[0], args[1], out, 150, FLAT_SETTINGS, checkpoint_every=50)  # episodes of 20: mid-episode
    assert not runs.is_done(out)
    monkeypatch.setattr(flat.Member, "save", write)
    assert eval_states == whole_states[:2]  # the evaluation at step 40, before the kill
    eval_states.clear()
    said: list[str] = []
    summary = flat.run(args[0], args[1], out, 150, FLAT_SETTINGS, checkpoint_every=50, log=said.append)
    assert said == ["member 0 (seed 3): resumed at env step 50"]
    assert eval_states == whole_states[2:]  # the evaluation env goes on from its state at the checkpoint
    rows = runs.read_metrics(out)
    # every evaluation, before the checkpoint and after it, is the uninterrupted run's
    assert [(r["env_steps"], r["train_episodes"]) for r in whole_rows] == [(40, 2), (80, 4), (120, 6), (150, 8)]
    assert runs.same_rows(_without_time(rows), _without_time(whole_rows))
    assert summary["env_steps"] == [150] and runs.is_done(out)
    assert summary["cpu_time_s"] > 0 and flat.read_checkpoint(out / "checkpoints" / "member_0.pkl")["finished"]


@pytest.mark.parametrize("env_id, steps, stop_at", [("goal_envs:PointGoal-v0", 150, 50),
                                                    ("PointMaze_UMaze-v3", 420, 350)])
def test_a_resumed_flat_member_equals_the_uninterrupted_one(env_id: str, steps: int, stop_at: int,
                                                           tmp_path: Path) -> None:
    """Parameters, optimiser steps and replay contents: the episode in progress at the checkpoint is
    rebuilt by replaying its actions (the mazes' MuJoCo state and both of their generators included)."""
    pytest.importorskip("stable_baselines3")
    if env_id.startswith("PointMaze"):
        pytest.importorskip("gymnasium_robotics")
    flat = flat_baseline_module()
    cfg = resolve(env_id, "hits", {**FLAT_SETTINGS, "steps": steps}, [{"seed": 1}])
    settings = flat.sac_settings(cfg.steps, envs.episode_length(cfg.env, cfg.env_settings))

    class KilledAfterSaving(flat.Member):
        def save(self) -> None:
            super().save()
            raise KeyboardInterrupt

    whole = flat.Member(cfg, 0, 1, settings, tmp_path / "whole.pkl")
    whole.train(lambda: None, stop_at)
    with pytest.raises(KeyboardInterrupt):
        KilledAfterSaving(cfg, 0, 1, settings, tmp_path / "part.pkl").train(lambda: None, stop_at)
    state = flat.read_checkpoint(tmp_path / "part.pkl")
    assert state["env_steps"] == stop_at
    assert 0 < len(state["episode"]["actions"]) < envs.episode_length(cfg.env, cfg.env_settings)  # mid-episode
    resumed = flat.Member(cfg, 0, 1, settings, tmp_path / "part.pkl", state)
    resumed.train(lambda: None, stop_at)
    a, b = whole.model, resumed.model
    assert a.num_timesteps == b.num_timesteps == steps and a._n_updates == b._n_updates > 0
    pa, pb = a.policy.state_dict(), b.policy.state_dict()
    assert pa.keys() == pb.keys() and all(torch.equal(pa[k], pb[k]) for k in pa)
    assert torch.equal(a.log_ent_coef, b.log_ent_coef)
    ra, rb = a.replay_buffer, b.replay_buffer
    assert ra.pos == rb.pos and all(np.array_equal(ra.observations[k], rb.observations[k]) for k in ra.observations)
    assert np.array_equal(ra.actions, rb.actions) and np.array_equal(ra.ep_length, rb.ep_length)
    assert runs.same_rows(_without_time(whole.rows), _without_time(resumed.rows)) and whole.rows


def test_a_corrupt_flat_baseline_checkpoint_is_a_one_line_error(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "sac"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "flat_baseline.py"), "--env-id", "goal_envs:PointGoal-v0",
           "--seed", "0", "--steps", "70", "--set", "test_frequency=2", "--set", "n_test_episodes=2", "--out", str(out)]
    first = subprocess.run(cmd, cwd=Path(__file__).parent, capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    (out / "DONE").unlink()
    ckpt = out / "checkpoints" / "member_0.pkl"
    ckpt.write_bytes(ckpt.read_bytes()[:40])
    again = subprocess.run(cmd, cwd=Path(__file__).parent, capture_output=True, text=True, timeout=600)
    assert again.returncode == 2
    assert again.stderr.strip() == (f"error: {ckpt}: truncated or garbled: not a flat-baseline checkpoint "
                                    "(UnpicklingError)")
