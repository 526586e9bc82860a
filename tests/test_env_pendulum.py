"""Behaviour tests of the MuJoCo pendulum env (asrd/Pendulum-v1)."""

from __future__ import annotations

import math
import pickle
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import envs  # noqa: F401  (registers the asrd/ ids)
from asrd.config import delta_t_max, low_budget, resolve
from envs.checks import pendulum as checks
from envs.pendulum import ANGLE_TOL, HIERARCHY, PendulumEnv, wrap_angle


def _rollout(env: PendulumEnv, seed: int, n: int = 40) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(123)
    out = [np.concatenate([obs["observation"], obs["desired_goal"]])]
    for _ in range(n):
        obs, *_ = env.step(rng.uniform(-2, 2, 1))
        out.append(np.concatenate([obs["observation"], obs["desired_goal"]]))
    return np.array(out)


def test_check_env_passes():
    env = gymnasium.make("asrd/Pendulum-v1")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env.unwrapped, skip_render_check=True)
    assert env.spec.max_episode_steps == 1000


def test_seeding():
    a = _rollout(PendulumEnv(), 5)
    b = _rollout(PendulumEnv(), 5)
    c = _rollout(PendulumEnv(), 6)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a[0], c[0])


def test_reset_distribution():
    env = PendulumEnv()
    for seed in range(30):
        obs, _ = env.reset(seed=seed)
        q = math.atan2(obs["observation"][1], obs["observation"][0]) % (2 * math.pi)
        assert math.pi / 4 - 0.01 <= q <= 7 * math.pi / 4 + 0.01
        assert abs(obs["desired_goal"][0]) <= math.radians(16) and abs(obs["desired_goal"][1]) <= 0.6
        assert env.observation_space.contains(obs)


@pytest.mark.parametrize("row", checks.reference_rows(), ids=lambda r: r.quantity)
def test_fidelity_rows(row):
    assert row.ok, f"{row.quantity}: ref {row.reference} ours {row.ours} tol {row.tolerance}"


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 11])
def test_scripted_controller_reaches_goal(seed):
    assert checks.run_controller(seed) is not None


def test_episode_truncates_at_1000():
    env = PendulumEnv()
    env.reset(seed=0)
    zero = np.zeros(1)
    for t in range(1, 1001):
        _, r, term, trunc, info = env.step(zero)
        assert not term and r == -1.0 and info == {"is_success": False}
        assert trunc == (t == 1000)


def test_hierarchy_mapping_and_edge_cases():
    assert HIERARCHY.low_obs_indices == (0, 1, 2)
    assert HIERARCHY.top_budget == {"hac": 27, "hits": 22}
    assert low_budget(resolve("pendulum", "hac")) == 38
    assert delta_t_max(resolve("pendulum", "hits")) == pytest.approx(1000 / 22)
    np.testing.assert_array_equal(HIERARCHY.epsilon0, [0.16580627893946132, 0.6])
    obs = np.array([
        [math.cos(0.3), math.sin(0.3), 2.0],
        [math.cos(-2.5), math.sin(-2.5), -20.0],
        [-1.0, 0.0, 16.0],        # sin exactly 0 while hanging: np.sign(0) = 0 gives angle 0
        [1.0, 0.0, 0.0],
        [-1.0, -1e-12, 0.0],      # just below -pi side: arccos(-1) * -1 = -pi, wrapped to +pi
    ])
    sg = HIERARCHY.achieved_subgoal(obs)
    np.testing.assert_allclose(sg[0], [0.3, 2.0], atol=1e-12)
    np.testing.assert_allclose(sg[1], [-2.5, -15.0], atol=1e-12)
    np.testing.assert_array_equal(sg[2], [0.0, 15.0])
    np.testing.assert_array_equal(sg[3], [0.0, 0.0])
    assert sg[4, 0] == pytest.approx(math.pi)
    assert HIERARCHY.achieved_subgoal(obs[0]).shape == (2,)


def test_wrap_matches_original_rule():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-0.1) == pytest.approx(-0.1)
    assert wrap_angle(4 * math.pi + 0.2) == pytest.approx(0.2)


def test_achieved_goal_is_wrapped_raw_obs_is_not():
    env = PendulumEnv()
    obs, _ = env.reset_to(2 * math.pi + 3.0, 20.0)
    assert obs["achieved_goal"][0] == pytest.approx(wrap_angle(float(env._data.qpos[0])))
    assert obs["achieved_goal"][1] == 15.0
    assert float(env._data.qpos[0]) > 2 * math.pi


def test_goal_tolerance_scale_changes_success():
    ag = np.array([[0.15, 0.0], [0.03, 0.1], [0.0, 0.5]])
    dg = np.zeros((3, 2))
    np.testing.assert_array_equal(PendulumEnv().compute_reward(ag, dg, None), [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(PendulumEnv(goal_tolerance_scale=0.25).compute_reward(ag, dg, None),
                                  [-1.0, 0.0, -1.0])
    env = PendulumEnv()
    assert env.compute_reward(np.array([ANGLE_TOL, 0.6]), np.zeros(2), None) == 0.0  # inclusive
    assert env.compute_reward(np.array([ANGLE_TOL + 1e-9, 0.0]), np.zeros(2), None) == -1.0
    # the step's success agrees with compute_reward, also under a scale
    env = PendulumEnv(goal_tolerance_scale=0.5)
    env.reset_to(0.0, 0.0, goal=np.array([0.0, 0.0]))
    obs, r, term, _, info = env.step(np.zeros(1))
    assert r == env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == 0.0 and term


def test_state_round_trip_and_pickle():
    env = PendulumEnv()
    _rollout(env, 9, 10)
    state = pickle.loads(pickle.dumps(env.get_state()))
    expected = [_rollout_noseed(env) for _ in range(2)]
    other = PendulumEnv()
    other.reset(seed=1234)
    other.set_state(state)
    got = [_rollout_noseed(other) for _ in range(2)]
    np.testing.assert_array_equal(np.array(expected), np.array(got))
    clone = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(_rollout_noseed(clone), _rollout_noseed(env))


def _rollout_noseed(env: PendulumEnv, n: int = 15) -> np.ndarray:
    obs, _ = env.reset()
    out = [obs["observation"]]
    for k in range(n):
        obs, *_ = env.step(np.array([math.sin(k)]))
        out.append(obs["observation"])
    return np.array(out)


def test_render_headless_and_subgoal():
    env = PendulumEnv(render_mode="rgb_array")
    env.reset(seed=0)
    assert env._renderer is None  # created lazily
    img = env.render()
    assert img.shape == (480, 480, 3) and img.dtype == np.uint8 and img.std() > 5
    env.set_render_subgoal(np.array([1.0, 0.0]), time_left=0.5)
    img2 = env.render()
    assert np.abs(img2.astype(int) - img).sum() > 1000
    env.set_render_subgoal(None)
    np.testing.assert_array_equal(env.render(), img)
    env.get_state()
    pickle.dumps(env)  # the renderer does not break pickling
    env.close()
    assert PendulumEnv().render() is None
