"""PendulumHAC-v1: the HAC inverted pendulum (MuJoCo), swing up and hold near upright.

Original behaviour:
- One env step sets ``ctrl = a`` and runs 10 MuJoCo steps of 2 ms (0.02 s per env step).
- q = 0 is upright, q = pi hangs down. The motor gives at most 2 N*m while gravity gives up to
  4.905 N*m, so the pendulum must be swung up.
- Observation ``[cos q, sin q, qdot]`` with the raw, unwrapped hinge angle q.
- Achieved goal ``[wrap(q), clip(qdot, -15, 15)]``; desired goal ``U(+-16 deg) x U(+-0.6)``, drawn
  at every reset (training and test alike).
- Success when ``|d angle| <= 9.5 deg`` and ``|d vel| <= 0.6`` (inclusive, per dimension, not
  wrap-aware); reward 0 on success else -1; success ends the episode; 1000 steps at most.
- Reset: sample the goal, ``qpos ~ U(pi/4, 7pi/4)``, ``qvel ~ U(-0.05, 0.05)``, then one 2 ms
  MuJoCo step. The original keeps the previous episode's last ctrl for that step and never resets
  the simulator (time and warm start carry over). Here every reset starts from ``mj_resetData``
  with ``ctrl = 0``, so episodes do not depend on history; the difference is a single 2 ms step.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from envs._mujoco_common import LazyRenderer, MujocoGoalEnvMixin, load_model
from envs.common import check_ctor_args, per_dim_goal_reward
from envs.hierarchy import HierarchyView

import mujoco  # noqa: E402  (imported after the GL backend choice in envs._mujoco_common)

EPISODE_LENGTH = 1000
FRAME_SKIP = 10
TWO_PI = 2.0 * math.pi
ANGLE_TOL = 0.16580627893946132  # 9.5 degrees
VEL_TOL = 0.6
VEL_CLIP = 15.0
GOAL_LOW = np.array([-math.radians(16.0), -0.6])
GOAL_HIGH = np.array([math.radians(16.0), 0.6])
MAX_TORQUE = 2.0
POLE_PIVOT_Z = 0.6
POLE_LENGTH = 0.5


def wrap_angle(a: float) -> float:
    """The original angle wrap: ``b = a mod 2pi``; if ``|b| > pi`` then ``b = -(pi - (b mod pi))``.

    The result lies in (-pi, pi]; pi itself stays pi.
    """
    b = a % TWO_PI
    if abs(b) > math.pi:
        b = -(math.pi - (b % math.pi))
    return b


def wrap_angle_array(a: np.ndarray) -> np.ndarray:
    """Vectorised ``wrap_angle``."""
    b = np.mod(a, TWO_PI)
    return np.where(np.abs(b) > math.pi, -(math.pi - np.mod(b, math.pi)), b)


def _achieved_subgoal(obs: np.ndarray) -> np.ndarray:
    """Flat observations ``(..., 3)`` -> subgoals ``(..., 2)`` = [angle, clipped angular velocity].

    The angle is ``sign(sin) * arccos(cos)`` wrapped to (-pi, pi]; ``np.sign(0) = 0``, so a sine of
    exactly 0 gives angle 0 (also for a hanging pendulum, cos = -1).
    """
    obs = np.asarray(obs, dtype=np.float64)
    angle = np.sign(obs[..., 1]) * np.arccos(np.clip(obs[..., 0], -1.0, 1.0))
    vel = np.clip(obs[..., 2], -VEL_CLIP, VEL_CLIP)
    return np.stack([wrap_angle_array(angle), vel], axis=-1)


HIERARCHY = HierarchyView(
    name="pendulum",
    episode_length=EPISODE_LENGTH,
    low_obs_indices=(0, 1, 2),
    subgoal_low=np.array([-math.pi, -VEL_CLIP]),
    subgoal_high=np.array([math.pi, VEL_CLIP]),
    achieved_subgoal=_achieved_subgoal,
    norm_groups=((0,), (1,)),
    epsilon0=np.array([ANGLE_TOL, VEL_TOL]),
    top_budget={"hac": 27, "hits": 22},
    group_names=("angle", "angular_velocity"),
)


def mass_position(angle: float) -> np.ndarray:
    """World position of the pendulum mass (and of the goal marker) for a hinge angle."""
    return np.array([POLE_LENGTH * math.sin(angle), 0.0, POLE_LENGTH * math.cos(angle) + POLE_PIVOT_Z])


class PendulumEnv(MujocoGoalEnvMixin, gymnasium.Env):
    """The HAC inverted pendulum as a gymnasium goal env (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, render_mode: str | None = None, goal_tolerance_scale: float = 1.0) -> None:
        scale = check_ctor_args(render_mode, goal_tolerance_scale, self.metadata["render_modes"])
        self.render_mode = render_mode
        self.goal_tolerance_scale = scale
        self._angle_tol = ANGLE_TOL * scale
        self._vel_tol = VEL_TOL * scale
        self._tol = np.array([self._angle_tol, self._vel_tol])

        self._model = load_model("pendulum.xml")
        self._data = mujoco.MjData(self._model)
        self._goal_mocap = self._model.body("end_goal").mocapid[0]
        self._subgoal_mocap = self._model.body("subgoal_1").mocapid[0]
        self._subgoal_site = self._model.site("subgoal_1").id
        self._bind_views()

        self.observation_space = spaces.Dict({
            "observation": spaces.Box(-np.inf, np.inf, shape=(3,), dtype=np.float64),
            "achieved_goal": spaces.Box(np.array([-math.pi, -VEL_CLIP]), np.array([math.pi, VEL_CLIP]),
                                        dtype=np.float64),
            "desired_goal": spaces.Box(GOAL_LOW.copy(), GOAL_HIGH.copy(), dtype=np.float64),
        })
        self.action_space = spaces.Box(-MAX_TORQUE, MAX_TORQUE, shape=(1,), dtype=np.float64)

        self._goal = np.zeros(2)
        self._goal0 = 0.0
        self._goal1 = 0.0
        self._steps = 0
        self._subgoal: np.ndarray | None = None
        self._time_left: float | None = None
        self._renderer: LazyRenderer | None = None

    # ------------------------------------------------------------------ core
    def _obs(self) -> dict[str, np.ndarray]:
        q = float(self._qpos[0])
        qd = float(self._qvel[0])
        vel = -VEL_CLIP if qd < -VEL_CLIP else (VEL_CLIP if qd > VEL_CLIP else qd)
        return {
            "observation": np.array((math.cos(q), math.sin(q), qd)),
            "achieved_goal": np.array((wrap_angle(q), vel)),
            "desired_goal": self._goal.copy(),
        }

    def _set_goal(self, goal: np.ndarray) -> None:
        self._goal = np.array(goal, dtype=np.float64).reshape(2)
        self._goal0 = float(self._goal[0])
        self._goal1 = float(self._goal[1])

    def _start(self, qpos: float, qvel: float) -> dict[str, np.ndarray]:
        """Fresh simulator state (qpos, qvel, ctrl 0), the reset's single 2 ms step, first observation."""
        model, data = self._model, self._data
        mujoco.mj_resetData(model, data)
        data.mocap_pos[self._goal_mocap] = mass_position(self._goal0)
        self._qpos[0] = qpos
        self._qvel[0] = qvel
        self._ctrl[0] = 0.0
        mujoco.mj_step(model, data)
        self._steps = 0
        return self._obs()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Goal first, then ``qpos ~ U(pi/4, 7pi/4)``, ``qvel ~ U(-0.05, 0.05)``, one 2 ms step."""
        super().reset(seed=seed)
        rng = self.np_random
        self._set_goal(rng.uniform(GOAL_LOW, GOAL_HIGH))
        qpos = float(rng.uniform(math.pi / 4.0, 7.0 * math.pi / 4.0))
        qvel = float(rng.uniform(-0.05, 0.05))
        return self._start(qpos, qvel), {"is_success": False}

    def reset_to(self, qpos: float, qvel: float = 0.0, goal: np.ndarray | None = None):
        """Reset to a given start state instead of a random one (for reference checks and controllers).

        Performs the same single 2 ms reset step as ``reset``; ``goal`` defaults to [0, 0].
        """
        self._set_goal(np.zeros(2) if goal is None else goal)
        return self._start(float(qpos), float(qvel)), {"is_success": False}

    def step(self, action):
        """``ctrl = a`` (MuJoCo clamps it to [-2, 2]), 10 MuJoCo steps, observation and sparse reward."""
        self._ctrl[0] = action[0]
        mujoco.mj_step(self._model, self._data, nstep=FRAME_SKIP)
        q = float(self._qpos[0])
        qd = float(self._qvel[0])
        angle = wrap_angle(q)
        vel = -VEL_CLIP if qd < -VEL_CLIP else (VEL_CLIP if qd > VEL_CLIP else qd)
        obs = {
            "observation": np.array((math.cos(q), math.sin(q), qd)),
            "achieved_goal": np.array((angle, vel)),
            "desired_goal": self._goal.copy(),
        }
        success = abs(angle - self._goal0) <= self._angle_tol and abs(vel - self._goal1) <= self._vel_tol
        self._steps += 1
        truncated = (not success) and self._steps >= EPISODE_LENGTH
        return obs, (0.0 if success else -1.0), success, truncated, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """0.0 where ``|d angle| <= 9.5 deg * s`` and ``|d vel| <= 0.6 * s`` (s = goal_tolerance_scale), else -1.0."""
        return per_dim_goal_reward(achieved_goal, desired_goal, self._tol)

    # ------------------------------------------------------------ rendering
    def render(self):
        """An RGB frame from a side camera: pendulum, yellow goal marker, magenta subgoal, time bar.

        The subgoal ([angle, angular velocity], from ``set_render_subgoal``) is a magenta box where the
        mass would be at its angle.
        """
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = LazyRenderer(self._model, 480, 480, "side")
        data = self._data
        data.mocap_pos[self._goal_mocap] = mass_position(self._goal0)
        boxes = []
        if self._subgoal is not None:
            data.mocap_pos[self._subgoal_mocap] = mass_position(float(self._subgoal[0]))
            self._model.site_rgba[self._subgoal_site, 3] = 1.0
            if self._time_left is not None:
                frac = self._time_bar_fraction()
                boxes.append((np.array([-0.5 + 0.5 * frac, 0.0, 1.3]), np.array([0.5 * frac + 1e-3, 0.01, 0.02]),
                              (1.0, 0.0, 1.0, 1.0)))
        else:
            self._model.site_rgba[self._subgoal_site, 3] = 0.0
        mujoco.mj_kinematics(self._model, data)
        return self._renderer.frame(data, boxes)
