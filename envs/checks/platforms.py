"""Reference checks and the scripted controller for Platforms (pymunk reimplementation of a Box2D env).

Tolerances: the reference values were printed with 4 significant digits, so where our value agrees to
that precision the tolerance is half a unit of the last printed digit; looser tolerances say why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from envs.checks._common import save_frame, steps_to_success
from envs.fidelity import FidelityRow
from envs.platforms import MAX_ACT_TIME, PlatformsEnv

ENV = "platforms"


def _half_ulp(ref_text: str) -> float:
    """Half a unit of the last printed digit of a reference value written as ``ref_text``."""
    decimals = len(ref_text.split(".")[1]) if "." in ref_text else 0
    return 0.5 * 10.0 ** (-decimals)


EXACT = {"0.9": "the velocity clip value, exact", "0.75": "a constant of the geometry, exact",
         "0": "a constant of the geometry, exact"}


def _row(quantity: str, ref_text: str, ours: float) -> FidelityRow:
    """Tolerance: half a unit of the reference's last printed digit; exact constants get 1e-12."""
    if ref_text in EXACT:
        return FidelityRow(ENV, quantity, float(ref_text), float(ours), 1e-12, EXACT[ref_text])
    return FidelityRow(ENV, quantity, float(ref_text), float(ours), _half_ulp(ref_text),
                       "half a unit of the last printed digit of the reference")


# ------------------------------------------------------------------ scenarios
def full_push_trajectory(n_steps: int = 120) -> list[np.ndarray]:
    """Flat observations of steps 0..n_steps-1 under a = +1 from a fresh env."""
    env = PlatformsEnv()
    env.reset(seed=0)
    act = np.ones(1)
    out = []
    trigger_step = None
    for k in range(n_steps):
        obs, *_ = env.step(act)
        out.append(obs["observation"])
        if trigger_step is None and env._trigger_active:
            trigger_step = k
    full_push_trajectory.trigger_step = trigger_step  # type: ignore[attr-defined]
    return out


def settle_heights(n_steps: int = 40) -> list[float]:
    """Ball y per step under a = 0 from reset."""
    env = PlatformsEnv()
    env.reset(seed=0)
    act = np.zeros(1)
    return [float(env.step(act)[0]["observation"][10]) for _ in range(n_steps)]


def drop_bounce_velocity(start=(-0.8, 0.0)) -> float:
    """Release the ball at rest from ``start`` with a = 0; the observed vy just after the first bounce."""
    env = PlatformsEnv()
    env.reset(seed=0)
    env._ball.position = start
    act = np.zeros(1)
    prev = 0.0
    for _ in range(200):
        vy = float(env.step(act)[0]["observation"][12])
        if prev < 0.0 < vy:
            return vy
        prev = vy
    return float("nan")


def trapped_in_pit() -> bool:
    """Under a = +1 for a whole episode, the ball ends in the pit below the ground level."""
    env = PlatformsEnv()
    env.reset(seed=0)
    act = np.ones(1)
    for _ in range(env.max_episode_length):
        obs, _, terminated, truncated, _ = env.step(act)
        if terminated or truncated:
            break
    return bool(obs["observation"][10] < -0.6 and obs["observation"][9] > 0.5)


def ledge_rest_height() -> float:
    """Ball height above the ledge top (0.4) at the end of a controller run that never terminates."""
    env = PlatformsEnv(goal_tolerance_scale=1e-9)
    obs, _ = env.reset(seed=0)
    phase = "wait"
    act = np.zeros(1)
    for k in range(env.max_episode_length):
        phase, act[0] = controller_action(phase, k, obs)
        obs, *_ = env.step(act)
    return float(obs["observation"][10]) - 0.4


# ------------------------------------------------------------------ controller
GO_STEP = 102  # leave the waiting spot at this step: the ball meets platform0 at its lowest point


def _pd(x: float, vx: float, target: float, kp: float = 8.0, kd: float = 1.2) -> float:
    return float(min(1.0, max(-1.0, kp * (target - x) - kd * vx)))


def controller_action(phase: str, step: int, obs: dict) -> tuple[str, float]:
    """One step of the closed-loop controller: (next phase, action).

    Phases: ``wait`` (hold x = -0.2, left of the trigger, until ``GO_STEP``), ``go`` (full push right
    over the trigger, which starts platform1's descent, onto platform0 while it is at ground level),
    ``ride0`` (hold x = 0.6 on platform0 as it rises), ``jump1`` (once platform0 is near its top and
    platform1 near its bottom, push left onto platform1), ``ride1`` (hold x = 0.2 while platform1 rises),
    ``ledge`` (once platform1 is back at the top, roll left and stop on the goal).
    Every phase switch and every action is computed from the observation (plus the step counter for
    the departure time, which fixes the phase of the clock-driven platform0).
    """
    o = obs["observation"]
    x, y, vx = float(o[9]), float(o[10]), float(o[11])
    p0y, p1y = float(o[2]), float(o[6])
    if phase == "wait":
        if step < GO_STEP:
            return phase, _pd(x, vx, -0.2)
        phase = "go"
    if phase == "go":
        if x <= 0.55:
            return phase, 1.0
        phase = "ride0"
    if phase == "ride0":
        if not (p0y > -0.17 and p1y < -0.12):
            return phase, _pd(x, vx, 0.6)
        phase = "jump1"
    if phase == "jump1":
        if not (x < 0.45 and y > -0.1):
            return phase, _pd(x, vx, 0.25, kp=20.0)
        phase = "ride1"
    if phase == "ride1":
        if p1y <= 0.345:
            return phase, _pd(x, vx, 0.2)
        phase = "ledge"
    return "ledge", _pd(x, vx, float(obs["desired_goal"][0]))


def scripted_controller(env: PlatformsEnv | None = None, seed: int | None = 0) -> int | None:
    """Run the controller for one episode; the number of steps to success, or None."""
    env = env or PlatformsEnv()
    obs, _ = env.reset(seed=seed)
    phase = "wait"
    act = np.zeros(1)

    def policy(k: int, obs: dict) -> np.ndarray:
        nonlocal phase
        phase, act[0] = controller_action(phase, k, obs)
        return act

    return steps_to_success(env, obs, policy, env.max_episode_length)


# ------------------------------------------------------------------ rows
def rows() -> list[FidelityRow]:
    traj = full_push_trajectory(120)
    trigger_step = full_push_trajectory.trigger_step  # type: ignore[attr-defined]
    out: list[FidelityRow] = []
    table = {
        0: {"x": "-0.797", "y": "-0.549", "vx": "0.1795", "vy": "0", "w": "-0.0588"},
        1: {"x": "-0.791", "y": "-0.5482", "vx": "0.3591"},
        2: {"x": "-0.782", "y": "-0.5476", "vx": "0.5386"},
        3: {"x": "-0.7701", "y": "-0.547", "vx": "0.7182", "w": "-0.2386"},
        4: {"x": "-0.7551", "y": "-0.5466", "vx": "0.8977"},
        5: {"x": "-0.7372", "vx": "0.9"},
        44: {"x": "-0.0355", "y": "-0.545"},
    }
    index = {"x": 9, "y": 10, "vx": 11, "vy": 12, "w": 0}
    for k, values in table.items():
        for name, ref in values.items():
            q = f"a=+1 step {k}: {'ang_vel obs' if name == 'w' else name}"
            if name == "vy":
                out.append(FidelityRow(ENV, q, 0.0, float(traj[k][12]), 1e-6, "resting contact leaves solver noise"))
            else:
                out.append(_row(q, ref, traj[k][index[name]]))
    for name, idx, ref in (("platform0 x", 1, "0.75"), ("platform0 y", 2, "-0.557"),
                           ("platform0 vx", 3, "0"), ("platform0 vy", 4, "-0.607")):
        out.append(_row(f"a=+1 step 0: {name}", ref, traj[0][idx]))
    out.append(FidelityRow(ENV, "a=+1: trigger activation step index", 44, float(trigger_step), 0))
    leave = next((k for k, o in enumerate(traj) if o[12] < -0.01), float("nan"))
    out.append(FidelityRow(ENV, "a=+1: step index the ball leaves the ground edge", 77.5, float(leave), 2.5,
                           "the reference only says 'about 75-80'"))
    out.append(FidelityRow(ENV, "a=+1: ball trapped in the pit at episode end", 1, float(trapped_in_pit()), 0))
    ys = settle_heights(40)
    out.append(FidelityRow(ENV, "a=0: y after 20 steps", -0.545, ys[19], 1e-4,
                           "the reference only says 'settles to -0.545 within ~20 steps'"))
    settled = next((k + 1 for k, y in enumerate(ys) if abs(y + 0.545) < 1e-4), float("nan"))
    out.append(FidelityRow(ENV, "a=0: steps until |y + 0.545| < 1e-4", 20, float(settled), 5,
                           "the reference only says 'within ~20 steps'"))
    out.append(_row("drop from (-0.8, 0): first bounce velocity", "0.4253", drop_bounce_velocity()))
    out.append(_row("trigger max_act_time (steps)", "188.4956", MAX_ACT_TIME))
    out.append(FidelityRow(ENV, "ball rest height above the upper ledge", 0.0575, ledge_rest_height(), 0.0025,
                           "the original rests anywhere in 0.055-0.060 (skin 0.01 + slop band 0.005)"))
    out.append(FidelityRow(ENV, "scripted controller reaches the goal (seed 0)", 1,
                           1.0 if scripted_controller(seed=0) is not None else 0.0, 0))
    return out


def render_frame(path: str | Path = "results/envs/platforms.png") -> Path:
    """Write a frame of the controller's run (ball riding platform1 up) with a timed subgoal drawn."""
    env = PlatformsEnv(render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    phase = "wait"
    act = np.zeros(1)
    for k in range(240):
        phase, act[0] = controller_action(phase, k, obs)
        obs, *_ = env.step(act)
    env.set_render_subgoal(np.array([-0.3, 0.455, -0.5, 0.0]), time_left=0.3)
    return save_frame(env, path)
