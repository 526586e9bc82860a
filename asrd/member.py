"""One member: an independent agent of a run, with everything it owns and its checkpoint.

A member has its own env copies (training and evaluation), random stream, replay buffers, ASRD
threshold (made from its ``MemberConfig`` by ``member_threshold``), step counters and evaluation
bookkeeping. The batched networks of all members live in ``asrd.sac.BatchedSAC`` (one row per
member); everything else of a member is here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from asrd.config import MemberConfig
from asrd.episodes import EpisodeResult
from asrd.replay import LowLevelReplay, ReplayBuffer
from asrd.srd import Criterion, SubgoalThreshold


@dataclass
class Member:
    """Everything one member owns besides its network rows.

    ``window_train`` holds the training episodes since the member's last evaluation (they give
    that evaluation's train success); ``last_eval_wall`` and ``last_eval_steps`` are the run's
    wall time and the member's env steps at that evaluation; ``finished_eval`` is set once the
    member was evaluated at the end of its budget. ``subgoal_log`` collects the ended subgoals
    until the next checkpoint writes them out.

    ``step_budget`` is the member's env-step budget: the run's ``steps``, unless its training was
    ended early (``Trainer.end_budget``, e.g. by successive halving), which keeps its whole state.
    ``stop_reason`` is set when the member stopped before its budget (its networks turned
    non-finite); it then takes no further part, its network rows are cleared, and
    ``last_good_checkpoint`` is the round of the newest checkpoint written before (None if none).
    """

    index: int
    cfg: MemberConfig
    rng: np.random.Generator
    env: Any
    eval_env: Any
    srd: SubgoalThreshold
    replay_low: LowLevelReplay
    replay_top: ReplayBuffer
    step_budget: int
    total_step: int = 0
    last_learn_step: int | None = None
    train_episodes: int = 0
    env_seeded: bool = False
    eval_env_seeded: bool = False
    window_train: list[EpisodeResult] = field(default_factory=list)
    finished_eval: bool = False
    last_eval_wall: float = 0.0
    last_eval_steps: int = 0
    subgoal_log: list[tuple] = field(default_factory=list)
    stop_reason: str = ""
    last_good_checkpoint: int | None = None

    def goal_reached(self, achieved: np.ndarray, desired: np.ndarray) -> np.ndarray:
        """The env's own success test (with its goal tolerance scale), vectorised."""
        return np.asarray(self.env.compute_reward(achieved, desired, {})) == 0.0

    def state_dict(self) -> dict[str, Any]:
        """The member's full state (``subgoal_log`` excepted: a checkpoint writes it out first).

        A stopped member keeps only why and when it stopped; its last good state is in the
        checkpoint ``last_good_checkpoint``.
        """
        if self.stop_reason:
            return {"stop_reason": self.stop_reason, "last_good_checkpoint": self.last_good_checkpoint,
                    "total_step": self.total_step, "train_episodes": self.train_episodes}
        return {
            "rng": self.rng.bit_generator.state, "total_step": self.total_step,
            "last_learn_step": self.last_learn_step, "train_episodes": self.train_episodes,
            "env_seeded": self.env_seeded, "eval_env_seeded": self.eval_env_seeded,
            "env": self.env.get_state(), "eval_env": self.eval_env.get_state(), "srd": self.srd.state_dict(),
            "replay_low": self.replay_low.state_dict(), "replay_top": self.replay_top.state_dict(),
            "window_train": list(self.window_train), "finished_eval": self.finished_eval,
            "step_budget": self.step_budget,
            "last_eval_wall": self.last_eval_wall, "last_eval_steps": self.last_eval_steps,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.total_step, self.train_episodes = state["total_step"], state["train_episodes"]
        self.stop_reason = state.get("stop_reason", "")
        if self.stop_reason:
            self.last_good_checkpoint = state["last_good_checkpoint"]
            return
        self.rng.bit_generator.state = state["rng"]
        self.last_learn_step = state["last_learn_step"]
        self.env_seeded, self.eval_env_seeded = state["env_seeded"], state["eval_env_seeded"]
        self.env.set_state(state["env"])
        self.eval_env.set_state(state["eval_env"])
        self.srd.load_state_dict(state["srd"])
        self.replay_low.load_state_dict(state["replay_low"])
        self.replay_top.load_state_dict(state["replay_top"])
        self.window_train = list(state["window_train"])
        self.finished_eval = bool(state["finished_eval"])
        self.step_budget = int(state.get("step_budget", self.step_budget))  # not in checkpoints before it existed
        self.last_eval_wall, self.last_eval_steps = state["last_eval_wall"], state["last_eval_steps"]


def member_threshold(criterion: Criterion, member: MemberConfig, floor: float,
                     rule: str = "per_group") -> SubgoalThreshold:
    """A member's threshold: its explicit fixed ε (``srd_epsilon``), else ε0 × multiplier, adaptive with a
    quantile under ``rule`` (the run's ``srd_rule``)."""
    if member.srd_epsilon is not None:
        return SubgoalThreshold(np.asarray(member.srd_epsilon, np.float64), 1.0, None, member.window, floor, rule)
    return SubgoalThreshold(criterion.epsilon0, member.srd_multiplier, member.quantile, member.window, floor, rule)
