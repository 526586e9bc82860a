"""Hindsight relabeling: pure functions from one finished level episode to replay transitions.

Each function takes one *level episode* (for the low level: the pursuit of one subgoal; for the
top level: one env episode) and returns the transitions the original writes at its end, as a
dict of arrays ``obs, act, rew, done, obs_next`` (the low level's also ``src``, the source step of
each transition). Rewards are computed once, here, with the ε
in force at the end of the level episode, and never recomputed (as in the original).

Index draws are uniform with replacement from the member's own generator. Observations are the
flattened dicts in sorted key order: low level ``[delta_t_ach,] desired_goal, partial_observation``;
top level ``desired_goal, partial_observation``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from asrd.srd import Criterion

GoalTest = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass
class LowEpisode:
    """One subgoal episode of the low level (n env steps).

    ``obs`` holds the n+1 partial observations (before each step and after the last);
    ``actions`` the n normalised env actions; ``achieved`` the achieved subgoal on each step's
    new observation; ``goal`` the subgoal; ``time_left`` (HiTS only) the n+1 values of the time
    left in env steps, τ_steps − elapsed, before each step and after the last.
    """

    obs: np.ndarray
    actions: np.ndarray
    achieved: np.ndarray
    goal: np.ndarray
    time_left: np.ndarray | None = None


@dataclass
class TopEpisode:
    """One env episode of the top level (m subgoals).

    ``obs`` holds the m+1 top observations ``[desired_goal, observation]``; ``actions`` the
    emitted normalised actions (HiTS: ``[τ, goal]``); ``hindsight_actions`` the normalised,
    clipped achieved (goal[, time]) of each child episode; ``child_achieved`` and ``test_flags``
    one bool per subgoal; ``env_achieved`` the achieved env goal after each subgoal.
    """

    obs: np.ndarray
    actions: np.ndarray
    hindsight_actions: np.ndarray
    child_achieved: np.ndarray
    test_flags: np.ndarray
    env_achieved: np.ndarray
    desired_goal: np.ndarray


def _pack(obs: np.ndarray, act: np.ndarray, rew: np.ndarray, done: np.ndarray, obs_next: np.ndarray) -> dict[str, np.ndarray]:
    return {"obs": obs.astype(np.float32), "act": act.astype(np.float32), "rew": rew.astype(np.float32),
            "done": done.astype(np.float32), "obs_next": obs_next.astype(np.float32)}


def _concat(*rows: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}


def _pairs(n: int, draw: Callable[[int], np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(source i, goal j) index arrays from ``draw(i)``, the goal indices of transition i."""
    goals = [np.asarray(draw(i), np.int64) for i in range(n)]
    if not goals:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    return np.repeat(np.arange(n, dtype=np.int64), [len(g) for g in goals]), np.concatenate(goals)


def hac_goal_indices(n: int, strategy: str, k: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(source i, goal j) pairs of HAC hindsight goals for an episode of n transitions.

    ``future``: j uniform with replacement from {i+1, …, n−1}, min(k, n−1−i) goals (the current
    transition is excluded, so the last one gets none). ``episode``: j uniform from {0, …, n−1},
    min(k, n) goals. ``final``: j = n−1, one goal per transition (the original's ``final`` crashes;
    this is its intended behaviour, without the original's "only if the env was done" condition).
    """
    if strategy == "future":
        return _pairs(n, lambda i: rng.integers(i + 1, n, size=min(k, n - 1 - i)) if i < n - 1 else [])
    if strategy == "episode":
        return _pairs(n, lambda i: rng.integers(0, n, size=min(k, n)))
    if strategy == "final":
        return _pairs(n, lambda i: [n - 1])
    raise ValueError(f"her_strategy: unknown strategy {strategy!r}")


def hits_goal_indices(n: int, strategy: str, k: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(source i, goal j) pairs of timed HER for an episode of n transitions.

    ``future``: m = 2(n−i)/n · k rounded stochastically (⌊m⌋, plus one with probability frac(m)),
    j uniform with replacement from {i, …, n−1} (the current transition is included).
    ``final``: j = n−1 only.
    """
    def future(i: int) -> np.ndarray:
        m = 2.0 * (n - i) / n * k
        return rng.integers(i, n, size=int(np.floor(m)) + int(rng.random() < m - np.floor(m)))

    if strategy == "future":
        return _pairs(n, future)
    if strategy == "final":
        return _pairs(n, lambda i: [n - 1])
    raise ValueError(f"her_strategy: timed HER supports 'future' and 'final', not {strategy!r}")


def hac_low_transitions(ep: LowEpisode, criterion: Criterion, epsilon: np.ndarray, strategy: str,
                        k: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """HAC low level: the original transitions (reward 0/−1, done = reached) and their HER copies."""
    n = len(ep.actions)
    goals = np.broadcast_to(ep.goal, (n, len(ep.goal)))
    src, dst = hac_goal_indices(n, strategy, k, rng)
    all_src = np.concatenate([np.arange(n), src])
    all_goal = np.concatenate([goals, ep.achieved[dst]])
    reached = criterion.reached(ep.achieved[all_src], all_goal, epsilon)
    out = _pack(
        np.concatenate([all_goal, ep.obs[all_src]], axis=1), ep.actions[all_src],
        reached.astype(np.float64) - 1.0, reached,
        np.concatenate([all_goal, ep.obs[all_src + 1]], axis=1),
    )
    out["src"] = all_src
    return out


def convert_time(steps: np.ndarray | float, delta_t_max: float) -> np.ndarray:
    """HiTS' time normalisation: env steps t -> 2t/Δt_max − 1 (not clipped)."""
    return 2.0 * np.asarray(steps, np.float64) / delta_t_max - 1.0


def hits_low_transitions(ep: LowEpisode, criterion: Criterion, epsilon: np.ndarray, strategy: str,
                         k: int, rng: np.random.Generator, delta_t_max: float) -> dict[str, np.ndarray]:
    """HiTS low level: reward 1 iff achieved at the deadline, done = time up, plus timed HER copies.

    A copy with goal j of source i gets the time left j − i + 1 − u before and j − i − u after the
    step, u ~ U[0, 1), so only j = i copies are time-up (and then reach their goal: reward 1).
    """
    assert ep.time_left is not None
    n = len(ep.actions)
    d = len(ep.goal)
    time_up = ep.time_left[1:] <= 0
    reached = criterion.reached(ep.achieved, ep.goal, epsilon) & time_up
    goals = np.broadcast_to(ep.goal, (n, d))
    original = _pack(
        np.concatenate([convert_time(ep.time_left[:-1], delta_t_max)[:, None], goals, ep.obs[:-1]], axis=1),
        ep.actions, reached, time_up,
        np.concatenate([convert_time(ep.time_left[1:], delta_t_max)[:, None], goals, ep.obs[1:]], axis=1),
    )
    original["src"] = np.arange(n, dtype=np.int64)
    src, dst = hits_goal_indices(n, strategy, k, rng)
    if len(src) == 0:
        return original
    u = rng.random(len(src))
    left_before = (dst - src) + 1 - u
    left_after = (dst - src) - u
    her_goal = ep.achieved[dst]
    her_up = left_after <= 0
    her_reached = criterion.reached(ep.achieved[src], her_goal, epsilon) & her_up
    copies = _pack(
        np.concatenate([convert_time(left_before, delta_t_max)[:, None], her_goal, ep.obs[src]], axis=1),
        ep.actions[src], her_reached, her_up,
        np.concatenate([convert_time(left_after, delta_t_max)[:, None], her_goal, ep.obs[src + 1]], axis=1),
    )
    copies["src"] = src
    return _concat(original, copies)


def top_transitions(ep: TopEpisode, goal_reached: GoalTest, strategy: str, k: int, rng: np.random.Generator,
                    child_failure_penalty: float, delta_t_aux_weight: float = 0.0,
                    timed: bool = False, bootstrap_testing: bool = True) -> dict[str, np.ndarray]:
    """Top level (an HAC level in both graphs): testing, hindsight-action and hindsight-goal transitions.

    - Testing transition, only for a test-flagged subgoal the child did not achieve: reward =
      ``child_failure_penalty`` alone, the original action, done = the top level's own goal
      achievement, so the penalty is bootstrapped (the original code's
      ``bootstrap_testing_transitions: true``). With ``bootstrap_testing`` false, done = True: the
      target is the penalty alone, the HAC paper's γ = 0 for these transitions.
    - Hindsight-action transition, always: the original action if the child achieved it, else the
      child's achieved (goal[, time]); the reward is the one computed with the original action.
    - HER copies of the hindsight-action transitions: goal := env goal achieved after subgoal j;
      reward and done recomputed, the Δt penalty from the copy's (hindsight) action.

    Reward of a top transition: (0 if the env goal is reached else −1) − w·(τ + 1)/2 (HiTS, w =
    ``delta_t_aux_weight``, τ the normalised time of the action; 0 for HAC).
    """
    m = len(ep.actions)
    g = len(ep.desired_goal)
    desired = np.broadcast_to(ep.desired_goal, (m, g))
    success = goal_reached(ep.env_achieved, desired)

    def aux(actions: np.ndarray) -> np.ndarray:
        if not timed or delta_t_aux_weight == 0.0:
            return np.zeros(len(actions))
        return -delta_t_aux_weight * (actions[:, 0].astype(np.float64) + 1.0) / 2.0

    base_reward = success.astype(np.float64) - 1.0 + aux(ep.actions)
    parts = []
    failed_test = ep.test_flags & ~ep.child_achieved
    if failed_test.any():
        idx = np.flatnonzero(failed_test)
        done = success[idx] if bootstrap_testing else np.ones(len(idx), bool)
        parts.append(_pack(ep.obs[idx], ep.actions[idx], np.full(len(idx), child_failure_penalty),
                           done, ep.obs[idx + 1]))
    hind_act = np.where(ep.child_achieved[:, None], ep.actions, ep.hindsight_actions)
    parts.append(_pack(ep.obs[:-1], hind_act, base_reward, success, ep.obs[1:]))
    src, dst = hac_goal_indices(m, strategy, k, rng)
    if len(src):
        new_goal = ep.env_achieved[dst]
        reached = goal_reached(ep.env_achieved[src], new_goal)
        obs = ep.obs[src].copy()
        obs_next = ep.obs[src + 1].copy()
        obs[:, :g] = new_goal
        obs_next[:, :g] = new_goal
        parts.append(_pack(obs, hind_act[src], reached.astype(np.float64) - 1.0 + aux(hind_act[src]),
                           reached, obs_next))
    return _concat(*parts)
