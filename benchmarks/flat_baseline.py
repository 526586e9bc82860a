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
  ``wall_time_s`` counts each member's own seconds.
- A killed run resumes where it stopped, bit-identically: every ``--checkpoint-every`` env steps a
  member writes ``checkpoints/member_<i>.pkl`` (SAC's parameters and optimisers, the replay buffer,
  its counters, metric rows, the evaluation env's state (the generators of every env inside it),
  the global random states, and the training episode in progress). SB3 keeps no state of the
  training env, so ``EpisodeRecorder`` keeps what rebuilds it: the env's state before the
  episode's reset (its random generators, and whatever else carries over between episodes) and
  the actions since. A resumed member resets a fresh env from that state and replays the actions,
  then goes on as if never stopped.
"""

from __future__ import annotations

import copy
import io
import math
import pickle
import random
import time
from importlib import metadata
from pathlib import Path
from typing import Any, Optional

import gymnasium
import numpy as np
import torch
import typer

import envs
from asrd import runs
from asrd.config import ConfigError, parse_override, resolve
from asrd.provenance import peak_rss_mb, versions
from asrd_cli.errors import fail
from asrd_cli.options import parse_seeds

ALGO = "sac_her"
HER = {"n_sampled_goal": 4, "goal_selection_strategy": "future"}
CHECKPOINT_EVERY = 20_000
MONITOR_FIELDS = ("rewards", "needs_reset", "episode_returns", "episode_lengths", "episode_times", "total_steps")
CHECKPOINT_FORMAT = 3  # 2: the training episode in progress is replayed on resume; 3: the evaluation env's state is the env's own (get_state)


def sac_settings(steps: int, episode_length: int) -> dict[str, Any]:
    """SB3's SAC defaults, except a buffer no larger than the budget and learning after one full episode."""
    return {"learning_rate": 3e-4, "buffer_size": min(1_000_000, steps), "learning_starts": episode_length,
            "batch_size": 256, "tau": 0.005, "gamma": 0.99, "train_freq": 1, "gradient_steps": 1, "ent_coef": "auto"}


def checkpoint_path(out: Path, index: int) -> Path:
    return out / "checkpoints" / f"member_{index}.pkl"


def read_checkpoint(path: Path) -> dict[str, Any] | None:
    """A member's checkpoint, or None if it has none; ``RunFolderError`` if it cannot be read."""
    if not path.exists():
        return None
    try:
        state = pickle.loads(path.read_bytes())
    except Exception as err:  # a torn or foreign file: pickle raises many kinds
        raise runs.RunFolderError(path, f"truncated or garbled: not a flat-baseline checkpoint ({type(err).__name__})")
    if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
        raise runs.RunFolderError(path, f"not a flat-baseline checkpoint of format {CHECKPOINT_FORMAT}")
    return state


class EpisodeRecorder(gymnasium.Wrapper):
    """Keeps what rebuilds the training env mid-episode: its state before the last reset, the reset's
    arguments and the actions since. The env is deterministic given these (as asrd's checkpoints
    between episodes also rely on), so ``replay`` on a fresh env reaches the same state."""

    def __init__(self, env: gymnasium.Env) -> None:
        super().__init__(env)
        self.episode: dict[str, Any] | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        self.episode = {"state": copy.deepcopy(self.env.get_state()), "seed": seed, "options": options, "actions": []}
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        self.episode["actions"].append(np.array(action, copy=True))
        return self.env.step(action)

    def replay(self, episode: dict[str, Any]) -> None:
        """Bring a fresh env to where ``episode`` (a recorded ``self.episode``) left its env."""
        self.env.set_state(copy.deepcopy(episode["state"]))
        self.reset(seed=episode["seed"], options=episode["options"])
        for action in episode["actions"]:
            self.step(action)


class Member:
    """One seed: its SAC agent, evaluation env and metric rows, on asrd's evaluation schedule."""

    def __init__(self, cfg, index: int, seed: int, settings: dict[str, Any], checkpoint: Path,
                 state: dict[str, Any] | None = None) -> None:
        """A new member, or (with ``state``, a checkpoint) one that continues where it stopped."""
        from stable_baselines3 import SAC, HerReplayBuffer
        from stable_baselines3.common.logger import Logger

        env_cls = envs.env_class(cfg.env, cfg.env_settings)
        self.cfg, self.index, self.seed, self.checkpoint = cfg, index, seed, checkpoint
        self.recorder = EpisodeRecorder(env_cls())
        if state is None:
            self.model = SAC("MultiInputPolicy", self.recorder, replay_buffer_class=HerReplayBuffer,
                             replay_buffer_kwargs=HER, seed=seed, device="cpu", verbose=0, **settings)
        else:
            self.model = SAC.load(io.BytesIO(state["model_zip"]), env=self.recorder, device="cpu")
        # a logger with no outputs: SB3's default one makes an empty folder in the temp dir per learn call
        self.model.set_logger(Logger(folder=None, output_formats=[]))
        self.eval_env = env_cls()
        self.eval_seed: int | None = int(np.random.SeedSequence((seed, 1)).generate_state(1)[0] % 2**31)
        self.train_episodes = 0
        self.mid_episode = False  # the last training step left its episode unfinished (the budget may cut it short)
        self.window_train: list[bool] = []
        self.rows: list[dict[str, Any]] = []
        self.start, self.cpu_start = time.perf_counter(), time.process_time()
        self.last_wall, self.last_steps = 0.0, 0
        if state is not None:
            self._restore(state)

    @property
    def wall_s(self) -> float:
        return time.perf_counter() - self.start

    @property
    def cpu_s(self) -> float:
        return time.process_time() - self.cpu_start

    def evaluate(self) -> None:
        results = [self._episode() for _ in range(self.cfg.n_test_episodes)]
        wall, steps = self.wall_s, self.model.num_timesteps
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

    def train(self, on_eval, checkpoint_every: int) -> None:
        """Train to the budget in chunks of ``checkpoint_every`` env steps, writing a checkpoint after each."""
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

        while self.model.num_timesteps < self.cfg.steps:
            chunk = min(checkpoint_every, self.cfg.steps - self.model.num_timesteps)
            self.model.learn(chunk, callback=Schedule(), reset_num_timesteps=False)
            if self.model.num_timesteps < self.cfg.steps:
                self.save()
        if self.mid_episode:
            self.train_episodes += 1  # the episode the budget cut short
            self.window_train.append(False)
        if not self.rows or self.rows[-1]["env_steps"] != self.cfg.steps:
            self.evaluate()

    def save(self) -> None:
        """Write the member's checkpoint (atomically: a kill leaves the previous one intact)."""
        model_zip = io.BytesIO()
        self.model.save(model_zip)
        model = self.model
        state = {
            "format": CHECKPOINT_FORMAT, "env_steps": model.num_timesteps, "model_zip": model_zip.getvalue(),
            "replay_buffer": model.replay_buffer, "train_episodes": self.train_episodes,
            "mid_episode": self.mid_episode, "window_train": self.window_train, "rows": self.rows,
            "eval_seed": self.eval_seed, "eval_env": self.eval_env.get_state(),
            "wall_s": self.wall_s, "cpu_s": self.cpu_s, "last_wall": self.last_wall, "last_steps": self.last_steps,
            "rng": {"numpy": np.random.get_state(), "torch": torch.get_rng_state(), "python": random.getstate()},
            # the training env and SB3's view of it: the episode in progress, the last observation, the
            # episode's rewards so far (SB3's Monitor) and the action space's generator (SB3 reseeds it on load)
            "episode": self.recorder.episode, "last_obs": model._last_obs,
            "last_original_obs": model._last_original_obs, "last_episode_starts": model._last_episode_starts,
            "monitor": {k: getattr(self._monitor, k) for k in MONITOR_FIELDS},
            "action_space_rng": model.action_space.np_random.bit_generator.state,
        }
        runs.atomic_write_bytes(self.checkpoint, pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL))

    @property
    def _monitor(self):
        """The Monitor wrapper SB3 put around the recorder (it counts the episode's rewards)."""
        return self.model.get_env().envs[0]

    def _restore(self, state: dict[str, Any]) -> None:
        """Continue from a checkpoint (its model already loaded): its buffer, counters, training env and
        random states."""
        model = self.model
        state["replay_buffer"].set_env(model.get_env())
        model.replay_buffer = state["replay_buffer"]
        self.recorder.replay(state["episode"])
        model._last_obs, model._last_original_obs = state["last_obs"], state["last_original_obs"]
        model._last_episode_starts = state["last_episode_starts"]
        for key, value in state["monitor"].items():
            setattr(self._monitor, key, value)
        model.action_space.np_random.bit_generator.state = state["action_space_rng"]
        self.eval_env.set_state(state["eval_env"])
        self.eval_seed, self.train_episodes = state["eval_seed"], state["train_episodes"]
        self.mid_episode, self.window_train, self.rows = state["mid_episode"], state["window_train"], state["rows"]
        self.start, self.cpu_start = time.perf_counter() - state["wall_s"], time.process_time() - state["cpu_s"]
        self.last_wall, self.last_steps = state["last_wall"], state["last_steps"]
        np.random.set_state(state["rng"]["numpy"])
        torch.set_rng_state(state["rng"]["torch"])
        random.setstate(state["rng"]["python"])


def run(env_id: str, seeds: list[int], out: Path, steps: int | None, overrides: dict[str, Any],
        checkpoint_every: int = CHECKPOINT_EVERY, log=print) -> dict[str, Any]:
    """Train every seed into ``out``, resuming from its checkpoints; returns the summary (also written
    to ``out/summary.json``)."""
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
    finished: list[dict[str, Any]] = []  # per member: env_steps, wall_s, cpu_s
    for i, seed in enumerate(seeds):
        path = checkpoint_path(out, i)
        state = read_checkpoint(path)
        if state is not None and state.get("finished"):
            member_rows = state["rows"]
        else:
            member = Member(cfg, i, seed, settings, path, state)
            if state is not None:
                log(f"member {i} (seed {seed}): resumed at env step {state['env_steps']}")
            member.train(lambda: runs.write_metrics(out, rows + member.rows, 0), checkpoint_every)
            member_rows = member.rows
            state = {"format": CHECKPOINT_FORMAT, "finished": True, "rows": member_rows,
                     "env_steps": member.model.num_timesteps, "wall_s": member.wall_s, "cpu_s": member.cpu_s}
            runs.atomic_write_bytes(path, pickle.dumps(state))  # the finished member's rows, without its model
        rows += member_rows
        runs.write_metrics(out, rows, 0)
        finished.append(state)
    summary = {
        "env": cfg.env, "algo": ALGO, "steps": cfg.steps,
        "final_success": [None if math.isnan(x) else x for x in (runs.final_success(rows, i, cfg.steps)
                                                                 for i in range(len(seeds)))],
        "members": config["members"], "env_steps": [s["env_steps"] for s in finished],
        "wall_time_s": sum(s["wall_s"] for s in finished), "cpu_time_s": sum(s["cpu_s"] for s in finished),
        "peak_rss_mb": peak_rss_mb(), "metric": "mean eval success over evaluations in the last 10% of training steps",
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
    checkpoint_every: int = typer.Option(CHECKPOINT_EVERY, min=1, help="Env steps between a member's checkpoints."),
) -> None:
    """Train SB3 SAC + HER on asrd's env, budget and evaluation schedule; write an asrd run folder."""
    if runs.is_done(out):
        typer.echo(f"{out} is already finished (DONE); nothing to do.")
        return
    try:
        summary = run(env_id, parse_seeds(seed, seeds), out, steps, dict(parse_override(s) for s in set_),
                      checkpoint_every, log=typer.echo)
    except (ConfigError, runs.RunFolderError) as exc:
        fail(str(exc))
    typer.echo(f"final success (mean eval success over the last 10% of steps): {summary['final_success']}")


if __name__ == "__main__":
    typer.run(main)
