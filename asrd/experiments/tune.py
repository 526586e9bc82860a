"""Choosing ASRD's quantile order q by successive halving instead of a grid.

Every candidate order × seed is a member of one trainer process. The rungs are fractions
f_1 < … < f_R of the step budget S. Rung r is reached once every member of the candidates still
running has trained R_r = round(f_r · S) env steps (the members keep their own timelines: no
episode is cut at a rung, so a member may be up to one episode past R_r). There the candidates
still running are ranked by their *score*: the mean over their seeds of the mean eval success
over the evaluations with 0.9 · R_r ≤ env step ≤ R_r (the paper's final-success window, ending
at the rung), ties broken by the lower mean distance to the subgoal over the same evaluations.
The better ⌈n/2⌉ candidates go on and the members of the others stop at once
(``Trainer.end_budget``: no more env steps, gradient steps or evaluations); at the last rung
only the best candidate goes on, and it runs to S. It is the chosen q.

A stopped member changes nothing for the others: members share no data and no random stream
(the member-independence property of the trainer), so the survivors end bit-identical to the same
members trained without the others.

Output (``OUT``): ``run/``, one run folder whose members are every candidate × seed (member
``c · n_seeds + j`` is candidate c, seed j; a stopped member's final success is null), and
``tune.md``, ``tune.csv``, ``tune.json``: every candidate's score at every rung, the chosen q,
its final success, and the agent-env-steps used against those of the full grid (every candidate
× seed to S).
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from asrd import config as asrd_config
from asrd import runs as asrd_runs
from asrd.trainer import ProgressHook, Trainer, open_run

RUN = "run"
FILES = ("tune.md", "tune.csv", "tune.json")


def check_quantiles(values: Sequence[float], option: str = "--quantiles") -> tuple[float, ...]:
    """At least two distinct quantile orders, each strictly inside (0, 1)."""
    for v in values:
        asrd_config.validate_quantile(v, option)
    if len(values) < 2 or len(set(values)) != len(values):
        raise asrd_config.ConfigError(f"{option}: expected at least two distinct quantile orders, got {list(values)}")
    return tuple(float(v) for v in values)


def check_rungs(values: Sequence[float], option: str = "--rungs") -> tuple[float, ...]:
    """Fractions of the step budget, strictly increasing inside (0, 1)."""
    ok = len(values) > 0 and all(0 < v < 1 for v in values) and all(a < b for a, b in zip(values, values[1:]))
    if not ok:
        raise asrd_config.ConfigError(f"{option}: expected fractions strictly increasing inside (0, 1), "
                                      f"got {list(values)}")
    return tuple(float(v) for v in values)


@dataclass(frozen=True)
class TunePlan:
    """What to tune: env, algorithm, candidate orders, seeds, rung fractions, steps, overrides and the
    member fields every candidate shares."""

    env: str
    algo: str
    quantiles: tuple[float, ...]
    seeds: tuple[int, ...]
    rungs: tuple[float, ...] = (0.4, 0.7)
    steps: int | None = None
    overrides: dict[str, Any] = field(default_factory=dict)
    member_fields: dict[str, Any] = field(default_factory=dict)  # window, srd_multiplier, goal_tolerance_scale

    def config(self) -> asrd_config.RunConfig:
        overrides = dict(self.overrides)
        if self.steps is not None:
            overrides["steps"] = self.steps
        members = [{**self.member_fields, "seed": s, "quantile": q} for q in self.quantiles for s in self.seeds]
        return asrd_config.resolve(self.env, self.algo, overrides, members)

    def members_of(self, candidate: int) -> list[int]:
        n = len(self.seeds)
        return list(range(candidate * n, (candidate + 1) * n))


Score = tuple[float, float]  # (mean eval success, mean subgoal distance)


def rank_key(score: Score) -> tuple[float, float]:
    """Higher success first, then lower distance; a missing value ranks last."""
    success, distance = score
    return (-success if not math.isnan(success) else math.inf, distance if not math.isnan(distance) else math.inf)


def survivors(candidates: Sequence[int], scores: dict[int, Score], last_rung: bool) -> list[int]:
    """The candidates that go on from a rung: the better half (rounded up), or the best one at the last rung."""
    ranked = sorted(candidates, key=lambda c: (rank_key(scores[c]), c))
    keep = 1 if last_rung else math.ceil(len(ranked) / 2)
    return sorted(ranked[:keep])


def _nanmean(values: list[float]) -> float:
    have = [v for v in values if not math.isnan(v)]
    return sum(have) / len(have) if have else math.nan


def candidate_score(rows: list[dict[str, float]], members: list[int], rung_step: int) -> Score:
    """Mean over the members of their mean eval success (and subgoal distance) in [0.9 R, R]."""
    lo = (1.0 - asrd_runs.FINAL_FRACTION) * rung_step
    return (_nanmean([asrd_runs.window_means(rows, m, lo, rung_step, "eval_success") for m in members]),
            _nanmean([asrd_runs.window_means(rows, m, lo, rung_step, "mean_subgoal_distance") for m in members]))


@dataclass
class RungResult:
    fraction: float
    step: int
    scores: dict[int, Score]
    kept: list[int]


@dataclass
class TuneResult:
    plan: TunePlan
    steps: int
    rungs: list[RungResult]
    chosen: int
    final_success: list[float]  # per seed of the chosen candidate (fraction in [0, 1])
    agent_env_steps: int
    full_grid_agent_env_steps: int

    @property
    def chosen_q(self) -> float:
        return self.plan.quantiles[self.chosen]


class Tuner:
    """Successive halving on one trainer: after every round, stop the candidates a reached rung rejects."""

    def __init__(self, plan: TunePlan, trainer: Trainer) -> None:
        self.plan, self.trainer = plan, trainer
        steps = trainer.cfg.steps
        self.rung_steps = [max(1, round(f * steps)) for f in plan.rungs]
        self.alive = list(range(len(plan.quantiles)))
        self.rungs: list[RungResult] = []

    def _reached(self, step: int) -> bool:
        return all(self.trainer.members[m].total_step >= step for c in self.alive for m in self.plan.members_of(c))

    def apply_rungs(self) -> None:
        """Decide every rung that all running candidates have reached; stop the rejected ones' members."""
        while len(self.rungs) < len(self.rung_steps) and self._reached(self.rung_steps[len(self.rungs)]):
            r = len(self.rungs)
            scores = {c: candidate_score(self.trainer.metrics, self.plan.members_of(c), self.rung_steps[r])
                      for c in self.alive}
            kept = survivors(self.alive, scores, r == len(self.rung_steps) - 1)
            for c in set(self.alive) - set(kept):
                for m in self.plan.members_of(c):
                    self.trainer.end_budget(m)
            self.rungs.append(RungResult(self.plan.rungs[r], self.rung_steps[r], scores, kept))
            self.alive = kept

    def run(self, progress: ProgressHook | None = None) -> None:
        while True:
            self.apply_rungs()
            if not self.trainer.active_members():
                break
            self.trainer.run(progress, stop_after_rounds=1)
        if self.trainer.run_dir is not None and not asrd_runs.is_done(self.trainer.run_dir):
            self.trainer.finish()

    def result(self) -> TuneResult:
        tr = self.trainer
        chosen = self.alive[0]
        return TuneResult(
            plan=self.plan, steps=tr.cfg.steps, rungs=self.rungs, chosen=chosen,
            final_success=[asrd_runs.final_success(tr.metrics, m, tr.cfg.steps) for m in self.plan.members_of(chosen)],
            agent_env_steps=sum(m.total_step for m in tr.members),
            full_grid_agent_env_steps=tr.cfg.steps * tr.cfg.n_members)


def tune(plan: TunePlan, out_dir: Path, progress: ProgressHook | None = None) -> TuneResult:
    """Run (or resume) the successive halving into ``out_dir/run`` and write its tables beside it."""
    trainer = open_run(plan.config(), Path(out_dir) / RUN)
    tuner = Tuner(plan, trainer)
    tuner.run(progress)
    result = tuner.result()
    write_outputs(result, Path(out_dir))
    return result


# ----------------------------------------------------------------------------- outputs

def _pct(x: float) -> str:
    return "—" if math.isnan(x) else f"{100 * x:.1f}"


def markdown(res: TuneResult) -> str:
    plan = res.plan
    head = ["q"] + [f"rung {r.fraction:g} ({r.step:,} steps)" for r in res.rungs]
    lines = [f"# tune-q: {plan.env} {plan.algo}, seeds {', '.join(map(str, plan.seeds))}, {res.steps:,} steps", "",
             "Score at a rung: mean over seeds of the mean eval success (%) over the evaluations in the last 10% "
             "of the steps up to the rung, and the mean distance to the subgoal there (the tie-break). "
             "Stopped: the candidate's members took no more steps.", "",
             "| " + " | ".join(head) + " |", "|" + "|".join(["---"] * len(head)) + "|"]
    for c, q in enumerate(plan.quantiles):
        cells = []
        for r in res.rungs:
            if c not in r.scores:
                cells.append("stopped")
                continue
            s, d = r.scores[c]
            cells.append(f"{_pct(s)} (d {d:.3g})" + ("" if c in r.kept else " → stop"))
        lines.append("| " + " | ".join([f"{q:g}"] + cells) + " |")
    fs = _nanmean(res.final_success)
    lines += ["", f"chosen q = {res.chosen_q:g}; its final success (mean eval success over the last 10% of "
                  f"{res.steps:,} steps) per seed: {', '.join(_pct(v) for v in res.final_success)}, mean {_pct(fs)} %",
              f"compute: {res.agent_env_steps:,} agent-env-steps against {res.full_grid_agent_env_steps:,} for the "
              f"full grid ({len(plan.quantiles)} orders × {len(plan.seeds)} seeds to the end): "
              f"{100 * res.agent_env_steps / res.full_grid_agent_env_steps:.0f} %"]
    return "\n".join(lines) + "\n"


def table_csv(res: TuneResult) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["quantile", "rung", "rung_step", "success", "mean_subgoal_distance", "kept"])
    for r in res.rungs:
        for c, (s, d) in sorted(r.scores.items()):
            w.writerow([res.plan.quantiles[c], r.fraction, r.step, s, d, c in r.kept])
    return buf.getvalue()


def summary(res: TuneResult) -> dict[str, Any]:
    def plain(x: float) -> float | None:
        return None if math.isnan(x) else x

    return {"env": res.plan.env, "algo": res.plan.algo, "quantiles": list(res.plan.quantiles),
            "seeds": list(res.plan.seeds), "steps": res.steps, "rungs": list(res.plan.rungs),
            "chosen_quantile": res.chosen_q, "final_success": [plain(v) for v in res.final_success],
            "agent_env_steps": res.agent_env_steps, "full_grid_agent_env_steps": res.full_grid_agent_env_steps,
            "rung_scores": [{"fraction": r.fraction, "step": r.step, "kept": [res.plan.quantiles[c] for c in r.kept],
                             "scores": {f"{res.plan.quantiles[c]:g}": [plain(s), plain(d)]
                                        for c, (s, d) in sorted(r.scores.items())}} for r in res.rungs]}


def write_outputs(res: TuneResult, out_dir: Path) -> list[Path]:
    texts = (markdown(res), table_csv(res), json.dumps(summary(res), indent=2))
    paths = [out_dir / name for name in FILES]
    for path, text in zip(paths, texts):
        asrd_runs.atomic_write_text(path, text)
    return paths
