"""Behaviour tests of the Drawbridge env (deterministic kinematics, exact reference values)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import envs  # noqa: F401  (registers the asrd/ ids)
from asrd.config import delta_t_max, low_budget, resolve
from asrd.srd import make_criterion
from envs.checks import drawbridge as checks
from envs.drawbridge import HIERARCHY, DrawbridgeEnv


def _rollout(env: DrawbridgeEnv, actions: np.ndarray, seed: int | None = None) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    out = [obs["observation"]]
    for a in actions:
        obs, _, terminated, truncated, _ = env.step(a)
        out.append(obs["observation"])
        if terminated or truncated:
            break
    return np.array(out)


def test_check_env_passes():
    env = gymnasium.make("asrd/Drawbridge-v1")
    check_env(env.unwrapped)
    assert env.spec.max_episode_steps == 1000
    check_env(gymnasium.make("asrd/Drawbridge-v1", render_mode="rgb_array").unwrapped)


def test_seeding_is_deterministic_and_start_is_fixed():
    acts = np.random.default_rng(1).uniform(-1, 1, (300, 1))
    a = _rollout(DrawbridgeEnv(), acts, seed=3)
    b = _rollout(DrawbridgeEnv(), acts, seed=3)
    c = _rollout(DrawbridgeEnv(), acts, seed=4)
    np.testing.assert_array_equal(a, b)
    # the original has no randomness: other seeds give the same start and trajectory
    np.testing.assert_array_equal(a, c)
    np.testing.assert_array_equal(a[0], [-1.0, -1.0, -1.0, 0.0])


@pytest.mark.parametrize("row", checks.rows(), ids=lambda r: r.quantity)
def test_fidelity_row(row):
    assert row.ok, f"{row.quantity}: reference {row.reference}, ours {row.ours}, tolerance {row.tolerance}"


def test_scripted_controller_reaches_goal():
    assert checks.scripted_controller() == 704


def test_bridge_phase_lags_and_episode_ends_at_1000():
    env = DrawbridgeEnv()
    obs, _ = env.reset()
    assert obs["observation"][0] == -1.0
    obs, *_ = env.step(np.array([-1.0]))
    assert obs["observation"][0] == -1.0
    obs, *_ = env.step(np.array([-1.0]))
    assert obs["observation"][0] == pytest.approx(-1.0 + 2.0 / 1000)
    for k in range(2, 1000):
        obs, reward, terminated, truncated, info = env.step(np.array([-1.0]))
        assert not terminated and reward == -1.0
        assert truncated == (k == 999)
    assert info == {"is_success": False}


def test_actions_are_not_clipped():
    env = DrawbridgeEnv()
    env.reset()
    obs, *_ = env.step(np.array([10.0]))  # sails += 0.3
    assert obs["observation"][1] == pytest.approx(2 * 0.3 - 1)


def test_hierarchy_view():
    assert HIERARCHY.low_obs_indices == (0, 1, 2, 3)
    assert HIERARCHY.top_budget == {"hac": 5, "hits": 5}
    np.testing.assert_array_equal(HIERARCHY.epsilon0, [0.1, 0.05, 0.2])
    assert low_budget(resolve("drawbridge", "hac")) == 200 and delta_t_max(resolve("drawbridge", "hits")) == 200
    obs = np.array([[0.1, 0.2, 0.3, 0.4], [-1.0, 1.0, -1.0, 1.0], [0.0, 1.5, -2.0, 3.0]])
    sub = HIERARCHY.achieved_subgoal(obs)
    # sorted keys: sails_unfurled, ship_pos, ship_vel; no wrapping or clipping, a copy
    np.testing.assert_array_equal(sub, obs[:, 1:])
    sub[0, 0] = 99.0
    assert obs[0, 1] == 0.2
    assert HIERARCHY.achieved_subgoal(obs[0]).shape == (3,)
    d = make_criterion(HIERARCHY).distances(np.array([0.0, 0.0, 0.0]), np.array([0.05, -0.04, 0.3]))
    np.testing.assert_allclose(d, [0.05, 0.04, 0.3])


def test_goal_tolerance_scale():
    env = DrawbridgeEnv()
    fine = DrawbridgeEnv(goal_tolerance_scale=0.25)
    ag = np.array([[0.8], [0.75], [0.71], [0.69]])
    dg = np.full((4, 1), 0.8)
    np.testing.assert_array_equal(env.compute_reward(ag, dg, {}), [0, 0, 0, -1])
    np.testing.assert_array_equal(fine.compute_reward(ag, dg, {}), [0, -1, -1, -1])
    assert env.compute_reward(np.array([0.9]), np.array([0.8]), {}) == 0.0  # inclusive bound
    steps_coarse = checks.run_schedule(lambda k: 1.0, env)["success_step"]
    steps_fine = checks.run_schedule(lambda k: 1.0, fine)["success_step"]
    assert steps_fine > steps_coarse


def test_state_round_trip():
    env = DrawbridgeEnv()
    acts = np.random.default_rng(0).uniform(-1, 1, (1200, 1))
    _rollout(env, acts[:1000], seed=5)
    state = env.get_state()
    expected = _rollout(env, acts)
    other = DrawbridgeEnv()
    other.set_state(state)
    np.testing.assert_array_equal(_rollout(other, acts), expected)
    # mid-episode as well (all state is plain floats)
    env.reset()
    for a in acts[:123]:
        env.step(a)
    mid = env.get_state()
    tail = [env.step(a)[0]["observation"] for a in acts[123:200]]
    other.set_state(mid)
    np.testing.assert_array_equal([other.step(a)[0]["observation"] for a in acts[123:200]], tail)


def test_render():
    env = DrawbridgeEnv(render_mode="rgb_array")
    env.reset()
    for _ in range(300):
        env.step(np.array([1.0]))
    img = env.render()
    assert img.shape == (240, 640, 3) and img.dtype == np.uint8
    assert img.std() > 10
    env.set_render_subgoal(np.array([0.5, 0.6, 0.5]), time_left=0.0)
    with_sub = env.render()
    assert np.abs(with_sub.astype(int) - img).sum() > 1000
    env.set_render_subgoal(None)
    np.testing.assert_array_equal(env.render(), img)
    assert DrawbridgeEnv().render() is None


def _columns(img: np.ndarray, row: int, colour: tuple[int, int, int]) -> np.ndarray:
    """The columns of ``row`` drawn exactly in ``colour``."""
    return np.flatnonzero((img[row] == colour).all(axis=-1))


def test_render_frame(tmp_path):
    """The saved PNG shows the frame's state: the ship where 254 steps of a = -1 and then 306 of a = +1
    put it (short of the bridge), the subgoal's ship and timer, and the progress bar at step 560."""
    from PIL import Image

    path = checks.render_frame(tmp_path / "drawbridge.png")
    with Image.open(path) as png:
        assert png.format == "PNG" and png.mode == "RGB"
        img = np.asarray(png)
    assert img.shape == (240, 640, 3)
    # The state, by hand: a = -1 keeps sails, position and velocity at 0 for steps 0-253. From step 254
    # on a = +1: after n steps sails = min(0.03 n, 1) (1 from n = 34), velocity = 1e-4 * (sum of the
    # sails) = 1e-4 * (0.03 * 33 * 34 / 2 + (n - 33)) = 1e-4 * (n - 16.17) for n >= 33, and the position
    # adds the velocity of the step before: after the n = 306 steps up to step 560,
    # pos = 1e-4 * 0.03 * (33 * 34 * 35 / 6) + 1e-4 * sum_{j=34}^{305} (j - 16.17)
    #     = 0.019635 + 1e-4 * (46104 - 272 * 16.17) = 4.190211 < 4.3 (no bounce yet).
    # Pixels: x = 30 + 58 * pos, so the bow is at 273.03 and the stern 60 px behind at 213.03. On row 165
    # (9 of the hull's 18 rows down from its top at 156) the hull's outline is at stern + 6 * 9 / 18 =
    # 216.03 and bow - 10 * 9 / 18 = 268.03: its fill colour covers columns 217 to 267.
    hull = _columns(img, 165, (31, 119, 180))
    assert len(hull) and abs(hull.min() - 217) <= 1 and abs(hull.max() - 267) <= 1
    assert np.array_equal(hull, np.arange(hull.min(), hull.max() + 1))  # one ship, one unbroken hull
    assert not any(len(_columns(img, row, (31, 119, 180))) for row in (150, 180))  # above and below it: none
    # The subgoal (0.9, 0.1, 0.8): a translucent orange ship with its bow at (0.1 + 1) / 2 * 10 = 5.5,
    # pixel 30 + 58 * 5.5 = 349; over the white sky its hull's colour is 255 * (1 - 100/255) + c * 100/255
    # for c = (255, 127, 14): (255, 205, 160) (rounded), between its outline columns 292 and 344 on row 165.
    ghost = _columns(img, 165, (255, 205, 160))
    assert len(ghost) and ghost.min() >= 292 and ghost.max() <= 344 and ghost.max() - ghost.min() >= 40
    # its timer bar: time left 0.4 -> fraction (0.4 + 1) / 2 = 0.7 of 60 px from bow - 30 = 319, to 361
    timer = _columns(img, 11, (200, 90, 0))
    assert (timer.min(), timer.max()) == (319, 361)
    # the progress bar: step 560 of 1000 -> 640 * 0.56 = 358.4 px
    progress = _columns(img, 237, (220, 50, 50))
    assert (progress.min(), progress.max()) == (0, 358)
