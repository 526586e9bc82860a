"""UR5Reacher-v1: the HAC three-joint UR5 reacher (MuJoCo), reach target joint angles.

Original behaviour:
- One env step sets ``ctrl = a`` and runs 15 MuJoCo steps of 2 ms (0.03 s per env step).
- The actuators are velocity servos: torque ``clamp(10 (u - qdot), +-150)`` plus a passive joint
  damping of ``10 qdot``, so an unloaded joint settles at ``qdot = u / 2``.
- Gravity pulls the arm onto the floor within a few steps; while it rests there, floor friction
  blocks shoulder-pan motion, so the arm must be lifted before it can pan.
- Observation ``[q1, q2, q3, qdot1, qdot2, qdot3]`` with raw (unbounded) joint angles.
- Achieved goal ``bound(q)`` with ``bound(a) = sign(a) (|a| mod 2pi)``: sign-preserving, not a wrap.
- Desired goal by rejection sampling: ``theta1 ~ U(-pi, pi)``, ``theta2 ~ U(-pi/4, 0)``,
  ``theta3 ~ U(-pi/4, pi/4)``, accepted iff ``|theta1| > pi/4``, elbow height > 0.05 and wrist
  height > 0.15.
- Success when every ``|bound(q_i) - g_i| <= 10 deg`` (inclusive); reward 0 on success else -1;
  success ends the episode; 600 steps at most.
- Reset: goal first, then ``qpos = [U(-pi/8, pi/8), 0.00322757851, -0.127944547]``, ``qvel = 0``,
  one 2 ms step. The original keeps the previous episode's last ctrl for that step and never resets
  the simulator; here every reset starts from ``mj_resetData`` with ``ctrl = 0``.
- The original collides the links through convex hulls of meshes; this model uses fitted
  capsule/cylinder primitives instead (see ``assets/ur5.xml``).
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

EPISODE_LENGTH = 600
FRAME_SKIP = 15
TWO_PI = 2.0 * math.pi
JOINT_TOL = 0.17453292519943295  # 10 degrees
SUBGOAL_VEL_CLIP = 4.0
INITIAL_LIFT = 0.00322757851
INITIAL_ELBOW = -0.127944547
GOAL_LOW = np.array([-math.pi, -math.pi / 4.0, -math.pi / 4.0])
GOAL_HIGH = np.array([math.pi, 0.0, math.pi / 4.0])
ACTION_LOW = np.array([-3.15, -5.0, -3.15])
ACTION_HIGH = np.array([3.15, 5.0, 3.15])

SHOULDER_HEIGHT = 0.089159
SHOULDER_OFFSET = 0.13585
FOREARM_OFFSET = -0.1197
UPPER_ARM_LENGTH = 0.425
FOREARM_LENGTH = 0.39225


def bound_angle(a: np.ndarray) -> np.ndarray:
    """The original angle map ``sign(a) * (|a| mod 2pi)``, in (-2pi, 2pi); vectorised."""
    return np.sign(a) * np.mod(np.abs(a), TWO_PI)


def wrist_height(theta2: float, theta3: float) -> float:
    return SHOULDER_HEIGHT - UPPER_ARM_LENGTH * math.sin(theta2) - FOREARM_LENGTH * math.sin(theta2 + theta3)


def elbow_height(theta2: float) -> float:
    return SHOULDER_HEIGHT - UPPER_ARM_LENGTH * math.sin(theta2)


def goal_is_valid(goal: np.ndarray) -> bool:
    """The original rejection test of a sampled goal."""
    t1, t2, t3 = (float(x) for x in goal)
    return abs(t1) > math.pi / 4.0 and elbow_height(t2) > 0.05 and wrist_height(t2, t3) > 0.15


def joint_points(q: np.ndarray) -> np.ndarray:
    """World positions (3, 3) of the upper-arm origin, the elbow and the wrist for joint angles q."""
    t1, t2, t3 = (float(x) for x in q[:3])
    c1, s1 = math.cos(t1), math.sin(t1)
    shoulder = np.array([0.0, 0.0, SHOULDER_HEIGHT])
    lateral = np.array([-s1, c1, 0.0])
    upper_dir = np.array([c1 * math.cos(t2), s1 * math.cos(t2), -math.sin(t2)])
    fore_dir = np.array([c1 * math.cos(t2 + t3), s1 * math.cos(t2 + t3), -math.sin(t2 + t3)])
    upper = shoulder + SHOULDER_OFFSET * lateral
    elbow = upper + UPPER_ARM_LENGTH * upper_dir + FOREARM_OFFSET * lateral
    wrist = elbow + FOREARM_LENGTH * fore_dir
    return np.stack([upper, elbow, wrist])


def _achieved_subgoal(obs: np.ndarray) -> np.ndarray:
    """Flat observations ``(..., 6)`` -> subgoals ``(..., 6)``: [bound(q1..3), clip(qdot1..3, +-4)]."""
    obs = np.asarray(obs, dtype=np.float64)
    return np.concatenate(
        [bound_angle(obs[..., 0:3]), np.clip(obs[..., 3:6], -SUBGOAL_VEL_CLIP, SUBGOAL_VEL_CLIP)], axis=-1
    )


HIERARCHY = HierarchyView(
    name="ur5reacher",
    episode_length=EPISODE_LENGTH,
    low_obs_indices=(0, 1, 2, 3, 4, 5),
    subgoal_low=np.array([-TWO_PI] * 3 + [-SUBGOAL_VEL_CLIP] * 3),
    subgoal_high=np.array([TWO_PI] * 3 + [SUBGOAL_VEL_CLIP] * 3),
    achieved_subgoal=_achieved_subgoal,
    norm_groups=tuple((i,) for i in range(6)),
    epsilon0=np.array([0.174532925] * 3 + [2.0] * 3),
    top_budget={"hac": 24, "hits": 24},
    group_names=("pan", "lift", "elbow", "pan_vel", "lift_vel", "elbow_vel"),
)

_GOAL_MARKERS = ("end_goal_upper_arm", "end_goal_forearm", "end_goal_wrist")
_SUBGOAL_MARKERS = ("subgoal_1_upper_arm", "subgoal_1_forearm", "subgoal_1_wrist")


class UR5ReacherEnv(MujocoGoalEnvMixin, gymnasium.Env):
    """The HAC UR5 reacher as a gymnasium goal env (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 33}

    def __init__(self, render_mode: str | None = None, goal_tolerance_scale: float = 1.0) -> None:
        scale = check_ctor_args(render_mode, goal_tolerance_scale, self.metadata["render_modes"])
        self.render_mode = render_mode
        self.goal_tolerance_scale = scale
        self._tol = JOINT_TOL * scale

        self._model = load_model("ur5.xml")
        self._data = mujoco.MjData(self._model)
        self._goal_mocap = [self._model.body(n).mocapid[0] for n in _GOAL_MARKERS]
        self._subgoal_mocap = [self._model.body(n).mocapid[0] for n in _SUBGOAL_MARKERS]
        self._subgoal_sites = [self._model.site(n).id for n in _SUBGOAL_MARKERS]
        self._bind_views()

        self.observation_space = spaces.Dict({
            "observation": spaces.Box(-np.inf, np.inf, shape=(6,), dtype=np.float64),
            "achieved_goal": spaces.Box(-TWO_PI, TWO_PI, shape=(3,), dtype=np.float64),
            "desired_goal": spaces.Box(GOAL_LOW.copy(), GOAL_HIGH.copy(), dtype=np.float64),
        })
        self.action_space = spaces.Box(ACTION_LOW.copy(), ACTION_HIGH.copy(), dtype=np.float64)

        self._goal = np.zeros(3)
        self._obs_buf = np.zeros(6)
        self._steps = 0
        self._subgoal: np.ndarray | None = None
        self._time_left: float | None = None
        self._renderer: LazyRenderer | None = None

    # ------------------------------------------------------------------ core
    def _obs(self) -> dict[str, np.ndarray]:
        obs = np.concatenate((self._qpos, self._qvel))
        return {"observation": obs, "achieved_goal": bound_angle(obs[:3]), "desired_goal": self._goal.copy()}

    def sample_goal(self) -> np.ndarray:
        """Rejection-sample a goal from ``self.np_random`` (acceptance about 62%)."""
        rng = self.np_random
        while True:
            goal = rng.uniform(GOAL_LOW, GOAL_HIGH)
            if goal_is_valid(goal):
                return goal

    def _start(self, qpos: np.ndarray, qvel: np.ndarray) -> dict[str, np.ndarray]:
        """Fresh simulator state, ctrl 0, the reset's single 2 ms step, first observation."""
        model, data = self._model, self._data
        mujoco.mj_resetData(model, data)
        data.mocap_pos[self._goal_mocap] = joint_points(self._goal)
        self._qpos[:] = qpos
        self._qvel[:] = qvel
        self._ctrl[:] = 0.0
        mujoco.mj_step(model, data)
        self._steps = 0
        return self._obs()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Goal first, then ``qpos = [U(-pi/8, pi/8), 0.00322757851, -0.127944547]``, ``qvel = 0``, one step."""
        super().reset(seed=seed)
        self._goal = self.sample_goal()
        pan = float(self.np_random.uniform(-math.pi / 8.0, math.pi / 8.0))
        return self._start(np.array([pan, INITIAL_LIFT, INITIAL_ELBOW]), np.zeros(3)), {"is_success": False}

    def reset_to(self, qpos, qvel=(0.0, 0.0, 0.0), goal: np.ndarray | None = None):
        """Reset to a given start state (for reference checks); same single reset step as ``reset``.

        ``goal`` defaults to a fixed valid goal (pi/2, -pi/8, 0).
        """
        self._goal = np.array([math.pi / 2.0, -math.pi / 8.0, 0.0] if goal is None else goal, dtype=np.float64)
        return self._start(np.asarray(qpos, dtype=np.float64), np.asarray(qvel, dtype=np.float64)), {
            "is_success": False}

    def step(self, action):
        """``ctrl = a`` (MuJoCo clamps it to the ctrlrange), 15 MuJoCo steps, observation and reward."""
        self._ctrl[:] = action
        mujoco.mj_step(self._model, self._data, nstep=FRAME_SKIP)
        obs = np.concatenate((self._qpos, self._qvel))
        achieved = bound_angle(obs[:3])
        g = self._goal
        tol = self._tol
        success = (abs(float(achieved[0]) - float(g[0])) <= tol and abs(float(achieved[1]) - float(g[1])) <= tol
                   and abs(float(achieved[2]) - float(g[2])) <= tol)
        self._steps += 1
        truncated = (not success) and self._steps >= EPISODE_LENGTH
        out = {"observation": obs, "achieved_goal": achieved, "desired_goal": g.copy()}
        return out, (0.0 if success else -1.0), success, truncated, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """0.0 where every ``|bound(q_i) - g_i| <= 10 deg * goal_tolerance_scale``, else -1.0."""
        return per_dim_goal_reward(achieved_goal, desired_goal, self._tol)

    # ------------------------------------------------------------ rendering
    def render(self):
        """An RGB frame: the arm, yellow goal boxes, magenta subgoal boxes and a time-left bar.

        The subgoal's three joint angles (from ``set_render_subgoal``) are drawn as magenta boxes at
        their joint positions.
        """
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = LazyRenderer(self._model, 480, 480, "overview")
        data = self._data
        data.mocap_pos[self._goal_mocap] = joint_points(self._goal)
        boxes = []
        alpha = 0.0
        if self._subgoal is not None:
            data.mocap_pos[self._subgoal_mocap] = joint_points(self._subgoal[:3])
            alpha = 1.0
            if self._time_left is not None:
                frac = self._time_bar_fraction()
                boxes.append((np.array([-0.6, -0.6 + 0.6 * frac, 1.0]), np.array([0.01, 0.6 * frac + 1e-3, 0.02]),
                              (1.0, 0.0, 1.0, 1.0)))
        self._model.site_rgba[self._subgoal_sites, 3] = alpha
        mujoco.mj_kinematics(self._model, data)
        return self._renderer.frame(data, boxes)
