"""Reference checks, scripted controller and a rendered frame for the UR5 reacher env.

Reference values were measured on the original model (convex mesh hulls for collision). Before the
arm touches the floor our model is the same rigid-body system, so those rows match to the printed
precision. Once it rests on the floor the contact geometry differs slightly (fitted primitives
instead of mesh hulls), which shifts the resting angles by about 1e-3 rad.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from envs.checks._common import controller_rows as _controller_rows, save_frame, steps_to_success
from envs.fidelity import FidelityRow
from envs.ur5_reacher import (ACTION_HIGH, ACTION_LOW, INITIAL_ELBOW, INITIAL_LIFT, UR5ReacherEnv,
                              bound_angle, wrist_height)

ENV = "ur5reacher"
START = (0.0, INITIAL_LIFT, INITIAL_ELBOW)
PRINT_TOL = 2e-5
PRINT_WHY = "no contact yet: same rigid-body model and integrator; reference printed to 5 decimals"
CONTACT_TOL = 5e-3
CONTACT_WHY = ("arm rests on the floor: primitive collision shapes instead of mesh hulls (hull lowest "
               "point within 1.4 mm) shift resting angles by ~1e-3 rad")
LIFT_WHY = "the arm lifts before it reaches the floor (no contact); reference printed to 5 decimals"
NCON_TOL = 2.0
NCON_WHY = "contact point count depends on shape type (cylinder-plane vs hull-plane); both rest on the floor"

OBS_NAMES = ("q1", "q2", "q3", "qdot1", "qdot2", "qdot3")


def rollout(start, ctrl, n_steps: int) -> tuple[np.ndarray, list[tuple[np.ndarray, int]]]:
    """Reset to ``start`` (qvel 0, the reset step), apply a constant ctrl; (reset obs, [(obs, ncon)])."""
    env = UR5ReacherEnv()
    obs, _ = env.reset_to(start)
    first = obs["observation"].copy()
    a = np.asarray(ctrl, dtype=np.float64)
    out = []
    for _ in range(n_steps):
        obs, *_ = env.step(a)
        out.append((obs["observation"].copy(), int(env._data.ncon)))
    return first, out


def _obs_rows(label: str, ours: np.ndarray, ref, tol: float, why: str, names=OBS_NAMES) -> list[FidelityRow]:
    return [FidelityRow(ENV, f"{label}: {n}", r, float(o), tol, why) for n, r, o in zip(names, ref, ours)]


def reference_rows() -> list[FidelityRow]:
    rows: list[FidelityRow] = []
    first, zero = rollout(START, (0.0, 0.0, 0.0), 20)
    rows += _obs_rows("reset obs", first, (0.0, 0.00332, -0.12804, -0.00002, 0.04837, -0.04628), PRINT_TOL,
                      PRINT_WHY)
    rows += _obs_rows("ctrl 0, step 1", zero[0][0], (-0.00001, 0.01310, -0.13025, -0.00069, 0.53289, -0.03803),
                      PRINT_TOL, PRINT_WHY)
    rows += _obs_rows("ctrl 0, step 20 (on floor)", zero[19][0], (0.0, 0.06962, -0.01642, 0.0, 0.0, 0.0),
                      CONTACT_TOL, CONTACT_WHY)
    rows.append(FidelityRow(ENV, "ctrl 0, step 20: contacts", 2.0, float(zero[19][1]), NCON_TOL, NCON_WHY))
    _, lift = rollout(START, (0.0, -5.0, 0.0), 20)
    rows += _obs_rows("ctrl (0,-5,0), step 10", lift[9][0][:3], (-0.00067, -0.12312, -0.03441), PRINT_TOL,
                      LIFT_WHY, OBS_NAMES[:3])
    rows += _obs_rows("ctrl (0,-5,0), step 20", lift[19][0][:3], (-0.00258, -0.30701, 0.04924), PRINT_TOL,
                      LIFT_WHY, OBS_NAMES[:3])
    _, pan = rollout((0.0, -math.pi / 2.0, 0.0), (3.15, 0.0, 0.0), 10)
    rows.append(FidelityRow(ENV, "arm vertical, ctrl (3.15,0,0), step 10: qdot1", 1.5745, float(pan[9][0][3]),
                            1e-4, "no contact; reference printed to 4 decimals"))
    return rows


def controller_action(obs: np.ndarray, goal: np.ndarray, gravity: np.ndarray) -> np.ndarray:
    """Joint-space P control of the target velocity with gravity feed-forward; lift first, then pan.

    The servo gives torque 10 (u - qdot) and damping takes 10 qdot, so ``u = bias / 10`` holds a
    joint still against the bias force (gravity) and ``u = 2 v`` makes it move at ``v``. The pan
    joint is held until lift and elbow are within 0.1 rad of the goal and the wrist is off the floor,
    since floor friction blocks panning while the arm rests on it.
    """
    q = obs[:3]
    err = goal - bound_angle(q)
    u = 2.0 * np.clip(2.5 * err, -1.5, 1.5) + gravity / 10.0
    lifted = abs(err[1]) < 0.1 and abs(err[2]) < 0.1 and wrist_height(float(q[1]), float(q[2])) > 0.12
    if not lifted:
        u[0] = 0.0
    return np.clip(u, ACTION_LOW, ACTION_HIGH)


def run_controller(seed: int, goal_tolerance_scale: float = 1.0) -> int | None:
    """Run the scripted controller on one seeded episode; steps to success or None."""
    env = UR5ReacherEnv(goal_tolerance_scale=goal_tolerance_scale)
    obs, _ = env.reset(seed=seed)

    def policy(k: int, obs: dict) -> np.ndarray:
        return controller_action(obs["observation"], obs["desired_goal"], env._data.qfrc_bias)

    return steps_to_success(env, obs, policy, 600)


def controller_rows(seeds: tuple[int, ...] = (0, 1, 2, 3, 4)) -> list[FidelityRow]:
    return _controller_rows(ENV, "scripted lift-then-pan reaches goal", run_controller, seeds)


def rows() -> list[FidelityRow]:
    return reference_rows() + controller_rows()


def render_frame(path: str | Path = "results/envs/ur5reacher.png") -> Path:
    """Write a mid-episode frame: arm on its way, goal (yellow) and a subgoal (magenta) with a time bar."""
    env = UR5ReacherEnv(render_mode="rgb_array")
    obs, _ = env.reset(seed=2)
    goal = obs["desired_goal"]
    for _ in range(40):
        a = controller_action(obs["observation"], goal, env._data.qfrc_bias)
        obs, *_ = env.step(a)
    sub = 0.5 * (bound_angle(obs["observation"][:3]) + goal)
    env.set_render_subgoal(np.concatenate([sub, np.zeros(3)]), time_left=0.2)
    return save_frame(env, path)
