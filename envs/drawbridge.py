"""Drawbridge: a ship sails down a river towards a goal behind a drawbridge that opens at a fixed time.

The agent only controls how fast the sails are unfurled or furled. The original env has no physics
engine, just a few lines of kinematics on an abstract time scale, and is fully deterministic:

- river length 10, goal at 9 with radius 1 (success tolerance 0.1 in normalised units),
- per step: ``sails = clip(sails + 0.03 a, 0, 1)``, then ``pos = clip(pos + vel, 0, 10)`` with the
  *old* velocity, then ``vel = clip(vel + 1e-4 sails, -0.03, 0.03)``,
- the bridge angle is ``-min(max(t - 500, 0) * 0.4, 90)`` degrees with ``t`` the step index before the
  increment; while the angle is above -25 degrees, a ship beyond 4.3 that moves forward bounces back
  with ``vel = -0.1 vel`` (its position is not corrected),
- the observation is built before the step counter is incremented, so ``bridge_phase`` lags by one step,
- the action is not clipped; the episode lasts 1000 steps.

The flat observation is ``[bridge_phase, sails_unfurled, ship_pos, ship_vel]`` (sorted key order),
each normalised to [-1, 1]. The goal is the normalised ship position, the desired goal is fixed at 0.8.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from envs.common import check_ctor_args, rng_state
from envs.hierarchy import HierarchyView

RIVER_LENGTH = 10.0
GOAL_RADIUS = 1.0
GOAL_POS = RIVER_LENGTH - GOAL_RADIUS
MAX_VEL = 0.03
UNFURL_SPEED = 0.03
SAIL_ACCEL = 1e-4
BRIDGE_START = 500.0
BRIDGE_RATE_DEG = 0.4
BRIDGE_MAX_DEG = 90.0
BLOCK_POS = 4.3
BLOCK_ANGLE_DEG = -25.0
BOUNCE_FACTOR = -0.1
EPISODE_LENGTH = 1000
SUCCESS_TOL = GOAL_RADIUS / RIVER_LENGTH  # 0.1 in normalised units
DESIRED_GOAL = 2.0 * GOAL_POS / RIVER_LENGTH - 1.0  # 0.8

OBS_KEYS = ("bridge_phase", "sails_unfurled", "ship_pos", "ship_vel")
SUBGOAL_INDICES = (1, 2, 3)


def bridge_angle_deg(step_index: int) -> float:
    """Bridge opening angle in degrees at step index ``t`` (0 until 500, -90 from 725 on)."""
    return -min(max(step_index - BRIDGE_START, 0.0) * BRIDGE_RATE_DEG, BRIDGE_MAX_DEG)


def _achieved_subgoal(obs: np.ndarray) -> np.ndarray:
    """(sails_unfurled, ship_pos, ship_vel) of flat observations; a plain copy, no clipping."""
    return np.array(np.asarray(obs, dtype=np.float64)[..., list(SUBGOAL_INDICES)], dtype=np.float64)


HIERARCHY = HierarchyView(
    name="drawbridge",
    episode_length=EPISODE_LENGTH,
    low_obs_indices=(0, 1, 2, 3),
    subgoal_low=-np.ones(3),
    subgoal_high=np.ones(3),
    achieved_subgoal=_achieved_subgoal,
    norm_groups=((0,), (1,), (2,)),
    epsilon0=np.array([0.1, 0.05, 0.2]),
    top_budget={"hac": 5, "hits": 5},
    group_names=("sails_unfurled", "ship_pos", "ship_vel"),
)


class DrawbridgeEnv(gymnasium.Env):
    """Gymnasium goal env reproducing the original Drawbridge-v1 step by step."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, render_mode: str | None = None, goal_tolerance_scale: float = 1.0) -> None:
        scale = check_ctor_args(render_mode, goal_tolerance_scale, self.metadata["render_modes"])
        self.render_mode = render_mode
        self.goal_tolerance_scale = scale
        self._tol = SUCCESS_TOL * self.goal_tolerance_scale
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float64),
                "achieved_goal": spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float64),
                "desired_goal": spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float64),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.max_episode_length = EPISODE_LENGTH
        self._desired = np.array([DESIRED_GOAL])
        self._pos = 0.0
        self._vel = 0.0
        self._sails = 0.0
        self._step = 0
        self._subgoal: np.ndarray | None = None
        self._subgoal_time: float | None = None

    # ------------------------------------------------------------------ core
    def _obs(self, phase_step: int) -> dict[str, np.ndarray]:
        flat = np.array(
            (2.0 * phase_step / EPISODE_LENGTH - 1.0, 2.0 * self._sails - 1.0,
             2.0 * self._pos / RIVER_LENGTH - 1.0, self._vel / MAX_VEL)
        )
        return {"observation": flat, "achieved_goal": flat[2:3], "desired_goal": self._desired.copy()}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset to pos 0, vel 0, sails 0, step 0; the original has no randomness at all."""
        super().reset(seed=seed)
        self._pos = 0.0
        self._vel = 0.0
        self._sails = 0.0
        self._step = 0
        return self._obs(0), {"is_success": False}

    def step(self, action):
        """One original step (see the module docstring for the exact order)."""
        try:
            a = float(action[0])
        except (TypeError, IndexError):
            a = float(action)
        sails = self._sails + UNFURL_SPEED * a
        sails = 0.0 if sails < 0.0 else (1.0 if sails > 1.0 else sails)
        pos = self._pos + self._vel
        pos = 0.0 if pos < 0.0 else (RIVER_LENGTH if pos > RIVER_LENGTH else pos)
        vel = self._vel + SAIL_ACCEL * sails
        vel = -MAX_VEL if vel < -MAX_VEL else (MAX_VEL if vel > MAX_VEL else vel)
        t = self._step
        if bridge_angle_deg(t) > BLOCK_ANGLE_DEG and pos > BLOCK_POS and vel > 0.0:
            vel = BOUNCE_FACTOR * vel
        self._sails, self._pos, self._vel = sails, pos, vel
        obs = self._obs(t)
        success = abs((2.0 * pos / RIVER_LENGTH - 1.0) - DESIRED_GOAL) <= self._tol
        self._step = t + 1
        truncated = (not success) and self._step >= EPISODE_LENGTH
        return obs, (0.0 if success else -1.0), success, truncated, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """0.0 where ``|achieved - desired| <= 0.1 * goal_tolerance_scale`` else -1.0 (vectorised)."""
        ag = np.asarray(achieved_goal, dtype=np.float64)
        dg = np.asarray(desired_goal, dtype=np.float64)
        r = np.where(np.abs(ag[..., 0] - dg[..., 0]) <= self._tol, 0.0, -1.0)
        return float(r) if r.ndim == 0 else r

    # ------------------------------------------------------------ state i/o
    def get_state(self) -> dict:
        """The np_random state plus the (deterministic) ship state; enough for identical continuation."""
        return {
            "np_random": rng_state(self.np_random),
            "pos": self._pos, "vel": self._vel, "sails": self._sails, "step": self._step,
        }

    def set_state(self, state: dict) -> None:
        self.np_random.bit_generator.state = state["np_random"]
        self._pos = float(state["pos"])
        self._vel = float(state["vel"])
        self._sails = float(state["sails"])
        self._step = int(state["step"])

    # ------------------------------------------------------------ rendering
    def set_render_subgoal(self, subgoal: np.ndarray | None, time_left: float | None = None) -> None:
        """Also draw this subgoal (sails_unfurled, ship_pos, ship_vel in [-1, 1]) in later renders."""
        self._subgoal = None if subgoal is None else np.asarray(subgoal, dtype=np.float64).copy()
        self._subgoal_time = time_left

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return render_drawbridge(self._pos, self._vel, self._sails, self._step, self._subgoal, self._subgoal_time)


# ---------------------------------------------------------------- drawing
_W, _H = 640, 240
_X0, _X1 = 30.0, 610.0
_WATER_Y = 170.0


def _px(pos: float) -> float:
    return _X0 + (_X1 - _X0) * pos / RIVER_LENGTH


def _draw_ship(draw, pos: float, sails: float, fill, outline, sail_fill) -> None:
    """Side view: hull ending at ``pos`` (the bow), a mast and a sail whose height grows with ``sails``."""
    bow = _px(pos)
    stern = bow - 60.0
    draw.polygon([(stern, _WATER_Y - 14), (bow, _WATER_Y - 14), (bow - 10, _WATER_Y + 4), (stern + 6, _WATER_Y + 4)],
                 fill=fill, outline=outline)
    mast = bow - 30.0
    draw.line([(mast, _WATER_Y - 14), (mast, _WATER_Y - 84)], fill=outline, width=2)
    height = 66.0 * max(0.0, min(1.0, sails))
    if height > 0.5:
        draw.polygon([(mast - 22, _WATER_Y - 82), (mast + 22, _WATER_Y - 82),
                      (mast + 22, _WATER_Y - 82 + height), (mast - 22, _WATER_Y - 82 + height)],
                     fill=sail_fill, outline=outline)
    draw.line([(mast - 24, _WATER_Y - 82), (mast + 24, _WATER_Y - 82)], fill=outline, width=2)


def render_drawbridge(pos: float, vel: float, sails: float, step: int,
                      subgoal: np.ndarray | None = None, time_left: float | None = None) -> np.ndarray:
    """A 2-D side view: river, goal region, drawbridge at its angle, ship with sails, optional subgoal."""
    from PIL import Image, ImageDraw

    img = Image.new("RGB", (_W, _H), (255, 255, 255))
    draw = ImageDraw.Draw(img, "RGBA")
    draw.rectangle([0, _WATER_Y, _W, _H], fill=(70, 130, 200))  # water
    draw.rectangle([0, _WATER_Y + 40, _W, _H], fill=(110, 90, 60))  # river bed
    # goal region: |pos - 9| <= 0.5 river units
    g0, g1 = _px(GOAL_POS - 0.5), _px(GOAL_POS + 0.5)
    draw.rectangle([g0, 20, g1, _WATER_Y], fill=(60, 180, 75, 70), outline=(40, 140, 60))
    draw.line([(_px(GOAL_POS), 20), (_px(GOAL_POS), _WATER_Y)], fill=(40, 140, 60), width=2)
    # bridge: two halves hinged on the banks of a 1.2 wide gap centred at 4.3, opening upwards
    angle = math.radians(-bridge_angle_deg(step))
    half = 38.0
    cx = _px(BLOCK_POS)
    deck_y = _WATER_Y - 50
    for side in (-1.0, 1.0):
        hinge = (cx + side * half, deck_y)
        tip = (hinge[0] - side * half * math.cos(angle), deck_y - half * math.sin(angle))
        draw.line([hinge, tip], fill=(90, 60, 30), width=6)
        draw.rectangle([hinge[0] - 4 + side * 4, deck_y, hinge[0] + 4 + side * 4, _WATER_Y + 40], fill=(120, 120, 120))
    if subgoal is not None:
        sg_sails = (float(subgoal[0]) + 1.0) / 2.0
        sg_pos = (float(subgoal[1]) + 1.0) / 2.0 * RIVER_LENGTH
        sg_vel = float(subgoal[2])
        _draw_ship(draw, sg_pos, sg_sails, (255, 127, 14, 100), (200, 90, 0, 200), (255, 200, 120, 110))
        bx = _px(sg_pos)
        draw.line([(bx, _WATER_Y + 22), (bx + 50.0 * sg_vel, _WATER_Y + 22)], fill=(200, 90, 0), width=4)
        draw.ellipse([bx - 4, _WATER_Y + 18, bx + 4, _WATER_Y + 26], fill=(200, 90, 0))
        if time_left is not None:
            frac = max(0.0, min(1.0, (float(time_left) + 1.0) / 2.0))
            draw.rectangle([bx - 30, 8, bx - 30 + 60 * frac, 14], fill=(200, 90, 0))
    _draw_ship(draw, pos, sails, (31, 119, 180), (10, 40, 80), (240, 240, 240))
    # ship velocity arrow
    bow = _px(pos)
    draw.line([(bow, _WATER_Y + 30), (bow + 50.0 * vel / MAX_VEL, _WATER_Y + 30)], fill=(10, 40, 80), width=3)
    # episode progress bar
    draw.rectangle([0, _H - 6, _W * min(step, EPISODE_LENGTH) / EPISODE_LENGTH, _H], fill=(220, 50, 50))
    return np.asarray(img, dtype=np.uint8)
