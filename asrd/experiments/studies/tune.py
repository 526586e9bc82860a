"""Choosing ASRD's quantile order q by successive halving instead of a grid.

Every candidate order × seed is a member of one trainer process (or of one of P processes side
by side, ``tune_in_parts``, merged into one run folder at the end). The rungs are fractions
f_1 < … < f_R of the step budget S. Rung r is reached once every member of the candidates still
running has trained R_r = round(f_r · S) env steps. A member that gets there first is held
(``Trainer.hold_at``: no env steps, gradient steps or evaluations) until the others have; its own
timeline is unchanged, and no episode is cut at a rung, so a member may be up to one episode past
R_r. There the candidates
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
× seed to S). With P processes, ``run.parts/part_<p>/`` holds each process's own run folder
(with its checkpoints). A finished tuning's tables are rebuilt from ``run/`` alone (``read_back``): a rung's
score reads only evaluations up to the rung, so deciding the rungs again from the final
``metrics.csv`` gives the decisions taken while it trained.

Confirmation (``--confirm-seeds``): a choice made on a few seeds and part of the budget is a
guess until the chosen q has run to the end on more seeds, best on seeds the tuning did not use
(the choice cannot have favoured them). ``confirm`` trains it there, as its own run folder
``OUT/confirm`` (one member per seed, the tuning's steps, overrides and member fields), and the
tables give its final success beside the tuning's.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Sequence

from asrd import config as asrd_config
from asrd import runs as asrd_runs
from asrd.device import Runtime
from asrd.experiments.sweeps import split_run
from asrd.trainer import ProgressHook, Trainer, open_run, read_run_config

RUN = "run"
CONFIRM = "confirm"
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


def default_out(plan: TunePlan, env: str) -> Path:
    """``runs/tune-q-<env>-<algo>`` for ``plan`` on the resolved ``env``, with ``-tol<scale>`` where its
    goal tolerance is scaled."""
    scale = plan.member_fields.get("goal_tolerance_scale", 1.0)
    return Path("runs") / f"tune-q-{env}-{plan.algo}{'' if scale == 1 else f'-tol{scale:g}'}"


def is_tune_folder(path: Path) -> bool:
    """Whether ``path`` is a tune-q folder: it holds the tuning's run folder, its tables, or the parts
    of a tuning trained in several processes."""
    return (asrd_runs.is_run_folder(path / RUN) or (path / FILES[0]).exists()
            or (split_run.parts_folder(path / RUN) / split_run.SPLIT).exists())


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


@dataclass(frozen=True)
class Confirmation:
    """The chosen q trained to the end on other seeds (``OUT/confirm``)."""

    quantile: float
    seeds: tuple[int, ...]
    final_success: list[float]  # per seed (fraction in [0, 1])
    agent_env_steps: int


@dataclass
class TuneResult:
    plan: TunePlan
    steps: int
    rungs: list[RungResult]
    chosen: int
    final_success: list[float]  # per seed of the chosen candidate (fraction in [0, 1])
    agent_env_steps: int
    full_grid_agent_env_steps: int
    confirmation: Confirmation | None = None
    # a tuning trained before asrd held members at the rungs: bounds on what it would have cost held
    held_agent_env_steps: tuple[int, int] | None = None

    @property
    def chosen_q(self) -> float:
        return self.plan.quantiles[self.chosen]


def rung_steps_of(plan: TunePlan, steps: int) -> list[int]:
    """R_r = round(f_r · S), at least one step."""
    return [max(1, round(f * steps)) for f in plan.rungs]


def decide_rung(plan: TunePlan, rows: list[dict[str, float]], alive: Sequence[int], r: int,
                rung_steps: Sequence[int]) -> RungResult:
    """Rung r: the scores of the candidates still running and the ones that go on."""
    scores = {c: candidate_score(rows, plan.members_of(c), rung_steps[r]) for c in alive}
    return RungResult(plan.rungs[r], rung_steps[r], scores, survivors(alive, scores, r == len(rung_steps) - 1))


class Tuner:
    """Successive halving on one trainer: after every round, stop the candidates a reached rung rejects."""

    def __init__(self, plan: TunePlan, trainer: Trainer) -> None:
        self.plan, self.trainer = plan, trainer
        self.rung_steps = rung_steps_of(plan, trainer.cfg.steps)
        self.alive = list(range(len(plan.quantiles)))
        self.rungs: list[RungResult] = []

    def _reached(self, step: int) -> bool:
        members = (self.trainer.members[m] for c in self.alive for m in self.plan.members_of(c))
        return all(m.total_step >= step for m in members if not m.stop_reason)

    def apply_rungs(self) -> None:
        """Decide every rung that all running candidates have reached; stop the rejected ones' members;
        hold the others at the next rung."""
        while len(self.rungs) < len(self.rung_steps) and self._reached(self.rung_steps[len(self.rungs)]):
            rung = decide_rung(self.plan, self.trainer.metrics, self.alive, len(self.rungs), self.rung_steps)
            for c in set(self.alive) - set(rung.kept):
                for m in self.plan.members_of(c):
                    self.trainer.end_budget(m)
            self.rungs.append(rung)
            self.alive = rung.kept
        self.trainer.hold_at = self.rung_steps[len(self.rungs)] if len(self.rungs) < len(self.rung_steps) else None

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


def tune(plan: TunePlan, out_dir: Path, progress: ProgressHook | None = None,
         confirm_seeds: Sequence[int] | None = None, processes: int = 1,
         runtime: Runtime | None = None) -> TuneResult:
    """Run (or resume) the successive halving into ``out_dir/run``, then (with ``confirm_seeds``) the
    confirmation of its choice into ``out_dir/confirm``, and write the tables beside them. With
    ``processes`` > 1 both train in that many processes side by side (``tune_in_parts``). Every
    trainer trains on ``runtime`` (``asrd.device.Runtime``; None: its folder's recorded one, else the CPU).

    A finished tuning trains nothing: its decisions are read back from its run folder alone
    (``read_back``), so the tables can be rebuilt where the checkpoints have been deleted. A
    finished confirmation is read back likewise, with or without ``confirm_seeds``."""
    out_dir = Path(out_dir)
    run_dir = out_dir / RUN
    if asrd_runs.is_done(run_dir):
        asrd_runs.check_same_config(run_dir, plan.config())
        result = read_back(run_dir, plan)
    elif split_run.in_parts(run_dir, processes):
        tune_in_parts(plan, run_dir, processes, runtime)
        result = read_back(run_dir, plan)
    else:
        tuner = Tuner(plan, open_run(plan.config(), run_dir, runtime=runtime))
        try:
            tuner.run(progress)
        finally:
            tuner.trainer.close()
        result = tuner.result()
    if confirm_seeds is not None:
        result.confirmation = confirm(plan, result.chosen_q, confirm_seeds, out_dir / CONFIRM, progress, processes,
                                      runtime)
    else:
        result.confirmation = read_confirmation(out_dir / CONFIRM, result.chosen_q)
    write_outputs(result, out_dir)
    return result


def tune_in_parts(plan: TunePlan, run_dir: Path, processes: int, runtime: Runtime | None = None) -> None:
    """The successive halving with the members split over ``processes`` processes
    (``split_run.SplitRun``), merged into the run folder ``run_dir`` at the end.

    Each part trains until its members still running are held at the rung, then the rung is
    decided on every part's evaluations, as one trainer of all members decides it: a rung's score
    reads only evaluations up to the rung, and a member's evaluations do not depend on the others.
    Every member, kept or stopped, takes the env steps it takes in one process. Killed, it resumes
    from the parts' checkpoints and decides the rungs again from their evaluations."""
    cfg = plan.config()
    split = split_run.SplitRun(cfg, split_run.parts_folder(run_dir), processes, runtime)
    rung_steps = rung_steps_of(plan, cfg.steps)
    alive, ended = list(range(len(plan.quantiles))), []
    for r in range(len(rung_steps)):
        split.train(ended, rung_steps[r])
        rung = decide_rung(plan, split.metrics(), alive, r, rung_steps)
        ended += [m for c in alive if c not in rung.kept for m in plan.members_of(c)]
        alive = rung.kept
    split.train(ended, None)
    split.merge(run_dir)


def confirm_config(plan: TunePlan, quantile: float, seeds: Sequence[int]) -> asrd_config.RunConfig:
    """The tuning's configuration with one member per seed, all at ``quantile``."""
    return replace(plan, quantiles=(quantile,), seeds=tuple(seeds)).config()


def confirm(plan: TunePlan, quantile: float, seeds: Sequence[int], run_dir: Path,
            progress: ProgressHook | None = None, processes: int = 1, runtime: Runtime | None = None) -> Confirmation:
    """Train (or resume, or read back) the chosen q on ``seeds`` to the end in ``run_dir``, on ``runtime``."""
    cfg = confirm_config(plan, quantile, seeds)
    if asrd_runs.is_done(run_dir):
        if read_run_config(run_dir) != cfg:
            raise asrd_config.ConfigError(f"--confirm-seeds: {run_dir} holds a confirmation of another q, seeds or "
                                          "configuration; use a new --out")
    else:
        split_run.train_run(cfg, run_dir, processes, progress, runtime)
    found = read_confirmation(run_dir, quantile)
    assert found is not None  # the run above ended with DONE
    return found


def read_confirmation(run_dir: Path, quantile: float) -> Confirmation | None:
    """The finished confirmation in ``run_dir`` (None where there is none yet); it must be of ``quantile``."""
    if not asrd_runs.is_done(run_dir):
        return None
    cfg = read_run_config(run_dir)
    if any(m.quantile != quantile for m in cfg.members):
        raise asrd_runs.RunFolderError(run_dir / "config.yaml", f"members: expected the chosen q {quantile:g} in "
                                       f"every member, got {sorted({str(m.quantile) for m in cfg.members})}")
    summary = asrd_runs.read_summary(run_dir)
    return Confirmation(quantile, tuple(m.seed for m in cfg.members),
                        [math.nan if v is None else float(v) for v in summary["final_success"]],
                        sum(_env_steps(run_dir, summary, cfg.n_members)))


def _env_steps(run_dir: Path, summary: dict[str, Any], n_members: int) -> list[int]:
    """``summary.json``'s env steps per member, checked."""
    env_steps = summary.get("env_steps")
    if not (isinstance(env_steps, list) and len(env_steps) == n_members and all(isinstance(v, int) for v in env_steps)):
        raise asrd_runs.RunFolderError(Path(run_dir) / "summary.json", f"env_steps: expected a whole number per "
                                       f"member, got {asrd_runs.shown(env_steps)}")
    return env_steps


def read_back(run_dir: Path, plan: TunePlan) -> TuneResult:
    """The result of a finished tuning from its ``metrics.csv`` and ``summary.json``.

    The rungs are decided again from the recorded evaluations, which gives the decisions taken
    while it trained (a rung's score reads only evaluations up to the rung). Checked against the
    steps each member took: a candidate kept at a rung trained on through the next segment, so each
    of its members (except one stopped by a failure) took at least the next rung's steps, or all of
    them for the chosen q. A rejected candidate's members may have run far past the rung, even to the
    end: before members were held at a rung, a tuning trained every member until the slowest one
    still training reached it, and such folders read back too."""
    run_dir = Path(run_dir)
    cfg = read_run_config(run_dir)
    expected = [(q, s) for q in plan.quantiles for s in plan.seeds]
    if [(m.quantile, m.seed) for m in cfg.members] != expected:
        raise asrd_runs.RunFolderError(run_dir / "config.yaml", "members: expected the candidates × seeds "
                                       f"{[f'q {q:g} seed {s}' for q, s in expected]} in this order")
    rows = asrd_runs.read_metrics(run_dir)
    summary = asrd_runs.read_summary(run_dir)
    env_steps = _env_steps(run_dir, summary, cfg.n_members)
    rung_steps, alive, rungs = rung_steps_of(plan, cfg.steps), list(range(len(plan.quantiles))), []
    for r in range(len(rung_steps)):
        rungs.append(decide_rung(plan, rows, alive, r, rung_steps))
        alive = rungs[-1].kept
    chosen = alive[0]
    failed = [isinstance(s, dict) and s.get("status") == "stopped" for s in summary.get("member_status") or []]
    for r, rung in enumerate(rungs):
        target = rung_steps[r + 1] if r + 1 < len(rung_steps) else cfg.steps
        for m in (m for c in rung.kept for m in plan.members_of(c)):
            if env_steps[m] < target and not (m < len(failed) and failed[m]):
                raise asrd_runs.RunFolderError(run_dir / "summary.json", f"env_steps: member {m} took "
                                               f"{env_steps[m]:,}, but the evaluations in metrics.csv keep its q "
                                               f"{cfg.members[m].quantile:g} at the rung at {rung.step:,} steps, so it "
                                               f"should have taken at least {target:,}")
    finals = summary["final_success"]
    held = held_steps(plan, rows, rungs, env_steps)
    return TuneResult(plan=plan, steps=cfg.steps, rungs=rungs, chosen=chosen,
                      final_success=[math.nan if finals[m] is None else float(finals[m]) for m in plan.members_of(chosen)],
                      agent_env_steps=sum(env_steps), full_grid_agent_env_steps=cfg.steps * cfg.n_members,
                      held_agent_env_steps=held if sum(env_steps) > held[1] else None)


def held_steps(plan: TunePlan, rows: list[dict[str, float]], rungs: Sequence[RungResult],
               env_steps: Sequence[int]) -> tuple[int, int]:
    """Bounds on the agent-env-steps of a tuning whose stopped members are held at their rungs: at
    least each at its rung's steps; at most each at its first evaluation at or past the rung (a held
    member stops at the end of the episode that reaches the rung, and evaluations fall at episode
    ends, so none comes earlier), or where it stopped if it has none there."""
    low, high = list(env_steps), list(env_steps)
    for rung in rungs:
        for c in set(rung.scores) - set(rung.kept):
            for m in plan.members_of(c):
                past = [int(r["env_steps"]) for r in rows if r["member"] == m and r["env_steps"] >= rung.step]
                low[m] = min(rung.step, env_steps[m])
                high[m] = min(past + [env_steps[m]])
    return sum(low), sum(high)


def load_result(out_dir: Path) -> TuneResult:
    """The result of the finished tuning in ``out_dir``, read back from its run folder; the candidate
    orders, seeds and rungs come from its ``tune.json``, everything measured from ``run/``."""
    out_dir = Path(out_dir)
    info = asrd_runs.read_json(out_dir / FILES[2])
    try:
        quantiles, seeds = tuple(float(q) for q in info["quantiles"]), tuple(int(x) for x in info["seeds"])
        rungs = check_rungs([float(f) for f in info["rungs"]], "rungs")
    except (KeyError, TypeError, ValueError, asrd_config.ConfigError) as err:
        raise asrd_runs.RunFolderError(out_dir / FILES[2], f"expected quantiles, seeds and rungs: {err}") from None
    run_dir = out_dir / RUN
    if not asrd_runs.is_done(run_dir):
        raise asrd_runs.RunFolderError(run_dir, "unfinished: the tuning has not ended (no DONE)")
    cfg = read_run_config(run_dir)
    first = cfg.members[0]
    plan = TunePlan(cfg.env, cfg.algo, quantiles, seeds, rungs, cfg.steps,
                    member_fields={"window": first.window, "srd_multiplier": first.srd_multiplier,
                                   "goal_tolerance_scale": first.goal_tolerance_scale})
    result = read_back(run_dir, plan)
    result.confirmation = read_confirmation(out_dir / CONFIRM, result.chosen_q)
    return result


# ----------------------------------------------------------------------------- outputs

def _pct(x: float) -> str:
    return "—" if math.isnan(x) else f"{100 * x:.1f}"


def markdown(res: TuneResult) -> str:
    plan = res.plan
    head = ["q"] + [f"rung {r.fraction:g} ({r.step:,} steps)" for r in res.rungs]
    fields = {"srd_multiplier": 1.0, "window": 1000, "goal_tolerance_scale": 1.0, **plan.member_fields}
    setting = (f"SRD multiplier {fields['srd_multiplier']:g}, window {fields['window']}, "
               f"goal tolerance × {fields['goal_tolerance_scale']:g}")
    lines = [f"# tune-q: {plan.env} {plan.algo}, seeds {', '.join(map(str, plan.seeds))}, {res.steps:,} steps", "",
             setting + ".", "",
             "Score at a rung: mean over seeds of the mean eval success (%) over the evaluations in the last 10% "
             "of the steps up to the rung, and the mean distance to the subgoal there (the tie-break). "
             "Stopped: the candidate's members train no further. A member that reaches a rung before the others waits "
             "there (at most one episode past it) until they have; tunings trained before asrd held members at the "
             "rungs let it train on meanwhile, possibly to the end. The compute counts the steps each member took "
             "(for such a tuning, also what holding them would have cost).", "",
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
    if res.held_agent_env_steps is not None:
        low, high = res.held_agent_env_steps
        full = res.full_grid_agent_env_steps
        lines.append(f"held at their rungs (trained before asrd held members there), the stopped members would have "
                     f"taken {low:,}-{high:,} agent-env-steps in all ({100 * low / full:.1f}-{100 * high / full:.1f} %; "
                     f"at least each at its rung, at most each at its first evaluation past it)")
    conf = res.confirmation
    if conf is not None:
        lines.append(f"confirmation (`{CONFIRM}/`): q = {conf.quantile:g} trained to the end on seeds "
                     f"{', '.join(map(str, conf.seeds))}; final success per seed: "
                     f"{', '.join(_pct(v) for v in conf.final_success)}, mean {_pct(_nanmean(conf.final_success))} % "
                     f"({conf.agent_env_steps:,} more agent-env-steps)")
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
            "held_agent_env_steps": None if res.held_agent_env_steps is None else list(res.held_agent_env_steps),
            "rung_scores": [{"fraction": r.fraction, "step": r.step, "kept": [res.plan.quantiles[c] for c in r.kept],
                             "scores": {f"{res.plan.quantiles[c]:g}": [plain(s), plain(d)]
                                        for c, (s, d) in sorted(r.scores.items())}} for r in res.rungs],
            "confirmation": None if res.confirmation is None else {
                "quantile": res.confirmation.quantile, "seeds": list(res.confirmation.seeds),
                "final_success": [plain(v) for v in res.confirmation.final_success],
                "agent_env_steps": res.confirmation.agent_env_steps}}


def write_outputs(res: TuneResult, out_dir: Path) -> list[Path]:
    texts = (markdown(res), table_csv(res), json.dumps(summary(res), indent=2))
    paths = [out_dir / name for name in FILES]
    for path, text in zip(paths, texts):
        asrd_runs.atomic_write_text(path, text)
    return paths
