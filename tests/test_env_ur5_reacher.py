"""Behaviour tests of the MuJoCo UR5 reacher env (asrd/UR5Reacher-v1)."""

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
from envs.checks import ur5_reacher as checks
from envs.ur5_reacher import (HIERARCHY, JOINT_TOL, UR5ReacherEnv, bound_angle, goal_is_valid, joint_points,
                              wrist_height)


def _rollout(env: UR5ReacherEnv, seed: int | None, n: int = 20) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(7)
    out = [np.concatenate([obs["observation"], obs["desired_goal"]])]
    for _ in range(n):
        obs, *_ = env.step(rng.uniform(env.action_space.low, env.action_space.high))
        out.append(np.concatenate([obs["observation"], obs["desired_goal"]]))
    return np.array(out)


def test_check_env_passes():
    env = gymnasium.make("asrd/UR5Reacher-v1")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env.unwrapped, skip_render_check=True)
    assert env.spec.max_episode_steps == 600


def test_seeding():
    a = _rollout(UR5ReacherEnv(), 5)
    b = _rollout(UR5ReacherEnv(), 5)
    c = _rollout(UR5ReacherEnv(), 6)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a[0], c[0])


def test_reset_and_goal_distribution():
    env = UR5ReacherEnv()
    for seed in range(40):
        obs, _ = env.reset(seed=seed)
        g = obs["desired_goal"]
        assert goal_is_valid(g) and abs(g[0]) > math.pi / 4 and wrist_height(g[1], g[2]) > 0.15
        assert abs(float(env._data.qpos[0])) <= math.pi / 8 + 1e-3
        assert env.observation_space.contains(obs)


def test_goal_rejection_rate():
    env = UR5ReacherEnv()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    from envs.ur5_reacher import GOAL_HIGH, GOAL_LOW
    samples = rng.uniform(GOAL_LOW, GOAL_HIGH, (4000, 3))
    rate = np.mean([goal_is_valid(s) for s in samples])
    assert 0.58 < rate < 0.66  # about 61.8% in the original


@pytest.mark.parametrize("row", checks.reference_rows(), ids=lambda r: r.quantity)
def test_fidelity_rows(row):
    assert row.ok, f"{row.quantity}: ref {row.reference} ours {row.ours} tol {row.tolerance}"


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 17])
def test_scripted_controller_reaches_goal(seed):
    assert checks.run_controller(seed) is not None


def test_floor_friction_blocks_pan_while_resting():
    env = UR5ReacherEnv()
    env.reset_to((0.0, 0.00322757851, -0.127944547))
    for _ in range(20):
        env.step(np.zeros(3))
    for _ in range(10):
        obs, *_ = env.step(np.array([3.15, 0.0, 0.0]))
    assert abs(obs["observation"][0]) < 0.05


def test_wrist_fk_matches_mujoco():
    env = UR5ReacherEnv()
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = rng.uniform(-3, 3, 3)
        env._data.qpos[:] = q
        import mujoco
        mujoco.mj_kinematics(env._model, env._data)
        np.testing.assert_allclose(joint_points(q)[2], env._data.site("wrist").xpos, atol=1e-9)
        np.testing.assert_allclose(joint_points(q)[1], env._data.body("forearm_link").xpos, atol=1e-9)


def test_episode_truncates_at_600():
    env = UR5ReacherEnv()
    env.reset(seed=0)
    zero = np.zeros(3)
    for t in range(1, 601):
        _, r, term, trunc, _ = env.step(zero)
        assert not term and r == -1.0
        assert trunc == (t == 600)


def test_hierarchy_mapping_and_edge_cases():
    assert HIERARCHY.low_obs_indices == (0, 1, 2, 3, 4, 5)
    assert HIERARCHY.top_budget == {"hac": 24, "hits": 24}
    assert low_budget(resolve("ur5reacher", "hac")) == 25 and delta_t_max(resolve("ur5reacher", "hits")) == 25
    np.testing.assert_array_equal(HIERARCHY.epsilon0, [0.174532925] * 3 + [2.0] * 3)
    np.testing.assert_allclose(HIERARCHY.subgoal_high, [2 * math.pi] * 3 + [4.0] * 3)
    obs = np.array([
        [7.0, -7.0, 0.5, 5.0, -5.0, 1.0],
        [-3.5, 2 * math.pi, 0.0, 0.0, 4.0, -4.0],
    ])
    sg = HIERARCHY.achieved_subgoal(obs)
    np.testing.assert_allclose(sg[0], [7.0 - 2 * math.pi, -(7.0 - 2 * math.pi), 0.5, 4.0, -4.0, 1.0])
    np.testing.assert_allclose(sg[1], [-3.5, 0.0, 0.0, 0.0, 4.0, -4.0], atol=1e-12)  # sign kept, not wrapped
    assert HIERARCHY.achieved_subgoal(obs[0]).shape == (6,)
    np.testing.assert_allclose(bound_angle(np.array([-3.5])), [-3.5])


def test_goal_tolerance_scale_changes_success():
    ag = np.array([[0.15, 0.0, 0.0], [0.03, -0.03, 0.0], [-3.5, 0.0, 0.0]])
    dg = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [2 * math.pi - 3.5, 0.0, 0.0]])
    np.testing.assert_array_equal(UR5ReacherEnv().compute_reward(ag, dg, None), [0.0, 0.0, -1.0])
    np.testing.assert_array_equal(UR5ReacherEnv(goal_tolerance_scale=0.25).compute_reward(ag, dg, None),
                                  [-1.0, 0.0, -1.0])
    env = UR5ReacherEnv()
    assert env.compute_reward(np.full(3, JOINT_TOL), np.zeros(3), None) == 0.0  # inclusive
    assert env.compute_reward(np.array([JOINT_TOL + 1e-9, 0, 0]), np.zeros(3), None) == -1.0
    # the step's own success test agrees with compute_reward, also under a scale
    for scale in (1.0, 0.5):
        env = UR5ReacherEnv(goal_tolerance_scale=scale)
        env.reset_to((1.0, -math.pi / 2, 0.0), goal=np.array([1.0 + 0.12, -math.pi / 2, 0.0]))
        obs, r, term, _, info = env.step(np.zeros(3))
        assert r == env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        assert term == (scale == 1.0)


def test_state_round_trip_and_pickle():
    env = UR5ReacherEnv()
    _rollout(env, 9, 10)
    state = pickle.loads(pickle.dumps(env.get_state()))
    expected = [_rollout(env, None) for _ in range(2)]
    other = UR5ReacherEnv()
    other.reset(seed=4321)
    _rollout(other, None)
    other.set_state(state)
    got = [_rollout(other, None) for _ in range(2)]
    np.testing.assert_array_equal(np.array(expected), np.array(got))
    clone = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(_rollout(clone, None), _rollout(env, None))


def test_render_headless_and_subgoal():
    env = UR5ReacherEnv(render_mode="rgb_array")
    env.reset(seed=0)
    assert env._renderer is None
    img = env.render()
    assert img.shape == (480, 480, 3) and img.dtype == np.uint8 and img.std() > 5
    env.set_render_subgoal(np.array([1.5, -0.6, 0.2, 0.0, 0.0, 0.0]), time_left=0.0)
    img2 = env.render()
    assert np.abs(img2.astype(int) - img).sum() > 1000
    env.set_render_subgoal(None)
    np.testing.assert_array_equal(env.render(), img)
    pickle.dumps(env)
    env.close()
    assert UR5ReacherEnv().render() is None
