"""Collecting experience: one episode of every member, stepped in lockstep in env time.

Per env step, from the top down (the original's forward pass, env step, then backward pass):
1. **Who acts.** Members whose subgoal ended get a new one from the top level (one batched
   forward, the others masked). Every running member's low level acts (one batched forward).
   In training each query takes a uniform random action with probability
   ``fully_random_fraction``; each new subgoal is test-flagged with probability
   ``testing_fraction``.
2. **The env** of each member steps with the low action mapped onto its bounds.
3. **Who ended and why.** The low level ends when its subgoal is reached (HAC) or its time is up
   (HiTS), when its action budget is used (HAC), or when the env episode ends. The top level
   ends when the env goal is reached, when its action budget is used, or when the env ends.
4. **What each level records** (training only). At a low-level end (``_end_subgoal``) its
   subgoal episode is relabeled and stored; the top level registers one transition (child
   achieved?, the child's achieved goal, test flag); last, ASRD gets one sample, the per-group
   distances between the achieved state and the subgoal (``Criterion.distances``), which sets
   ε for the next subgoal. At a top-level end (``_end_episode``) the env episode's top
   transitions are relabeled and stored.

Where the members' envs live in worker processes (``asrd.env_workers``), step 2 steps all of them
at once, after every member's action is known; the rest is done per member as before. Each
member's random draws are its own stream's and its env gets the same calls in the same order, so
this changes nothing of any member's episode.

A member whose training budget runs out stops at once, mid-episode, as the original does. An
episode whose env returns a non-finite observation, goal or reward ends there, stores nothing
more, and its result names what and where (``EpisodeResult.nonfinite``); the trainer stops that
member, as it does one whose loss turns non-finite.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from asrd import her
from asrd.config import RunConfig
from asrd.env_workers import EnvPool
from asrd.episodes import EpisodeResult  # checkpoints from before asrd.episodes name asrd.rollout.EpisodeResult
from asrd.levels import TwoLevels
from asrd.member import Member
from asrd.sac import BatchedSAC
from asrd.srd import Criterion


@dataclass
class Running:
    """One member's state within its current episode (training or evaluation)."""

    member: Member
    env: Any
    obs: dict
    training: bool
    ep_step: int = 0
    env_return: float = 0.0
    success: bool = False
    need_subgoal: bool = True
    # current subgoal
    action: np.ndarray | None = None
    subgoal: np.ndarray | None = None
    time_left: float = 0.0
    n_taken: int = 0
    test_flag: bool = False
    deterministic_child: bool = False
    # level episodes (training only)
    low_obs: list = field(default_factory=list)
    low_actions: list = field(default_factory=list)
    low_achieved: list = field(default_factory=list)
    low_time_left: list = field(default_factory=list)
    top_obs: list = field(default_factory=list)
    top_actions: list = field(default_factory=list)
    top_hindsight: list = field(default_factory=list)
    top_child_achieved: list = field(default_factory=list)
    top_test_flags: list = field(default_factory=list)
    top_env_achieved: list = field(default_factory=list)
    n_subgoals: int = 0
    distances: list = field(default_factory=list)
    done: bool = False
    budget_exhausted: bool = False
    nonfinite: str = ""

    def result(self) -> EpisodeResult:
        return EpisodeResult(self.member.index, self.success, self.env_return, self.ep_step, self.n_subgoals,
                             self.distances, self.budget_exhausted, self.nonfinite)


def _top_observation(obs: dict) -> np.ndarray:
    return np.concatenate([obs["desired_goal"], obs["observation"]])


_OBS_PARTS = (("observation", "observation"), ("achieved_goal", "achieved goal"), ("desired_goal", "desired goal"))


def nonfinite_part(obs: dict, reward: float = 0.0) -> str:
    """The first of the observation's parts, or the reward, that holds a NaN or an infinity ("" if none)."""
    for key, name in _OBS_PARTS:
        if key in obs and not np.all(np.isfinite(obs[key])):
            return name
    return "" if np.isfinite(reward) else "reward"


class Collector:
    """Runs lockstep episodes of all members with the current policies of both levels."""

    def __init__(self, cfg: RunConfig, levels: TwoLevels, criterion: Criterion,
                 top: BatchedSAC, low: BatchedSAC, env_pool: EnvPool | None = None) -> None:
        self.cfg, self.levels, self.criterion = cfg, levels, criterion
        self.top, self.low = top, low
        self.env_pool = env_pool  # where the members' envs live, if not in this process
        self.k = cfg.n_members
        self.act_scale = (levels.env_act_high - levels.env_act_low) / 2
        self.act_mid = (levels.env_act_high + levels.env_act_low) / 2
        self.low_idx = list(levels.view.low_obs_indices)
        self.top_obs_buf = np.zeros((self.k, levels.top_obs_dim), np.float32)
        self.low_obs_buf = np.zeros((self.k, levels.low_obs_dim), np.float32)
        self.top_noise = np.zeros((self.k, levels.top_act_dim), np.float32)
        self.low_noise = np.zeros((self.k, levels.low_act_dim), np.float32)

    def start(self, member: Member, training: bool) -> Running:
        """Reset the member's training or evaluation env; its first reset is seeded from the member's stream."""
        env = member.env if training else member.eval_env
        seeded = member.env_seeded if training else member.eval_env_seeded
        obs, _ = env.reset() if seeded else env.reset(seed=int(member.rng.integers(2**31)))
        if training:
            member.env_seeded = True
        else:
            member.eval_env_seeded = True
        running = Running(member=member, env=env, obs=obs, training=training)
        self._check_finite(running, obs, 0.0, "reset")
        return running

    def _check_finite(self, s: Running, obs: dict, reward: float, when: str) -> bool:
        """End the episode where the env returned a non-finite value, naming it; True if it did."""
        part = nonfinite_part(obs, reward)
        if part:
            episode = "a training" if s.training else "an evaluation"
            s.nonfinite = (f"{self.cfg.env} returned a non-finite {part} at the {when} of {episode} episode "
                           f"(after {s.member.total_step:,} training env steps)")
            s.done = True
        return bool(part)

    def run(self, members: list[Member], training: bool,
            observer: Callable[[Any], None] | None = None) -> list[EpisodeResult]:
        """One episode of each given member, in lockstep; training episodes store, evaluation ones do not.

        ``observer``, if given, is called after every env step with the member's running state
        (its ``env``, ``subgoal`` and ``time_left``), e.g. to render frames.
        """
        states = [self.start(m, training) for m in members]
        while True:
            running = [s for s in states if not s.done]
            if not running:
                return [s.result() for s in states]
            self.step(running, observer)

    def step(self, running: list[Running], observer: Callable[[Any], None] | None = None) -> None:
        """One env step of every given running episode; each is a training or an evaluation episode.

        Evaluation rows act deterministically (tanh μ) and never take random actions.
        """
        lv = self.levels
        # 1. who acts: the top level for members whose subgoal ended
        choosing = [s for s in running if s.need_subgoal]
        if choosing:
            for s in choosing:
                i = s.member.index
                self.top_obs_buf[i] = _top_observation(s.obs)
                self.top_noise[i] = s.member.rng.standard_normal(lv.top_act_dim) if s.training else 0.0
            actions = self.top.act(self.top_obs_buf, self.top_noise)
            for s in choosing:
                self._new_subgoal(s, actions[s.member.index])
        # the low level acts for every running member
        for s in running:
            i = s.member.index
            self.low_obs_buf[i] = lv.low_observation(s.subgoal, s.obs["observation"], s.time_left)
            stochastic = s.training and not s.deterministic_child
            self.low_noise[i] = s.member.rng.standard_normal(lv.low_act_dim) if stochastic else 0.0
        low_actions = self.low.act(self.low_obs_buf, self.low_noise)
        # 2. the envs step; 3./4. who ended, and what each level records
        if self.env_pool is not None:
            self._pooled_env_steps(running, low_actions, observer)
            return
        for s in running:
            u = self._low_action(s, low_actions[s.member.index])
            self._env_step(s, u)
            if observer is not None:
                observer(s)

    def _low_action(self, s: Running, u: np.ndarray) -> np.ndarray:
        """The member's low action: the policy's, or in training a uniform random one with probability
        ``fully_random_fraction`` (drawn from the member's stream)."""
        if s.training and not s.deterministic_child and s.member.rng.random() < self.cfg.fully_random_fraction:
            u = s.member.rng.uniform(-1.0, 1.0, self.levels.low_act_dim)
        return np.asarray(u, np.float64)

    def _pooled_env_steps(self, running: list[Running], low_actions: np.ndarray,
                          observer: Callable[[Any], None] | None) -> None:
        """Steps 2-4 with the envs in worker processes: every member's action, then all envs at once,
        then each member's end tests and records."""
        assert self.env_pool is not None
        moves = [self._low_action(s, low_actions[s.member.index]) for s in running]
        results = self.env_pool.step_all([s.env for s in running],
                                         [u * self.act_scale + self.act_mid for u in moves])
        for s, u, result in zip(running, moves, results):
            self._after_env_step(s, u, result)
            if observer is not None:
                observer(s)

    def _new_subgoal(self, s: Running, action: np.ndarray) -> None:
        cfg, lv = self.cfg, self.levels
        rng = s.member.rng
        action = np.asarray(action, np.float64)
        training = s.training
        s.test_flag = False
        if training:
            if rng.random() < cfg.fully_random_fraction:
                action = rng.uniform(-1.0, 1.0, lv.top_act_dim)
            s.test_flag = bool(rng.random() < cfg.testing_fraction)
        s.deterministic_child = training and s.test_flag and cfg.deterministic_subgoal_tests
        s.action = np.clip(action, -1.0, 1.0)
        s.subgoal, s.time_left = lv.subgoal_from_action(s.action)
        s.n_taken = 0
        s.need_subgoal = False
        if training:
            if not s.top_obs:
                s.top_obs.append(_top_observation(s.obs))
            s.low_obs = [s.obs["observation"][self.low_idx]]
            s.low_actions, s.low_achieved = [], []
            s.low_time_left = [s.time_left]

    def _env_step(self, s: Running, u: np.ndarray) -> None:
        """One env step of one member: the env steps, the subgoal is tested, then the end of the
        subgoal and the end of the episode are handled, in that order."""
        self._after_env_step(s, u, s.env.step(u * self.act_scale + self.act_mid))

    def _after_env_step(self, s: Running, u: np.ndarray, result: tuple) -> None:
        """``_env_step`` after the env stepped with ``u`` (normalised) and returned ``result``."""
        lv, member = self.levels, s.member
        obs, reward, terminated, truncated, _ = result
        if self._check_finite(s, obs, reward, f"env step {s.ep_step + 1}"):
            return
        s.obs = obs
        s.ep_step += 1
        s.env_return += float(reward)
        s.success = s.success or bool(terminated)
        env_done = bool(terminated or truncated)
        achieved_sub = lv.view.achieved_subgoal(obs["observation"])
        s.n_taken += 1
        s.time_left = lv.time_left_after_step(s.time_left)
        epsilon = member.srd.epsilon()
        distances = self.criterion.distances(achieved_sub, s.subgoal)
        reached_now = bool(np.all(distances < epsilon))  # Criterion.reached, reusing the distances
        child_achieved, low_ended = lv.low_step_end(reached_now, s.n_taken, s.time_left, env_done)
        if s.training:
            s.low_obs.append(obs["observation"][self.low_idx])
            s.low_actions.append(u)
            s.low_achieved.append(achieved_sub)
            s.low_time_left.append(s.time_left)
            member.total_step += 1
            if member.total_step >= self.cfg.steps:
                s.done, s.budget_exhausted = True, True
                return
        if not low_ended:
            return
        self._end_subgoal(s, achieved_sub, distances, epsilon, child_achieved)
        if lv.top_ended(s.n_subgoals, env_done):
            self._end_episode(s)
        else:
            s.need_subgoal = True

    def _end_subgoal(self, s: Running, achieved_sub: np.ndarray, distances: np.ndarray, epsilon: np.ndarray,
                     child_achieved: bool) -> None:
        """The low level's subgoal ended (after ``s.obs``); in training, each level records it.

        The order matters (paper Algorithm 1): the subgoal episode is relabeled with the ε that
        was in force while it ran (its rewards are fixed now and never recomputed), the top level
        registers its transition, and the record of the ended subgoal keeps that ε; only then
        does the ended subgoal's distance enter the ASRD window, which gives ε for the next
        subgoal. The member's stream draws the low level's HER goals first, then (HiTS) the
        hindsight action's time.
        """
        lv, member = self.levels, s.member
        s.n_subgoals += 1
        s.distances.append(float(np.linalg.norm(achieved_sub - s.subgoal)))
        if not s.training:
            return
        ep = lv.low_episode(s.low_obs, s.low_actions, s.low_achieved, s.subgoal, s.low_time_left)
        member.replay_low.add_episode(ep.obs, lv.low_transitions(ep, self.criterion, epsilon, member.rng))
        s.top_actions.append(s.action)
        s.top_hindsight.append(lv.hindsight_action(achieved_sub, s.n_taken, member.rng))
        s.top_child_achieved.append(child_achieved)
        s.top_test_flags.append(s.test_flag)
        s.top_env_achieved.append(np.asarray(s.obs["achieved_goal"], np.float64))
        s.top_obs.append(_top_observation(s.obs))
        member.subgoal_log.append((member.total_step, np.abs(achieved_sub - s.subgoal), child_achieved,
                                   epsilon.copy()))
        member.srd.record(distances)  # ε for the next subgoal

    def _end_episode(self, s: Running) -> None:
        """The top level ended: the episode is over; in training its top transitions are relabeled and stored."""
        s.done = True
        if not s.training:
            return
        ep = her.TopEpisode(np.asarray(s.top_obs), np.asarray(s.top_actions), np.asarray(s.top_hindsight),
                            np.asarray(s.top_child_achieved, bool), np.asarray(s.top_test_flags, bool),
                            np.asarray(s.top_env_achieved), np.asarray(s.obs["desired_goal"], np.float64))
        s.member.replay_top.add(self.levels.top_transitions(ep, s.member.goal_reached, s.member.rng))
