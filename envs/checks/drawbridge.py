"""Reference checks and the scripted controller for Drawbridge (deterministic, so mostly exact)."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from envs.checks._common import save_frame, steps_to_success
from envs.drawbridge import DrawbridgeEnv, bridge_angle_deg
from envs.fidelity import FidelityRow

ENV = "drawbridge"
ROUNDING = "the reference value is printed to 6 significant digits"


def run_schedule(policy: Callable[[int], float], env: DrawbridgeEnv | None = None) -> dict:
    """Run one episode with ``a = policy(step_index)``; record the first bounce and the success step."""
    env = env or DrawbridgeEnv()
    env.reset()
    out: dict = {"first_bounce": None, "success_step": None}
    act = np.zeros(1)
    for k in range(env.max_episode_length):
        vel_before = env._vel
        act[0] = policy(k)
        _, _, terminated, truncated, _ = env.step(act)
        if out["first_bounce"] is None and vel_before > 0.0 and env._vel < 0.0:
            out["first_bounce"] = (k, env._pos)
        if terminated:
            out.update(success_step=k + 1, pos=env._pos, vel=env._vel)
            return out
        if truncated:
            return out
    return out


def wait_then_sail(wait_steps: int = 254) -> Callable[[int], float]:
    """Keep the sails furled (a = -1) for ``wait_steps`` steps, then unfurl fully (a = +1)."""
    return lambda k: -1.0 if k < wait_steps else 1.0


def scripted_controller(env: DrawbridgeEnv | None = None) -> int | None:
    """Closed-loop controller: sails in until the ship would reach the bridge after it opens, then full sail.

    It unfurls once ``step >= 254`` (the best open-loop wait); returns the number of steps to success or None.
    """
    env = env or DrawbridgeEnv()
    obs, _ = env.reset()

    def policy(k: int, obs: dict) -> np.ndarray:
        step_index = round((obs["observation"][0] + 1.0) * 500.0) + (1 if k > 0 else 0)
        return np.array([1.0 if step_index >= 254 else -1.0])

    return steps_to_success(env, obs, policy, env.max_episode_length)


def _nan(x) -> float:
    return float("nan") if x is None else float(x)


def rows() -> list[FidelityRow]:
    full = run_schedule(lambda k: 1.0)
    wait = run_schedule(wait_then_sail(254))
    late = run_schedule(wait_then_sail(400))
    bounce = full["first_bounce"] or (None, None)
    out = [
        FidelityRow(ENV, "a=+1: first bounce step index", 309, _nan(bounce[0]), 0),
        FidelityRow(ENV, "a=+1: position at first bounce", 4.30674, _nan(bounce[1]), 5e-6, ROUNDING),
        FidelityRow(ENV, "a=+1: success on step", 854, _nan(full["success_step"]), 0),
        FidelityRow(ENV, "a=+1: position at success", 8.51691, _nan(full.get("pos")), 5e-6, ROUNDING),
        FidelityRow(ENV, "a=+1: velocity at success", 0.0290909, _nan(full.get("vel")), 5e-8, ROUNDING),
        FidelityRow(ENV, "a=-1 for steps 0-253, then +1: success on step", 704, _nan(wait["success_step"]), 0),
        FidelityRow(ENV, "a=-1 until step 400, then +1: success on step", 850, _nan(late["success_step"]), 0),
    ]
    for t, ref in ((520, -8.0), (550, -20.0), (562, -24.8), (563, -25.2), (600, -40.0), (725, -90.0)):
        out.append(FidelityRow(ENV, f"bridge angle at t={t} (deg)", ref, bridge_angle_deg(t), 1e-12,
                               "floating-point rounding of 0.4 * (t - 500)"))
    steps = scripted_controller()
    out.append(FidelityRow(ENV, "scripted controller reaches the goal", 1, 1.0 if steps is not None else 0.0, 0))
    return out


def render_frame(path: str | Path = "results/envs/drawbridge.png") -> Path:
    """Write a mid-episode frame (ship waiting before the bridge opens) with a subgoal drawn."""
    env = DrawbridgeEnv(render_mode="rgb_array")
    env.reset(seed=0)
    policy = wait_then_sail(254)
    for k in range(560):
        env.step(np.array([policy(k)]))
    env.set_render_subgoal(np.array([0.9, 0.1, 0.8]), time_left=0.4)
    return save_frame(env, path)
