"""What one episode of one member came to: the record ``asrd.rollout`` returns for every episode.

A member keeps its training episodes' records until its next evaluation (``Member.window_train``,
part of its checkpoint), and the trainer's metric rows are made from them. Checkpoints pickle the
records by their class's module and name: those written while the class lived in ``asrd.rollout``
name ``asrd.rollout.EpisodeResult``, which ``asrd.rollout`` still provides (it imports it from here).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class EpisodeResult:
    """One episode of member ``member``: whether it reached the env goal, its env return, its length
    in env steps, its number of subgoals and, for each ended subgoal, the Euclidean distance between
    the achieved state and the subgoal in subgoal space, whether the member's training budget ran out
    during it, and what the env returned non-finite, if anything."""

    member: int
    success: bool
    env_return: float
    length: int
    n_subgoals: int
    subgoal_distances: list[float]
    budget_exhausted: bool = False
    nonfinite: str = ""  # what the env returned non-finite, and at which env step ("" if nothing)
