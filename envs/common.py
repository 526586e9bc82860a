"""Env-agnostic helpers shared by the four envs: constructor validation, RNG state, per-dimension goal test."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np


def check_ctor_args(render_mode: str | None, goal_tolerance_scale: float, modes: Sequence[str]) -> float:
    """Validate the two common constructor arguments; returns the scale as a float."""
    if render_mode is not None and render_mode not in modes:
        raise ValueError(f"render_mode must be None or one of {list(modes)}, got {render_mode!r}")
    try:
        scale = float(goal_tolerance_scale)
    except (TypeError, ValueError):
        raise ValueError(f"goal_tolerance_scale must be a positive number, got {goal_tolerance_scale!r}") from None
    if not np.isfinite(scale) or scale <= 0.0:
        raise ValueError(f"goal_tolerance_scale must be > 0, got {goal_tolerance_scale!r}")
    return scale


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    """A picklable deep copy of a generator's bit-generator state."""
    state = rng.bit_generator.state
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in state.items()}


def restore_rng(state: dict[str, Any]) -> np.random.Generator:
    """A fresh generator of the same bit-generator type, set to ``state``."""
    bit_generator = getattr(np.random, state["bit_generator"])()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


def per_dim_goal_reward(achieved_goal, desired_goal, tol):
    """0.0 where every ``|achieved_i - desired_i| <= tol_i`` (inclusive) along the last axis, else -1.0.

    ``tol`` is a scalar or one tolerance per dimension. A single goal gives a Python float, a batch
    an array of rewards.
    """
    diff = np.abs(np.asarray(achieved_goal, dtype=np.float64) - np.asarray(desired_goal, dtype=np.float64))
    success = np.all(diff <= tol, axis=-1)
    return np.where(success, 0.0, -1.0) if np.ndim(success) else (0.0 if success else -1.0)
