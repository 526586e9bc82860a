"""The flat baseline: Stable-Baselines3's SAC with hindsight replay on the env, budget, seeds and
evaluation schedule of an asrd run, written as an asrd run folder.

    python benchmarks/flat_baseline.py --env-id PointMaze_UMaze-v3 --seeds 0-4 --steps 300000 --out runs/pm-sac

- The env is the one ``asrd train --env-id`` steps: the same adapter (``envs.external``) with the
  same ``env_settings`` (the env's asrd preset, then ``--set``), so the goal test, the episode end
  at success and the time limit are the same.
- The schedule is asrd's (``asrd.trainer``): every ``test_frequency`` training episodes of a member,
  ``n_test_episodes`` deterministic episodes on its own evaluation env, and one more evaluation when
  its budget of env steps runs out (the episode then in progress counts as a training episode).
  ``test_frequency`` and ``n_test_episodes`` come from the env's HiTS preset (or ``--set``).
- SAC uses SB3's defaults (what a user would run), with HER ``future`` and 4 sampled goals, and
  ``learning_starts`` one episode length (HER samples complete episodes only). One torch thread.
- The run folder has asrd's ``config.yaml`` (``algo: sac_her``), ``metrics.csv`` with
  ``METRIC_COLUMNS`` (NaN for the subgoal columns), ``summary.json`` and ``DONE``, so
  ``asrd summarize`` and ``asrd plot curves`` read it. Members (seeds) train one after another;
  ``wall_time_s`` counts each member's own seconds. An unfinished folder is trained again from the start.
"""

from __future__ import annotations

import math
import time
from importlib import metadata
from pathlib import Path
from typing import Any, Optional

import numpy as np
import torch
import typer

import envs
from asrd import runs
from asrd.config import ConfigError, parse_override, resolve
from asrd.trainer import peak_rss_mb, versions
from asrd_cli.errors import fail
from asrd_cli.train_commands import parse_seeds

ALGO = "sac_her"
HER = {"n_sampled_goal": 4, "goal_selection_strategy": "future"}


def sac_settings(steps: int, episode_length: int) -> dict[str, Any]:
    """SB3's SAC defaults, except a buffer no larger than the budget and learning after one full episode."""
    return {"learning_rate": 3e-4, "buffer_size": min(1_000_000, steps), "learning_starts": episode_length,
            "batch_size": 256, "tau": 0.005, "gamma": 0.99, "train_freq": 1, "gradient_steps": 1, "ent_coef": "auto"}


class Member:
    """One seed: its SAC agent, evaluation env and metric rows, on asrd's evaluation schedule."""

    def __init__(self, cfg, index: int, seed: int, settings: dict[str, Any]) -> None:
        from stable_baselines3 import SAC, HerReplayBuffer
        from stable_baselines3.common.logger import Logger

        env_cls = envs.env_class(cfg.env, cfg.env_settings)
        self.cfg, self.index, self.seed = cfg, index, seed
        self.model = SAC("MultiInputPolicy", env_cls(), replay_buffer_class=HerReplayBuffer,
                         replay_buffer_kwargs=HER, seed=seed, device="cpu", verbose=0, **settings)
        # a logger with no outputs: SB3's default one makes an empty folder in the temp dir per learn call
        self.model.set_logger(Logger(folder=None, output_formats=[]))
        self.eval_env = env_cls()
        self.eval_seed: int | None = int(np.random.SeedSequence((seed, 1)).generate_state(1)[0] % 2**31)
        self.train_episodes = 0
        self.mid_episode = False
        self.window_train: list[bool] = []
        self.rows: list[dict[str, Any]] = []
        self.start = time.perf_counter()
        self.last_wall, self.last_steps = 0.0, 0

    def evaluate(self) -> None:
        results = [self._episode() for _ in range(self.cfg.n_test_episodes)]
        wall, steps = time.perf_counter() - self.start, self.model.num_timesteps
        nan = float("nan")
        self.rows.append({
            "member": self.index, "round": self.train_episodes, "env_steps": steps,
            "train_episodes": self.train_episodes, "eval_success": float(np.mean([s for s, _ in results])),
            "train_success": float(np.mean(self.window_train)) if self.window_train else nan,
            "eval_return": float(np.mean([r for _, r in results])), "n_subgoals": nan, "mean_subgoal_distance": nan,
            "steps_per_s": (steps - self.last_steps) / max(wall - self.last_wall, 1e-9), "wall_time_s": wall,
        })
        self.window_train, self.last_wall, self.last_steps = [], wall, steps

    def _episode(self) -> tuple[bool, float]:
        """One deterministic episode on the evaluation env; its first reset is seeded from the member's seed."""
        obs, _ = self.eval_env.reset(seed=self.eval_seed)
        self.eval_seed = None
        success, ret, done = False, 0.0, False
        while not done:
            action, _ = self.model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = self.eval_env.step(action)
            success, ret, done = success or bool(info["is_success"]), ret + float(reward), terminated or truncated
        return success, ret

    def train(self, on_eval) -> None:
        from stable_baselines3.common.callbacks import BaseCallback

        member = self

        class Schedule(BaseCallback):
            def _on_step(self) -> bool:
                member.mid_episode = not self.locals["dones"][0]
                if not member.mid_episode:
                    member.train_episodes += 1
                    member.window_train.append(bool(self.locals["infos"][0]["is_success"]))
                    if member.train_episodes % member.cfg.test_frequency == 0:
                        member.evaluate()
                        on_eval()
                return True

        self.model.learn(self.cfg.steps, callback=Schedule())
        if self.mid_episode:
            self.train_episodes += 1  # the episode the budget cut short
            self.window_train.append(False)
        if not self.rows or self.rows[-1]["env_steps"] != self.cfg.steps:
            self.evaluate()


def run(env_id: str, seeds: list[int], out: Path, steps: int | None, overrides: dict[str, Any]) -> dict[str, Any]:
    """Train every seed into ``out``; returns the summary (also written to ``out/summary.json``)."""
    torch.set_num_threads(1)
    cfg = resolve(env_id, "hits", {**overrides, **({} if steps is None else {"steps": steps})},
                  [{"seed": s} for s in seeds])
    settings = sac_settings(cfg.steps, envs.episode_length(cfg.env, cfg.env_settings))
    config = {
        "env": cfg.env, "algo": ALGO, "steps": cfg.steps, "test_frequency": cfg.test_frequency,
        "n_test_episodes": cfg.n_test_episodes, "seed": seeds[0],
        "members": [{"seed": s, "quantile": None, "window": None, "srd_multiplier": None, "goal_tolerance_scale": 1.0}
                    for s in seeds],
        "env_settings": cfg.to_dict()["env_settings"], "sac": {**settings, "her": HER},
        "versions": {**versions(), "stable-baselines3": metadata.version("stable-baselines3")},
    }
    if (out / "config.yaml").exists() and {k: v for k, v in runs.read_config(out).items() if k != "versions"} != \
            {k: v for k, v in config.items() if k != "versions"}:
        raise ConfigError(f"--out: {out} holds a run with another configuration; use a new --out")
    runs.write_config(out, config)
    rows: list[dict[str, Any]] = []
    members, cpu_start = [], time.process_time()
    for i, seed in enumerate(seeds):
        member = Member(cfg, i, seed, settings)
        member.train(lambda: runs.write_metrics(out, rows + member.rows, 0))
        rows += member.rows
        runs.write_metrics(out, rows, 0)
        members.append(member)
    summary = {
        "env": cfg.env, "algo": ALGO, "steps": cfg.steps,
        "final_success": [None if math.isnan(x) else x for x in (runs.final_success(rows, i, cfg.steps)
                                                                 for i in range(len(seeds)))],
        "members": config["members"], "env_steps": [m.model.num_timesteps for m in members],
        "wall_time_s": sum(m.rows[-1]["wall_time_s"] for m in members),
        "cpu_time_s": time.process_time() - cpu_start, "peak_rss_mb": peak_rss_mb(),
        "metric": "mean eval success over evaluations in the last 10% of training steps",
    }
    runs.write_summary(out, summary)
    runs.mark_done(out)
    return summary


def main(
    env_id: str = typer.Option(..., help="A gymnasium goal env id or module:Class, as for asrd train --env-id."),
    seed: int = typer.Option(0, help="Seed of a single member."),
    seeds: Optional[str] = typer.Option(None, help="Several members, e.g. 0-4 or 0,3,7."),
    steps: Optional[int] = typer.Option(None, help="Training env steps per member (default: the env's preset)."),
    out: Path = typer.Option(..., help="Run folder."),
    set_: list[str] = typer.Option([], "--set", help="Override a preset value, e.g. env_settings.epsilon0=0.1."),
) -> None:
    """Train SB3 SAC + HER on asrd's env, budget and evaluation schedule; write an asrd run folder."""
    if runs.is_done(out):
        typer.echo(f"{out} is already finished (DONE); nothing to do.")
        return
    try:
        summary = run(env_id, parse_seeds(seed, seeds), out, steps, dict(parse_override(s) for s in set_))
    except ConfigError as exc:
        fail(str(exc))
    typer.echo(f"final success (mean eval success over the last 10% of steps): {summary['final_success']}")


if __name__ == "__main__":
    typer.run(main)
