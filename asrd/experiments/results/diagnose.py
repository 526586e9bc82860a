"""Training phase by training phase: what a member's two levels did, to find why a cell differs.

A cell whose final success differs from the paper's is read phase by phase (equal spans of env
steps): how often the deterministic policy succeeded in evaluation and the stochastic one in
training, how often the lower level reached its subgoal, how long a subgoal lasted, how many
subgoals an evaluation episode used, what a failed evaluation episode returned (in the four
built-in envs, −1 per step until success: minus its length), and the lower level's threshold ε
per goal dimension, with the share of ended high-level actions that were within it in each
dimension (a subgoal is reached only when it is within ε in every dimension at once). All of
it comes from a run folder's ``metrics.csv`` (one row per evaluation) and its subgoal record (one
row per ended high-level action of a training episode). Where the run has ``learner.csv``, a second
table gives each level's learner per phase: gradient steps, α, mean Q(s, a), the mean target, the
RMS TD error and the mean log π(ã|s), each the mean over the phase's gradient steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from asrd import runs as asrd_runs
from asrd.experiments.results.aggregate import MemberRef
from asrd.experiments.results.plots import phase_of

PHASES = 5
FINAL_FRACTIONS = (0.05, 0.1, 0.2, 0.3)


@dataclass(frozen=True)
class PhaseStats:
    """One training phase of one member (or the mean over the members of a cell). Rates in %."""

    lo: float                    # first env step of the phase
    hi: float                    # end of the phase (env steps)
    evaluations: int             # evaluation rows in the phase
    eval_success: float          # mean eval success of those rows
    train_success: float         # mean training-episode success over those rows
    subgoals_reached: float      # ended high-level actions whose subgoal the lower level reached
    steps_per_subgoal: float     # env steps of the phase per ended high-level action
    subgoals_per_eval_episode: float
    failed_eval_return: float    # mean return of the evaluations that failed in every episode
    epsilon: tuple[float, ...]   # mean ε per goal dimension at the ended high-level actions
    within_epsilon: tuple[float, ...]  # per goal dimension, ended high-level actions within its ε (where each
                                       # ε group is one dimension; else empty)
    distance: float              # mean l2 distance achieved − subgoal at the ended high-level actions


def _mean(values: Sequence[float] | np.ndarray) -> float:
    arr = np.asarray([v for v in values if not math.isnan(v)], dtype=float)
    return float(arr.mean()) if arr.size else math.nan


def member_phases(ref: MemberRef, phases: int = PHASES) -> list[PhaseStats]:
    """``phases`` equal spans of the member's training steps, each summarised as a ``PhaseStats``."""
    rows = ref.metrics()
    row_steps = np.array([r["env_steps"] for r in rows], dtype=float)
    row_phase = phase_of(row_steps, ref.steps, phases)
    sub = ref.subgoals()
    sub_steps = np.asarray(sub["env_step"], dtype=float)
    sub_phase = phase_of(sub_steps, ref.steps, phases)
    delta, eps = (np.asarray(sub[key], dtype=float) for key in ("delta", "epsilon"))
    if len(sub_steps) == 0:
        delta = eps = np.zeros((0, 0))
    reached = np.asarray(sub["achieved"], dtype=float)
    within = np.abs(delta) < eps if delta.shape[1:] == eps.shape[1:] else np.zeros((len(sub_steps), 0), bool)
    out = []
    for k in range(phases):
        in_rows = [r for r, p in zip(rows, row_phase) if p == k]
        mask = sub_phase == k
        n_sub = int(mask.sum())
        lo, hi = k * ref.steps / phases, (k + 1) * ref.steps / phases
        out.append(PhaseStats(
            lo=lo, hi=hi, evaluations=len(in_rows),
            eval_success=100.0 * _mean([r["eval_success"] for r in in_rows]),
            train_success=100.0 * _mean([r["train_success"] for r in in_rows]),
            subgoals_reached=100.0 * float(reached[mask].mean()) if n_sub else math.nan,
            steps_per_subgoal=(hi - lo) / n_sub if n_sub else math.nan,
            subgoals_per_eval_episode=_mean([r["n_subgoals"] for r in in_rows]),
            failed_eval_return=_mean([r["eval_return"] for r in in_rows if r["eval_success"] == 0.0]),
            epsilon=tuple(float(e) for e in eps[mask].mean(axis=0)) if n_sub else (),
            within_epsilon=tuple(100.0 * float(w) for w in within[mask].mean(axis=0)) if n_sub else (),
            distance=float(np.linalg.norm(delta[mask], axis=1).mean()) if n_sub else math.nan,
        ))
    return out


@dataclass(frozen=True)
class LearnerPhase:
    """One level of one member in one training phase: means over the phase's gradient steps."""

    lo: float
    hi: float
    level: str
    grad_steps: int
    alpha: float
    q: float
    target: float
    td_rms: float      # root of the mean squared TD error over the phase's gradient steps
    log_prob: float


LEARNER_MEANS = ("alpha", "q", "target", "log_prob")


def learner_phases(ref: MemberRef, phases: int = PHASES) -> list[LearnerPhase]:
    """Per phase and level (top first), the member's ``learner.csv`` rows weighted by their gradient
    steps; empty for a run without ``learner.csv``. A row belongs to the phase of its evaluation's env step."""
    recorded = ref.learner()
    if not recorded:
        return []
    rows = [r for r in recorded if r["grad_steps"] > 0]
    phase = phase_of(np.array([r["env_steps"] for r in rows], dtype=float), ref.steps, phases)
    out = []
    for k in range(phases):
        lo, hi = k * ref.steps / phases, (k + 1) * ref.steps / phases
        for level in ("top", "low"):
            mine = [r for r, p in zip(rows, phase) if p == k and r["level"] == level]
            n = sum(r["grad_steps"] for r in mine)
            mean = {key: sum(r[key] * r["grad_steps"] for r in mine) / n if n else math.nan for key in LEARNER_MEANS}
            td = math.sqrt(sum(r["td_rms"] ** 2 * r["grad_steps"] for r in mine) / n) if n else math.nan
            out.append(LearnerPhase(lo=lo, hi=hi, level=level, grad_steps=n, td_rms=td, **mean))
    return out


def cell_learner_phases(members: Sequence[MemberRef], phases: int = PHASES) -> list[LearnerPhase]:
    """Per phase and level, the mean over the members with ``learner.csv`` (empty if none has it):
    gradient steps summed, the other values the members' unweighted mean."""
    per_member = [lp for lp in (learner_phases(m, phases) for m in members) if lp]
    out = []
    for rows in zip(*per_member):
        out.append(LearnerPhase(lo=rows[0].lo, hi=rows[0].hi, level=rows[0].level,
                                grad_steps=sum(r.grad_steps for r in rows),
                                td_rms=_mean([r.td_rms for r in rows]),
                                **{key: _mean([getattr(r, key) for r in rows]) for key in LEARNER_MEANS}))
    return out


LEARNER_TABLE_HEADER = [
    "| env steps | level | gradient steps | α | mean Q(s, a) | mean target | RMS TD error | mean log π(ã\\|s) |",
    "|---|---|---|---|---|---|---|---|"]


def learner_table(stats: Sequence[LearnerPhase]) -> list[str]:
    """Markdown rows of ``LEARNER_TABLE_HEADER``."""
    return [f"| {_steps(p.lo)}–{_steps(p.hi)} | {p.level} | {p.grad_steps:,} | {_f(p.alpha, 3)} | {_f(p.q, 2)} | "
            f"{_f(p.target, 2)} | {_f(p.td_rms, 2)} | {_f(p.log_prob, 2)} |" for p in stats]


def cell_phases(members: Sequence[MemberRef], phases: int = PHASES) -> list[PhaseStats]:
    """The mean over members of each phase's statistics (members of one cell share their step count)."""
    per_member = [member_phases(m, phases) for m in members]
    out = []
    for k in range(phases):
        ps = [pm[k] for pm in per_member]
        dims = max((len(p.epsilon) for p in ps), default=0)
        eps = tuple(_mean([p.epsilon[d] for p in ps if len(p.epsilon) == dims]) for d in range(dims))
        w_dims = max((len(p.within_epsilon) for p in ps), default=0)
        within = tuple(_mean([p.within_epsilon[d] for p in ps if len(p.within_epsilon) == w_dims])
                       for d in range(w_dims))
        out.append(PhaseStats(
            lo=ps[0].lo, hi=ps[0].hi, evaluations=int(sum(p.evaluations for p in ps)),
            eval_success=_mean([p.eval_success for p in ps]), train_success=_mean([p.train_success for p in ps]),
            subgoals_reached=_mean([p.subgoals_reached for p in ps]),
            steps_per_subgoal=_mean([p.steps_per_subgoal for p in ps]),
            subgoals_per_eval_episode=_mean([p.subgoals_per_eval_episode for p in ps]),
            failed_eval_return=_mean([p.failed_eval_return for p in ps]),
            epsilon=eps, within_epsilon=within, distance=_mean([p.distance for p in ps])))
    return out


def final_success_over(ref: MemberRef, fraction: float) -> float:
    """Mean eval success (%) over the evaluations in the last ``fraction`` of the member's steps."""
    return 100.0 * asrd_runs.final_success(ref.metrics(), ref.index, ref.steps, fraction)


def all_or_nothing(members: Sequence[MemberRef]) -> bool:
    """Whether every evaluation of these members succeeded in all of its episodes or in none.

    True for an env without randomness (Drawbridge): its deterministic policies play the same
    episode n times, so a seed's final success has the granularity of its evaluations, not of
    its episodes.
    """
    values = [r["eval_success"] for m in members for r in m.metrics() if not math.isnan(r["eval_success"])]
    return bool(values) and all(v in (0.0, 1.0) for v in values)


def _f(x: float, digits: int = 1) -> str:
    return "—" if math.isnan(x) else f"{x:.{digits}f}"


def _steps(x: float) -> str:
    return f"{x / 1000:,.0f}k" if x >= 10_000 else f"{x:,.0f}"


def within_text(p: PhaseStats) -> str:
    """The within-ε shares of one phase, one per goal dimension (— where ε groups span dimensions)."""
    return ", ".join(f"{w:.1f}" for w in p.within_epsilon) or "—"


def phase_table(stats: Sequence[PhaseStats]) -> list[str]:
    """Markdown rows of ``phase_table_header`` for the phases of one member or cell."""
    lines = []
    for p in stats:
        eps = ", ".join(f"{e:.3f}" for e in p.epsilon) or "—"
        lines.append(f"| {_steps(p.lo)}–{_steps(p.hi)} | {_f(p.eval_success)} ({p.evaluations}) | "
                     f"{_f(p.train_success)} | {_f(p.subgoals_reached)} | {within_text(p)} | "
                     f"{_f(p.steps_per_subgoal)} | {_f(p.subgoals_per_eval_episode, 2)} | {_f(p.failed_eval_return)} | "
                     f"{eps} | {_f(p.distance, 3)} |")
    return lines


PHASE_TABLE_HEADER = [
    "| env steps | eval success % (evaluations) | training-episode success % | subgoals reached % | "
    "within ε per goal dim % | env steps per subgoal | subgoals per eval episode | return of failed evaluations | "
    "ε per goal dim | distance to subgoal |",
    "|---|---|---|---|---|---|---|---|---|---|"]
