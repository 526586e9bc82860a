"""Replay memory: growth, FIFO order, and the compact low-level layout reproducing every transition."""

from __future__ import annotations

import numpy as np
import pytest

from asrd import her
from asrd.replay import LowLevelReplay, ReplayBuffer
from asrd.srd import Criterion


def test_buffer_grows_as_data_arrives_then_is_fifo() -> None:
    buf = ReplayBuffer(10_000, {"x": ((3,), np.dtype(np.float32))})
    assert buf.nbytes() == 0  # nothing allocated up front
    buf.add({"x": np.ones((5, 3))})
    assert len(buf) == 5 and buf.nbytes() < 10_000 * 3 * 4
    small = ReplayBuffer(4, {"x": ((), np.dtype(np.int64))})
    small.add({"x": np.arange(3)})
    small.add({"x": np.arange(3, 7)})  # 7 rows into 4 places: the oldest three leave
    assert len(small) == 4
    assert sorted(small.data["x"].tolist()) == [3, 4, 5, 6]
    small.add({"x": np.array([7])})
    assert sorted(small.data["x"].tolist()) == [4, 5, 6, 7]


def _episode(n: int, rng: np.random.Generator, timed: bool) -> her.LowEpisode:
    obs = rng.normal(size=(n + 1, 5))
    achieved = obs[1:, :2] + 0.01 * rng.normal(size=(n, 2))
    time_left = 7.3 - np.arange(n + 1) if timed else None
    return her.LowEpisode(obs, rng.uniform(-1, 1, (n, 1)), achieved, np.array([0.2, -0.1]), time_left)


@pytest.mark.parametrize("timed", [False, True])
def test_compact_low_replay_reassembles_every_transition(timed: bool) -> None:
    rng = np.random.default_rng(0)
    crit = Criterion(((0,), (1,)), np.array([0.3, 0.3]), ("a", "b"))
    dt_max = 20.0
    replay = LowLevelReplay(1000, 5, 2, 1, dt_max if timed else None)
    expected = []
    for n in (4, 1, 6):
        ep = _episode(n, rng, timed)
        if timed:
            out = her.hits_low_transitions(ep, crit, crit.epsilon0, "future", 3, rng, dt_max)
        else:
            out = her.hac_low_transitions(ep, crit, crit.epsilon0, "future", 3, rng)
        replay.add_episode(ep.obs, out)
        expected.append(out)
    want = {k: np.concatenate([e[k] for e in expected]) for k in ("obs", "act", "rew", "done", "obs_next")}
    got = replay.take(np.arange(len(replay)))
    assert len(replay) == len(want["obs"])
    for key in ("obs", "act", "rew", "done"):
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
    # the next observation's time is derived (time − 2/Δt_max): equal up to float32 rounding
    np.testing.assert_allclose(got["obs_next"], want["obs_next"], rtol=0, atol=2e-6)
    if not timed:
        np.testing.assert_array_equal(got["obs_next"], want["obs_next"])


def _batch_arrays(batch_size: int, obs_dim: int, act_dim: int) -> dict[str, np.ndarray]:
    return {"obs": np.full((batch_size, obs_dim), np.nan, np.float32), "act": np.empty((batch_size, act_dim), np.float32),
            "rew": np.empty(batch_size, np.float32), "done": np.empty(batch_size, np.float32),
            "obs_next": np.full((batch_size, obs_dim), np.nan, np.float32)}


@pytest.mark.parametrize("timed", [False, True])
def test_sampling_draws_uniform_indices_and_fills_the_batch_as_take_does(timed: bool) -> None:
    rng = np.random.default_rng(3)
    crit = Criterion(((0,), (1,)), np.array([0.3, 0.3]), ("a", "b"))
    low = LowLevelReplay(1000, 5, 2, 1, 20.0 if timed else None)
    for n in (5, 3, 8):
        ep = _episode(n, rng, timed)
        out = (her.hits_low_transitions(ep, crit, crit.epsilon0, "future", 3, rng, 20.0) if timed
               else her.hac_low_transitions(ep, crit, crit.epsilon0, "future", 3, rng))
        low.add_episode(ep.obs, out)
    top = ReplayBuffer(1000, {"obs": ((4,), np.dtype(np.float32)), "act": ((2,), np.dtype(np.float32)),
                              "rew": ((), np.dtype(np.float32)), "done": ((), np.dtype(np.float32)),
                              "obs_next": ((4,), np.dtype(np.float32))})
    top.add({"obs": rng.normal(size=(30, 4)), "act": rng.normal(size=(30, 2)), "rew": -rng.integers(0, 2, 30),
             "done": rng.integers(0, 2, 30), "obs_next": rng.normal(size=(30, 4))})
    for replay, act_dim in ((low, 1), (top, 2)):
        batch = _batch_arrays(64, replay.obs_dim, act_dim)
        draw = np.random.default_rng(11)
        replay.sample(draw, batch)
        idx = np.random.default_rng(11).integers(0, len(replay), size=64)  # the same stream, the same draws
        want = replay.take(idx)
        for key in batch:
            np.testing.assert_array_equal(batch[key], want[key], err_msg=key)


def test_compact_low_replay_needs_less_memory() -> None:
    rng = np.random.default_rng(1)
    crit = Criterion(((0, 1), (2, 3)), np.array([0.05, 0.2]), ("p", "v"))
    replay = LowLevelReplay(10**6, 13, 4, 1, 50.0)
    n_transitions = 0
    for _ in range(50):
        n = 20
        obs = rng.normal(size=(n + 1, 13))
        ep = her.LowEpisode(obs, rng.uniform(-1, 1, (n, 1)), obs[1:, 9:13], obs[5, 9:13], 20.0 - np.arange(n + 1))
        out = her.hits_low_transitions(ep, crit, crit.epsilon0, "future", 3, rng, 50.0)
        replay.add_episode(obs, out)
        n_transitions += len(out["obs"])
    full_bytes_per_transition = (18 + 1 + 1 + 1 + 18) * 4
    used = sum(v[: len(replay)].nbytes for k, v in replay.transitions.data.items())
    used += replay.table.data["obs"][: len(replay.table)].nbytes
    assert used < 0.35 * n_transitions * full_bytes_per_transition
