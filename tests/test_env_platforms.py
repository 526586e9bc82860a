"""Behaviour tests of the Platforms env (pymunk reimplementation of the Box2D original)."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import envs  # noqa: F401  (registers the asrd/ ids)
from asrd.config import delta_t_max, low_budget, resolve
from asrd.srd import make_criterion
from envs.checks import platforms as checks
from envs.platforms import HIERARCHY, MAX_ACT_TIME, PlatformsEnv


def _rollout(env: PlatformsEnv, actions: np.ndarray, seed: int | None = None) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    out = [np.concatenate([obs["observation"], obs["desired_goal"]])]
    for a in actions:
        obs, _, terminated, truncated, _ = env.step(a)
        out.append(np.concatenate([obs["observation"], obs["desired_goal"]]))
        if terminated or truncated:
            break
    return np.array(out)


def test_check_env_passes():
    env = gymnasium.make("asrd/Platforms-v1")
    assert env.spec.max_episode_steps == 500
    with pytest.warns(UserWarning):  # platform velocities are declared unbounded, as in the original
        check_env(env.unwrapped)
    with pytest.warns(UserWarning):
        check_env(gymnasium.make("asrd/Platforms-v1", render_mode="rgb_array").unwrapped)


def test_seeding():
    acts = np.random.default_rng(1).uniform(-1, 1, (200, 1))
    a = _rollout(PlatformsEnv(), acts, seed=3)
    b = _rollout(PlatformsEnv(), acts, seed=3)
    c = _rollout(PlatformsEnv(), acts, seed=4)
    np.testing.assert_array_equal(a, b)
    assert a[0, -2] != c[0, -2]  # the goal x is random
    np.testing.assert_array_equal(a[:, :13], c[:, :13])  # the dynamics do not depend on the goal
    goals = [PlatformsEnv().reset(seed=s)[0]["desired_goal"] for s in range(200)]
    xs = np.array(goals)[:, 0]
    assert xs.min() >= -0.6 and xs.max() <= -0.4 and xs.std() > 0.04
    assert all(g[1] == 0.45 for g in goals)


@pytest.mark.parametrize("row", checks.rows(), ids=lambda r: r.quantity)
def test_fidelity_row(row):
    assert row.ok, f"{row.quantity}: reference {row.reference}, ours {row.ours}, tolerance {row.tolerance}"


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 11, 23])
def test_scripted_controller_reaches_goal(seed):
    assert checks.scripted_controller(seed=seed) is not None


@pytest.mark.parametrize("goal_x", [-0.6, -0.4])
def test_scripted_controller_goal_range_ends(goal_x):
    env = PlatformsEnv()
    orig_reset = env.reset

    def reset(**kwargs):
        obs, info = orig_reset(**kwargs)
        env._goal = (goal_x, 0.45)
        env._goal_arr = np.array(env._goal)
        obs["desired_goal"] = env._goal_arr.copy()
        return obs, info

    env.reset = reset
    assert checks.scripted_controller(env, seed=0) is not None


def test_stale_platform_obs_and_trigger():
    env = PlatformsEnv()
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs["observation"][1:9], 0.0)
    obs, *_ = env.step(np.array([0.0]))
    assert obs["observation"][1] == 0.75 and obs["observation"][5] == 0.25
    # platform1 at rest at the top: y = 0.35 exactly, vy = 0
    assert obs["observation"][6] == pytest.approx(0.35) and obs["observation"][8] == 0.0
    for _ in range(30):
        obs, *_ = env.step(np.array([0.3]))
    last = obs["observation"][1:9].copy()
    obs, _ = env.reset(seed=1)
    np.testing.assert_array_equal(obs["observation"][1:9], last)
    np.testing.assert_array_equal(env.get_state()["platform_obs"], last)
    assert not env._trigger_active and env._trigger_time == 0.0


def test_trigger_cycle_and_velocity_quirk():
    env = PlatformsEnv()
    env.reset(seed=0)
    act = np.ones(1)
    for _ in range(45):  # trigger activates at step index 44
        obs, *_ = env.step(act)
    assert env._trigger_active and env._trigger_time == 0.0
    obs, *_ = env.step(np.array([0.0]))
    tau = 0.0  # platform1 was placed with tau = 0 in this step
    assert obs["observation"][8] == pytest.approx(-0.75 * math.sin(2 * tau / 60))
    for _ in range(20):
        obs, *_ = env.step(np.array([0.0]))
    tau = env._trigger_time - 1.0
    # velocity amplitude 0.75 (the original's wrong omega), position amplitude 0.25 with omega 2
    assert obs["observation"][8] == pytest.approx(-0.75 * math.sin(2 * tau / 60))
    y = 0.1 + 0.25 * math.cos(2 * tau / 60)
    assert obs["observation"][6] == pytest.approx(y + obs["observation"][8] / 60)
    steps = 0
    while env._trigger_active:
        env.step(np.array([0.0]))
        steps += 1
    assert env._trigger_time == 189.0 and math.ceil(MAX_ACT_TIME) == 189
    obs, *_ = env.step(np.array([0.0]))
    assert obs["observation"][6] == pytest.approx(0.1 + 0.25 * math.cos(6.3)) and obs["observation"][8] == 0.0


def test_velocity_clipped_after_step():
    env = PlatformsEnv()
    env.reset(seed=0)
    xs = [env.step(np.array([1.0]))[0]["observation"][9] for _ in range(20)]
    dx = np.diff(xs)[-5:]
    assert np.all(dx > 0.9 / 60 * 1.1)  # displacement uses the unclipped velocity (~1.08 m/s)


def test_hierarchy_view():
    assert HIERARCHY.low_obs_indices == tuple(range(13))
    assert HIERARCHY.norm_groups == ((0, 1), (2, 3))
    np.testing.assert_array_equal(HIERARCHY.epsilon0, [0.05, 0.2])
    assert HIERARCHY.top_budget == {"hac": 10, "hits": 10}
    assert low_budget(resolve("platforms", "hac")) == 50 and delta_t_max(resolve("platforms", "hits")) == 50
    obs = np.arange(26, dtype=float).reshape(2, 13) / 10.0 - 1.0
    obs[1, 11] = 5.0  # out-of-range values are passed through (no clipping in the original)
    sub = HIERARCHY.achieved_subgoal(obs)
    np.testing.assert_array_equal(sub, obs[:, 9:13])
    sub[0, 0] = 99.0
    assert obs[0, 9] != 99.0
    d = make_criterion(HIERARCHY).distances(np.zeros(4), np.array([0.03, 0.04, 0.12, 0.16]))
    np.testing.assert_allclose(d, [0.05, 0.2])


def test_goal_tolerance_scale():
    env = PlatformsEnv()
    fine = PlatformsEnv(goal_tolerance_scale=0.25)
    ag = np.array([[-0.5, 0.45], [-0.47, 0.49], [-0.5, 0.46], [-0.5, 0.38]])
    dg = np.tile([-0.5, 0.45], (4, 1))
    np.testing.assert_array_equal(env.compute_reward(ag, dg, {}), [0, 0, 0, -1])
    np.testing.assert_array_equal(fine.compute_reward(ag, dg, {}), [0, -1, 0, -1])
    assert env.compute_reward(np.array([-0.5, 0.5]), np.array([-0.5, 0.45]), {}) == 0.0  # inclusive
    coarse_steps = checks.scripted_controller(env, seed=0)
    fine_steps = checks.scripted_controller(PlatformsEnv(goal_tolerance_scale=0.2), seed=0)
    assert coarse_steps is not None and (fine_steps is None or fine_steps > coarse_steps)


def test_state_round_trip_at_episode_boundary():
    import pickle

    acts = np.random.default_rng(0).uniform(-1, 1, (600, 1))
    env = PlatformsEnv()
    _rollout(env, acts[:500], seed=5)
    _rollout(env, acts[:137])  # end an episode early: stale platform obs carry over
    state = pickle.loads(pickle.dumps(env.get_state()))
    expected = [_rollout(env, acts[:300]), _rollout(env, acts[300:])]
    other = PlatformsEnv()
    _rollout(other, acts[::-1][:250], seed=99)  # a different history
    other.set_state(state)
    got = [_rollout(other, acts[:300]), _rollout(other, acts[300:])]
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(g, e)


def test_render():
    env = PlatformsEnv(render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(50):
        env.step(np.array([1.0]))
    img = env.render()
    assert img.shape == (450, 600, 3) and img.dtype == np.uint8
    assert img.std() > 10
    env.set_render_subgoal(np.array([-0.5, 0.0, 0.5, 0.0]), time_left=0.5)
    assert np.abs(env.render().astype(int) - img).sum() > 1000
    env.set_render_subgoal(None)
    np.testing.assert_array_equal(env.render(), img)
    # platform1 changes colour when the trigger is active
    assert env._trigger_active
    assert tuple(img[int((0.75 - 0.35) * 300), int(1.25 * 300)]) == (51, 204, 51)
    assert PlatformsEnv().render() is None


def test_render_frame(tmp_path):
    """The saved PNG shows the controller's run at step 240: the ball riding the triggered (green)
    platform1 upwards, and the timed subgoal where its values put it."""
    from PIL import Image

    path = checks.render_frame(tmp_path / "platforms.png")
    with Image.open(path) as png:
        assert png.format == "PNG" and png.mode == "RGB"
        img = np.asarray(png)
    assert img.shape == (450, 600, 3)
    # world (x, y) -> pixel (column, row) = ((x + 1) * 300, (0.75 - y) * 300)
    # platform1: x = 0.25 always, width 0.5 -> columns 300 to 450; green because the ball crossed the trigger
    # (at step ~100, and it stays active for 60 pi = 188 steps)
    assert not (img == (204, 51, 51)).all(axis=-1).any()  # no inactive (red) platform1
    rows1, cols1 = np.nonzero((img == (51, 204, 51)).all(axis=-1))
    assert (cols1.min(), cols1.max()) == (300, 450)
    assert rows1.max() - rows1.min() == 30  # its height 0.1 -> 30 px
    top1 = rows1.min()
    # the ball: the black disc over platform1's columns (the goal ring and the subgoal's outline lie left
    # of column 250), 0.1 wide -> 31 px, resting on platform1's top: a gap of under 10 px (0.033) between
    # them (the 0.01 skin, the 0.005 slop, and the moving platform's one-step offset 0.65 / 60 = 0.011)
    black = (img == (0, 0, 0)).all(axis=-1)
    black[:, :300] = False
    assert black.any(), "no ball over platform1"
    rows_b, cols_b = np.nonzero(black)
    assert rows_b.max() - rows_b.min() == 30 and cols_b.max() - cols_b.min() == 30
    assert 300 < cols_b.min() and cols_b.max() < 450
    assert 0 < top1 - rows_b.max() < 10
    # riding it up: the velocity arrow (0.2 s of motion) points up from the ball's centre, past its top
    centre_row, centre_col = (rows_b.min() + rows_b.max()) / 2, (cols_b.min() + cols_b.max()) / 2
    rows_v, cols_v = np.nonzero((img == (30, 30, 200)).all(axis=-1))
    assert rows_v.max() <= centre_row and rows_v.min() < rows_b.min()
    assert np.abs(cols_v - centre_col).max() <= 3  # straight up
    # the subgoal (-0.3, 0.455) -> pixel (210, 88.5): an orange disc of radius 0.05 = 15 px centred there
    rows_s, cols_s = np.nonzero((img == (255, 127, 14)).all(axis=-1))
    assert abs(rows_s.mean() - 88.5) <= 1 and abs(cols_s.mean() - 210) <= 1
    assert rows_s.max() - rows_s.min() <= 30 and cols_s.max() - cols_s.min() <= 30
    # its timer: time left 0.3 -> fraction 0.65 of 0.1 * 300 = 30 px from px(-0.35, 0.535) = (195, 64.5),
    # rows 60.5 to 64.5, columns 195 to 214.5 (the same colour's velocity arrow runs along row 88.5)
    bar = (img == (200, 90, 0)).all(axis=-1)
    bar[75:] = False
    rows_t, cols_t = np.nonzero(bar)
    assert (rows_t.min(), rows_t.max(), cols_t.min(), cols_t.max()) == (60, 64, 195, 214)
