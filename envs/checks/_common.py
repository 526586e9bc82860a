"""Plumbing shared by the per-env check modules: scripted episodes, controller rows, saved frames."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Iterable

import gymnasium

from envs.fidelity import FidelityRow


def steps_to_success(env: gymnasium.Env, obs: dict, policy: Callable[[int, dict], Any], max_steps: int) -> int | None:
    """Step ``env`` from ``obs`` with ``a = policy(k, obs)`` (k from 0); the step count at success, or None.

    Stops at termination (success), truncation or after ``max_steps`` steps.
    """
    for k in range(max_steps):
        obs, _, terminated, truncated, _ = env.step(policy(k, obs))
        if terminated:
            return k + 1
        if truncated:
            return None
    return None


def controller_rows(env_name: str, what: str, run: Callable[[int], int | None],
                    seeds: Iterable[int]) -> list[FidelityRow]:
    """One exact row per seed: ``"<what> (seed s, steps n)"``, 1 when ``run(seed)`` reached the goal."""
    rows = []
    for seed in seeds:
        steps = run(seed)
        rows.append(FidelityRow(env_name, f"{what} (seed {seed}, steps {steps})", 1.0,
                                1.0 if steps is not None else 0.0, 0.0))
    return rows


def save_frame(env: gymnasium.Env, path: str | Path) -> Path:
    """Save ``env.render()`` as an image at ``path`` (parent folders created), close the env, return the path."""
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(env.render()).save(path)
    env.close()
    return path
