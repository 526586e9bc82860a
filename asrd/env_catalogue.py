"""The four built-in envs as ``asrd envs`` lists them, as data.

Each entry holds what the listing shows of one env: its observation, goal and action dimensions,
episode length, subgoal dimension, default subgoal thresholds ε0 (one per norm group) and the top
level's action budget per algorithm. Importing this module imports none of the envs (no
gymnasium, MuJoCo, pymunk or torch), so the listing starts in a fraction of a second;
``tests/test_env_catalogue.py`` checks every value against the env itself and its
``HierarchyView``, and that the entries are exactly ``envs.ENV_TABLE``'s, in its order.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ListedEnv:
    """One built-in env as listed: name, gymnasium id, dimensions, episode length, ε0 and top budgets."""

    name: str
    gym_id: str
    obs_dim: int
    goal_dim: int
    act_dim: int
    episode_length: int
    subgoal_dim: int
    epsilon0: tuple[float, ...]
    top_budget: dict[str, int | None]


CATALOGUE: tuple[ListedEnv, ...] = (
    ListedEnv("drawbridge", "asrd/Drawbridge-v1", 4, 1, 1, 1000, 3, (0.1, 0.05, 0.2), {"hac": 5, "hits": 5}),
    ListedEnv("platforms", "asrd/Platforms-v1", 13, 2, 1, 500, 4, (0.05, 0.2), {"hac": 10, "hits": 10}),
    ListedEnv("pendulum", "asrd/Pendulum-v1", 3, 2, 1, 1000, 2, (0.16580627893946132, 0.6),
              {"hac": 27, "hits": 22}),
    ListedEnv("ur5reacher", "asrd/UR5Reacher-v1", 6, 3, 3, 600, 6, (0.174532925,) * 3 + (2.0,) * 3,
              {"hac": 24, "hits": 24}),
)
