"""Where HAC and HiTS differ: the shape of the top action, the low level's observation and its
end-of-step test, and which low-level transitions are written.

Both graphs have two levels. The top level is an HAC level on the env goal in both. The low level:
- HAC: pursues a subgoal g; the subgoal counts as reached as soon as every norm-group distance is
  below ε (checked after every env step); it ends when reached or after ``low_budget`` actions.
  Reward 0 if reached else −1; done = reached.
- HiTS: pursues a timed subgoal (g, τ) with τ ∈ [−1, 1] and τ_steps = (τ + 1)/2 · Δt_max; it sees
  the time left, 2(τ_steps − elapsed)/Δt_max − 1, and ends when the time left is ≤ 0; only then is
  the subgoal judged. Reward 1 if reached at the deadline else 0; done = time up.
Both also end when the env episode ends.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asrd import her
from asrd.config import RunConfig, delta_t_max, low_budget
from asrd.srd import Criterion
from envs.hierarchy import HierarchyView


@dataclass(frozen=True)
class TwoLevels:
    """Shapes and the HAC/HiTS-specific rules of one two-level hierarchy."""

    timed: bool
    view: HierarchyView
    env_obs_dim: int
    env_goal_dim: int
    env_act_low: np.ndarray
    env_act_high: np.ndarray
    top_budget: int | None
    low_budget: int
    delta_t_max: float

    @property
    def subgoal_dim(self) -> int:
        return self.view.subgoal_dim

    @property
    def top_obs_dim(self) -> int:
        return self.env_goal_dim + self.env_obs_dim

    @property
    def top_act_dim(self) -> int:
        return self.subgoal_dim + (1 if self.timed else 0)

    @property
    def low_obs_dim(self) -> int:
        return (1 if self.timed else 0) + self.subgoal_dim + len(self.view.low_obs_indices)

    @property
    def low_act_dim(self) -> int:
        return len(self.env_act_low)

    # ----- the top action -----

    def subgoal_from_action(self, action: np.ndarray) -> tuple[np.ndarray, float]:
        """Normalised top action -> (subgoal in subgoal-space units, τ_steps; 0 for HAC)."""
        u = action[1:] if self.timed else action
        lo, hi = self.view.subgoal_low, self.view.subgoal_high
        goal = u * (hi - lo) / 2 + (hi + lo) / 2
        tau_steps = (float(action[0]) + 1.0) / 2.0 * self.delta_t_max if self.timed else 0.0
        return goal, tau_steps

    def hindsight_action(self, achieved: np.ndarray, steps_run: int, u: float) -> np.ndarray:
        """The child's achieved (goal[, time]) as a normalised top action, clipped to [−1, 1].

        HiTS' achieved time is convert(e − u) with e the env steps the child ran, u ~ U[0, 1).
        """
        lo, hi = self.view.subgoal_low, self.view.subgoal_high
        g = (achieved - (hi + lo) / 2) / ((hi - lo) / 2)
        if self.timed:
            g = np.concatenate([[her.convert_time(steps_run - u, self.delta_t_max)], g])
        return np.clip(g, -1.0, 1.0)

    # ----- the low level -----

    def low_observation(self, subgoal: np.ndarray, env_obs: np.ndarray, time_left: float) -> np.ndarray:
        partial = env_obs[list(self.view.low_obs_indices)]
        if self.timed:
            return np.concatenate([[her.convert_time(time_left, self.delta_t_max)], subgoal, partial])
        return np.concatenate([subgoal, partial])

    def low_step_end(self, reached_now: bool, n_taken: int, time_left: float, env_done: bool) -> tuple[bool, bool]:
        """(achieved, ended) of the low level after one env step.

        HAC: achieved = reached now; ended = achieved or budget used or env done.
        HiTS: achieved = reached now and time up; ended = time up or env done.
        """
        if self.timed:
            time_up = time_left <= 0
            return reached_now and time_up, time_up or env_done
        return reached_now, reached_now or n_taken >= self.low_budget or env_done

    def low_transitions(self, ep: her.LowEpisode, criterion: Criterion, epsilon: np.ndarray, cfg: RunConfig,
                        rng: np.random.Generator) -> dict[str, np.ndarray]:
        lvl = cfg.low
        if self.timed:
            return her.hits_low_transitions(ep, criterion, epsilon, lvl.her_strategy, lvl.n_hindsight_goals,
                                            rng, self.delta_t_max)
        return her.hac_low_transitions(ep, criterion, epsilon, lvl.her_strategy, lvl.n_hindsight_goals, rng)

    def top_transitions(self, ep: her.TopEpisode, goal_reached: her.GoalTest, cfg: RunConfig,
                        rng: np.random.Generator) -> dict[str, np.ndarray]:
        lvl = cfg.top
        return her.top_transitions(ep, goal_reached, lvl.her_strategy, lvl.n_hindsight_goals, rng,
                                   cfg.child_failure_penalty, cfg.delta_t_aux_weight, timed=self.timed)


def two_levels(cfg: RunConfig, view: HierarchyView, env) -> TwoLevels:
    """The hierarchy of ``cfg`` on ``env`` (an env instance, for its spaces)."""
    obs_space = env.observation_space
    timed = cfg.algo == "hits"
    return TwoLevels(
        timed=timed, view=view,
        env_obs_dim=int(obs_space["observation"].shape[0]), env_goal_dim=int(obs_space["desired_goal"].shape[0]),
        env_act_low=np.asarray(env.action_space.low, np.float64), env_act_high=np.asarray(env.action_space.high, np.float64),
        top_budget=cfg.top_budget,
        low_budget=low_budget(cfg) if cfg.top_budget is not None or cfg.low_budget is not None else 0,
        delta_t_max=delta_t_max(cfg) if timed else 0.0,
    )
