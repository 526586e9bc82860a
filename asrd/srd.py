"""Subgoal Required Distance (SRD): the lower level's subgoal threshold ε, fixed or adaptive.

A subgoal counts as reached iff, for every norm group G, ‖achieved[G] − subgoal[G]‖₂ < ε_G (strict).

- Fixed SRD: ε = ε0 × multiplier for the whole run (the original HAC/HiTS behaviour with
  multiplier 1), or an explicit ε per group (a member's ``srd_epsilon``).
- Adaptive SRD (ASRD, paper §4, Algorithm 1, Eq. 2): after every ended higher-level action the
  distance vector between the subgoal and the state reached is pushed into a FIFO of size N
  (``window``). Once the FIFO holds N samples, ε_j is the quantile of order q_j of the j-th
  components. Until then ε0 × multiplier applies. A small positive floor keeps ε > 0, because
  ε = 0 would reject every subgoal under the strict test.

Criterion (``grouped`` or ``box``):
- ``grouped`` (default) keeps the env's norm groups. Each sample component is the L2 norm of one
  group, so for Platforms (position and velocity, each 2-D) ε is the quantile of the group
  norms. For 1-D groups (Drawbridge, Pendulum, UR5) this is exactly Eq. 2 per dimension.
- ``box`` splits every group into its dimensions: a per-dimension |Δ| test with one ε per
  dimension (a box acceptance region instead of a disc), each starting from its group's ε0.

Rule (``per_group`` or ``joint``, the run's ``srd_rule``):
- ``per_group`` (default, Algorithm 1 as written): ε_j is the q_j-quantile of group j alone. With
  several groups only about a fraction q of the window passes *each* group's test, and far fewer
  pass all of them at once (with independent groups about q^n: UR5Reacher's six 10 % quantiles
  let ~0–0.5 % of the subgoals count as reached).
- ``joint`` (§4: "SRD is designated online for a given fraction of recent final episode states to
  have got close enough to their goals"): keep the per-group thresholds' shape and scale them all
  by one factor so that a fraction q of the window is reached in every group at once. With
  e_j = max(Q_q(d_·j), floor) the per-group thresholds (as above) and the window's samples d_ij,

      r_i = max_j d_ij / e_j,    s = Q_q(r_1, …, r_N),    ε_j = max(s·e_j, floor),

  with Q_q numpy's default (linear) quantile, the one the per-group rule uses. Why: for every
  sample i, d_ij < s·e_j for all j ⇔ max_j d_ij/e_j < s ⇔ r_i < s, so the samples reached under
  ε are exactly those whose ratio r_i lies strictly below the q-quantile of the ratios: the
  joint fraction is the one-dimensional fraction of the r_i, ≈ q. Precisely, with h = (N − 1)·q
  and the r_i distinct, the linear quantile lies strictly between the ⌊h⌋-th and the next order
  statistic (0-based) when h is fractional and equals the h-th when h is whole, so exactly ⌈h⌉ of
  the N samples are reached: a fraction in [q − q/N, q + (1 − q)/N), the same count the per-group
  rule gives each group alone. Ties: the test is strict, so a sample whose ratio equals s is not
  reached; where several ratios tie at s, the reached fraction is #{i: r_i < s}/N, less than
  ⌈h⌉/N (all ratios equal: none is reached, as with per_group and equal distances). The floor only
  raises ε, so it only adds reached samples; s·e_j is one rounded product, so a sample whose ratio
  equals s to the last bit may fall on either side. With one group, r_i = d_i/e is increasing in
  d_i and the linear quantile commutes with a positive scale, so s = Q_q(d)/e = 1 (or < 1 where the
  floor lifted e, and then s·e < floor): ε = e, the per-group rule exactly, which the code returns
  without the rounding of s·e. Joint needs one order q for all groups. Before the window is full
  the fixed ε0 × multiplier applies under both rules.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from envs.hierarchy import HierarchyView

SRD_RULES = ("per_group", "joint")


@dataclass(frozen=True)
class Criterion:
    """The norm groups of the subgoal test and the default threshold ε0 of each group."""

    groups: tuple[tuple[int, ...], ...]
    epsilon0: np.ndarray
    names: tuple[str, ...]

    @property
    def n_groups(self) -> int:
        return len(self.groups)

    def distances(self, achieved: np.ndarray, subgoal: np.ndarray) -> np.ndarray:
        """Per-group L2 distances, shape ``(..., n_groups)``."""
        diff = np.asarray(achieved, np.float64) - np.asarray(subgoal, np.float64)
        if all(len(g) == 1 for g in self.groups):
            return np.abs(diff[..., [g[0] for g in self.groups]])
        return np.stack([np.sqrt(np.sum(diff[..., list(g)] ** 2, axis=-1)) for g in self.groups], axis=-1)

    def reached(self, achieved: np.ndarray, subgoal: np.ndarray, epsilon: np.ndarray) -> np.ndarray:
        """True where every group distance is strictly below its ε."""
        return np.all(self.distances(achieved, subgoal) < epsilon, axis=-1)


def make_criterion(view: HierarchyView, kind: str = "grouped") -> Criterion:
    """The env's grouped-L2 criterion, or its per-dimension ``box`` variant."""
    names = view.group_names or tuple(f"g{j}" for j in range(view.n_groups))
    if kind == "grouped":
        return Criterion(tuple(view.norm_groups), np.asarray(view.epsilon0, np.float64), tuple(names))
    if kind == "box":
        groups, eps0, box_names = [], [], []
        for group, eps, name in zip(view.norm_groups, view.epsilon0, names):
            for k, dim in enumerate(group):
                groups.append((dim,))
                eps0.append(eps)
                box_names.append(name if len(group) == 1 else f"{name}[{k}]")
        return Criterion(tuple(groups), np.asarray(eps0, np.float64), tuple(box_names))
    raise ValueError(f"srd_criterion: expected 'grouped' or 'box', got {kind!r}")


class SubgoalThreshold:
    """ε for one member: fixed (``quantile=None``) or adaptive (paper Eq. 2).

    ``quantile`` may be one order for all groups or one order per group (``per_group`` only).
    ``rule`` is ``per_group`` or ``joint`` (see the module docstring). ``record`` takes one sample
    of per-group distances of an ended subgoal; ``epsilon`` is the threshold now in force.
    """

    def __init__(self, epsilon0: np.ndarray, multiplier: float = 1.0,
                 quantile: float | Sequence[float] | None = None, window: int = 1000,
                 floor: float = 1e-6, rule: str = "per_group") -> None:
        if rule not in SRD_RULES:
            raise ValueError(f"srd_rule: expected one of {SRD_RULES}, got {rule!r}")
        self.rule = rule
        self.fixed = np.maximum(np.asarray(epsilon0, np.float64) * float(multiplier), floor)
        n = len(self.fixed)
        if quantile is None:
            self.q: np.ndarray | None = None
        else:
            q = np.broadcast_to(np.asarray(quantile, np.float64), (n,)).copy()
            if np.any(q <= 0) or np.any(q >= 1):
                raise ValueError(f"quantile: expected orders strictly between 0 and 1, got {quantile}")
            if rule == "joint" and np.any(q != q[0]):
                raise ValueError(f"quantile: srd_rule joint needs one order for all groups, got {quantile}")
            self.q = q
        if window <= 0:
            raise ValueError(f"window: expected a positive integer, got {window}")
        self.window = int(window)
        self.floor = float(floor)
        self.samples = np.zeros((self.window, n), np.float64)
        self.count = 0  # samples ever recorded; the FIFO is full once count >= window
        self._epsilon = self.fixed.copy()

    @property
    def adaptive(self) -> bool:
        return self.q is not None

    @property
    def full(self) -> bool:
        return self.count >= self.window

    def epsilon(self) -> np.ndarray:
        return self._epsilon

    def record(self, distances: np.ndarray) -> None:
        """Push one ended subgoal's per-group distances (FIFO) and update ε."""
        if self.q is None:
            return
        self.samples[self.count % self.window] = distances
        self.count += 1
        if self.full:
            eps = np.array([np.quantile(self.samples[:, j], self.q[j]) for j in range(len(self.q))])
            eps = np.maximum(eps, self.floor)
            if self.rule == "joint" and len(eps) > 1:  # one group: s = 1 exactly (module docstring)
                ratio = np.max(self.samples / eps, axis=1)
                eps = np.maximum(np.quantile(ratio, self.q[0]) * eps, self.floor)
            self._epsilon = eps

    def window_contents(self) -> np.ndarray:
        """The FIFO's samples, oldest first."""
        if not self.full:
            return self.samples[: self.count].copy()
        start = self.count % self.window
        return np.concatenate([self.samples[start:], self.samples[:start]])

    def state_dict(self) -> dict:
        return {"samples": self.samples.copy(), "count": self.count, "epsilon": self._epsilon.copy()}

    def load_state_dict(self, state: dict) -> None:
        self.samples = np.asarray(state["samples"], np.float64).copy()
        self.count = int(state["count"])
        self._epsilon = np.asarray(state["epsilon"], np.float64).copy()
