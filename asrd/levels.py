"""The level rules of both hierarchies, and every place where HAC and HiTS differ: the shape of
the top action, the low level's time, observation and end-of-step test, the hindsight action,
and which transitions each level writes.

Both graphs have two levels. The top level is an HAC level on the env goal in both. The low level:
- HAC: pursues a subgoal g; the subgoal counts as reached as soon as every norm-group distance is
  below ε (checked after every env step); it ends when reached or after ``low_budget`` actions.
  Reward 0 if reached else −1; done = reached.
- HiTS: pursues a timed subgoal (g, τ) with τ ∈ [−1, 1] and τ_steps = (τ + 1)/2 · Δt_max; it sees
  the time left, 2(τ_steps − elapsed)/Δt_max − 1, and ends when the time left is ≤ 0; only then is
  the subgoal judged. Reward 1 if reached at the deadline else 0; done = time up.
Both also end when the env episode ends. The HER parameters of both levels are fixed when the
levels are built (``two_levels``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asrd import her
from asrd.config import RunConfig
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
    low_her_strategy: str
    low_her_goals: int
    top_her_strategy: str
    top_her_goals: int
    child_failure_penalty: float
    delta_t_aux_weight: float
    bootstrap_testing_transitions: bool = True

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

    def hindsight_action(self, achieved: np.ndarray, steps_run: int, rng: np.random.Generator) -> np.ndarray:
        """The child's achieved (goal[, time]) as a normalised top action, clipped to [−1, 1].

        HiTS' achieved time is convert(e − u) with e the env steps the child ran and u ~ U[0, 1)
        drawn from ``rng``; HAC draws nothing.
        """
        lo, hi = self.view.subgoal_low, self.view.subgoal_high
        g = (achieved - (hi + lo) / 2) / ((hi - lo) / 2)
        if self.timed:
            g = np.concatenate([[her.convert_time(steps_run - rng.random(), self.delta_t_max)], g])
        return np.clip(g, -1.0, 1.0)

    def top_ended(self, n_subgoals: int, env_done: bool) -> bool:
        """The top level ends when the env episode ends or its action budget is used."""
        return env_done or (self.top_budget is not None and n_subgoals >= self.top_budget)

    # ----- the low level -----

    def time_left_after_step(self, time_left: float) -> float:
        """HiTS: one env step less of the subgoal's time; an HAC subgoal has no time (0)."""
        return time_left - 1.0 if self.timed else 0.0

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

    def low_episode(self, obs: list, actions: list, achieved: list, subgoal: np.ndarray,
                    time_left: list) -> her.LowEpisode:
        """One subgoal episode of the low level; only HiTS keeps its time left."""
        return her.LowEpisode(np.asarray(obs), np.clip(np.asarray(actions), -1, 1), np.asarray(achieved), subgoal,
                              np.asarray(time_left) if self.timed else None)

    def low_transitions(self, ep: her.LowEpisode, criterion: Criterion, epsilon: np.ndarray,
                        rng: np.random.Generator) -> dict[str, np.ndarray]:
        if self.timed:
            return her.hits_low_transitions(ep, criterion, epsilon, self.low_her_strategy, self.low_her_goals,
                                            rng, self.delta_t_max)
        return her.hac_low_transitions(ep, criterion, epsilon, self.low_her_strategy, self.low_her_goals, rng)

    def top_transitions(self, ep: her.TopEpisode, goal_reached: her.GoalTest,
                        rng: np.random.Generator) -> dict[str, np.ndarray]:
        return her.top_transitions(ep, goal_reached, self.top_her_strategy, self.top_her_goals, rng,
                                   self.child_failure_penalty, self.delta_t_aux_weight, timed=self.timed,
                                   bootstrap_testing=self.bootstrap_testing_transitions)


def two_levels(cfg: RunConfig, view: HierarchyView, env) -> TwoLevels:
    """The hierarchy of ``cfg`` on ``env`` (an env instance, for its spaces); its budgets and Δt_max
    are the configuration's derived numbers (``RunConfig.derived``), Δt_max 0 for HAC."""
    obs_space = env.observation_space
    timed = cfg.algo == "hits"
    return TwoLevels(
        timed=timed, view=view,
        env_obs_dim=int(obs_space["observation"].shape[0]), env_goal_dim=int(obs_space["desired_goal"].shape[0]),
        env_act_low=np.asarray(env.action_space.low, np.float64), env_act_high=np.asarray(env.action_space.high, np.float64),
        top_budget=cfg.top_budget, low_budget=cfg.derived.low_budget,
        delta_t_max=cfg.derived.delta_t_max if timed else 0.0,
        low_her_strategy=cfg.low.her_strategy, low_her_goals=cfg.low.n_hindsight_goals,
        top_her_strategy=cfg.top.her_strategy, top_her_goals=cfg.top.n_hindsight_goals,
        child_failure_penalty=cfg.child_failure_penalty, delta_t_aux_weight=cfg.delta_t_aux_weight,
        bootstrap_testing_transitions=cfg.bootstrap_testing_transitions,
    )
