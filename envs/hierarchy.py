"""The hierarchy view: everything a two-level goal-conditioned hierarchy needs to know about an env.

The algorithms in ``asrd`` never look inside an environment. They only use this view, so HAC and
HiTS stay env-agnostic. Every env module exports one ``HierarchyView`` named ``HIERARCHY``.

Conventions (they follow how the original framework flattens observations):
- The env's ``observation`` is a flat vector whose items are in sorted key order.
- The top level observes ``concat(desired_goal, observation)`` and pursues the env goal.
- The low level observes ``observation[low_obs_indices]`` plus its subgoal (plus, in HiTS, the
  time left), and pursues a subgoal in the box ``[subgoal_low, subgoal_high]``.
- A subgoal counts as achieved iff, for every norm group ``G``, ``‖achieved[G] − subgoal[G]‖₂ < ε_G``
  (strict). Groups of size one make this a per-dimension absolute-difference test.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

ObsToSubgoal = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class HierarchyView:
    """What a hierarchy needs about one env; all arrays are float64 and read-only by convention.

    Attributes:
        name: short env name used on the command line (``drawbridge``, ``platforms``, ...).
        episode_length: the env's maximal number of steps L.
        low_obs_indices: indices of the flat observation that the low level sees.
        subgoal_low, subgoal_high: bounds of the subgoal space; the top level's tanh output is
            mapped affinely onto them.
        achieved_subgoal: maps flat observations of shape ``(..., obs_dim)`` to achieved subgoals
            ``(..., subgoal_dim)``, with the original's angle bounding and velocity clipping.
        norm_groups: the partition of subgoal dimensions into the norms of the subgoal criterion.
        epsilon0: the default subgoal threshold, one value per norm group.
        top_budget: the top level's action budget per algorithm (``"hac"``, ``"hits"``);
            ``None`` means unlimited.
        group_names: one readable name per norm group, for logs and plots.
    """

    name: str
    episode_length: int
    low_obs_indices: tuple[int, ...]
    subgoal_low: np.ndarray
    subgoal_high: np.ndarray
    achieved_subgoal: ObsToSubgoal
    norm_groups: tuple[tuple[int, ...], ...]
    epsilon0: np.ndarray
    top_budget: dict[str, int | None]
    group_names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        dims = sorted(d for group in self.norm_groups for d in group)
        if dims != list(range(self.subgoal_dim)):
            raise ValueError(f"{self.name}: norm_groups {self.norm_groups} must partition 0..{self.subgoal_dim - 1}")
        if len(self.epsilon0) != len(self.norm_groups):
            raise ValueError(f"{self.name}: epsilon0 needs one value per norm group")
        if self.group_names and len(self.group_names) != len(self.norm_groups):
            raise ValueError(f"{self.name}: group_names needs one name per norm group")

    @property
    def subgoal_dim(self) -> int:
        return int(len(self.subgoal_low))

    @property
    def n_groups(self) -> int:
        return len(self.norm_groups)
