"""``--env-workers``: members' envs stepped in worker processes train every member bit-identically to
envs stepped in the training process, across a checkpoint and resume too."""

from __future__ import annotations

from pathlib import Path

import pytest

from asrd.config import resolve
from asrd.device import Runtime
from asrd.env_workers import EnvPool
from asrd.trainer import Trainer, open_run
from test_fingerprint import sha256, state_blocks

SMALL = {"test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 3, "low.batch_size": 32,
         "top.batch_size": 16, "low.learning_starts": 0, "top.learning_starts": 0,
         "low.grad_steps_per_env_step": 0.05, "top.grad_steps_per_env_step": 0.05}
MEMBERS = [{"seed": 21}, {"seed": 22, "quantile": 0.3, "window": 5}, {"seed": 23, "quantile": 0.5, "window": 5}]
TIMING = ("steps_per_s", "wall_time_s")
POINT = "goal_envs:PointGoal-v0"  # tests/goal_envs.py: 20-step episodes, many rounds in few steps


def _cfg(env: str = "drawbridge", steps: int = 3000):
    return resolve(env, "hac", {**SMALL, "steps": steps}, MEMBERS)


def _results(trainer: Trainer) -> tuple[str, list[str]]:
    """The hash of the whole final state (``test_fingerprint``) and the metric rows but their timings
    (as text: a NaN equals a NaN)."""
    rows = [repr({k: v for k, v in r.items() if k not in TIMING}) for r in trainer.metrics]
    return sha256(state_blocks(trainer)), rows


def _trained(cfg, runtime: Runtime | None) -> Trainer:
    trainer = Trainer(cfg, runtime=runtime)
    try:
        trainer.run()
    finally:
        trainer.close()
    return trainer


def test_members_train_bit_identically_with_their_envs_in_workers() -> None:
    alone = _results(_trained(_cfg(), None))
    pooled = _results(_trained(_cfg(), Runtime(env_workers=2)))
    assert pooled == alone
    assert len(alone[1]) >= 2 * len(MEMBERS)  # each member was evaluated more than once


def test_a_run_with_env_workers_resumes_in_process_to_the_same_end(tmp_path: Path) -> None:
    """The envs' states go through the workers into a checkpoint and back into in-process envs."""
    cfg = _cfg(POINT, 400)
    first = open_run(cfg, tmp_path / "run", runtime=Runtime(env_workers=2))
    try:
        first.run(stop_after_rounds=3)
        assert first.last_checkpoint == 3
    finally:
        first.close()
    resumed = open_run(cfg, tmp_path / "run", runtime=Runtime(env_workers=0))
    assert resumed.round == 3
    resumed.run()
    assert _results(resumed) == _results(_trained(cfg, None))


def test_an_error_in_a_worker_is_raised_in_the_training_process() -> None:
    pool = EnvPool(1, "drawbridge")
    try:
        env = pool.make(0)
        obs, _ = env.reset(seed=3)
        assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
        with pytest.raises(AttributeError):
            pool.call(env, "no_such_method")
        assert env.get_state() is not None  # the worker serves on after the error
    finally:
        pool.close()
