"""Small goal envs for the tests of external envs (``goal_envs:PointGoalEnv`` and friends)."""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces


class PointGoalEnv(gymnasium.Env):
    """A point in [-1, 1]² moved by 0.2·action towards a random goal; success within ``distance_threshold``."""

    metadata = {"render_modes": []}
    distance_threshold = 0.15

    def __init__(self, render_mode: str | None = None, goal_bound: float = 1.0) -> None:
        box = spaces.Box(-goal_bound, goal_bound, shape=(2,), dtype=np.float64)
        self.observation_space = spaces.Dict({"observation": spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64),
                                              "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._pos = np.zeros(2)
        self._goal = np.zeros(2)

    def _obs(self) -> dict:
        return {"observation": self._pos.copy(), "achieved_goal": self._pos.copy(), "desired_goal": self._goal.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._pos = self.np_random.uniform(-1.0, 1.0, 2)
        self._goal = self.np_random.uniform(-1.0, 1.0, 2)
        return self._obs(), {}

    def step(self, action):
        self._pos = np.clip(self._pos + 0.2 * np.asarray(action, np.float64), -1.0, 1.0)
        success = bool(np.linalg.norm(self._pos - self._goal) < self.distance_threshold)
        return self._obs(), float(self.compute_reward(self._pos, self._goal, {})), success, False, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info):
        d = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        return -(d >= self.distance_threshold).astype(np.float64)


class UnboundedGoalEnv(PointGoalEnv):
    """The same task with an unbounded achieved_goal space."""

    def __init__(self, render_mode: str | None = None) -> None:
        super().__init__(render_mode, goal_bound=np.inf)


gymnasium.register("PointGoal-v0", entry_point="goal_envs:PointGoalEnv", max_episode_steps=20)


class NonFiniteGoalEnv(PointGoalEnv):
    """``PointGoalEnv`` that returns NaN in one part of its step (``observation``, ``achieved_goal``,
    ``desired_goal`` or ``reward``) once it has taken ``nan_after`` steps over its lifetime."""

    def __init__(self, render_mode: str | None = None, nan_after: int = 60, part: str = "observation") -> None:
        super().__init__(render_mode)
        self.nan_after, self.part, self.steps_taken = nan_after, part, 0

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        self.steps_taken += 1
        if self.steps_taken >= self.nan_after:
            if self.part == "reward":
                reward = float("nan")
            else:
                obs[self.part] = np.full_like(obs[self.part], np.nan)
        return obs, reward, terminated, truncated, info
