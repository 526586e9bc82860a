"""The paper's claims and their tests (``paper/claims.yaml``): which cells to compare and how.

A claim says that one side is larger than the other in the paper's direction, each side a cell of
an artefact's plan (or the seed-matched difference of two cells), on a per-seed metric:

- ``final_success``: mean evaluation success over the last 10 % of training steps (percent);
- ``final_train_success``: mean training-episode success over the same window (percent);
- ``subgoal_distance_mean`` / ``_std`` / ``_p90``: statistics of the l2 distance between the
  achieved state and the subgoal at the end of every high-level action in one training phase;
- ``steps_to_final``: env steps until the member's evaluation success, over a window of
  ``CONVERGED_WINDOW`` evaluations, first reaches ``CONVERGED_SHARE`` of its final success.

A side's per-seed values are one cell's, or combine several cells seed by seed: ``difference``
(a − b), ``range`` (largest − smallest) or ``mean_of``. Each claim names its source: a quoted
sentence of the paper (a *paper claim*, what hypothesis verdicts rest on) or a table whose cells
it compares (a *cell comparison*, shown beside them).

The test is a one-sided exact permutation test over seeds of the difference of means, with a
percentile-bootstrap CI of the difference beside it (both in ``asrd.experiments.results.significance``);
the verdict rules are stated in the claims file itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import yaml

from asrd import runs as asrd_runs
from asrd import yamlio
from asrd.experiments.sweeps import grid
from asrd.experiments.results.aggregate import MemberRef, plan_members
from asrd.experiments.results.significance import difference_ci, permutation_p
from asrd.experiments.results.plots import phase_of, subgoal_distances
from asrd.experiments.sweeps.spec import SpecError, cell_key

METRICS = ("final_success", "final_train_success", "subgoal_distance_mean", "subgoal_distance_std",
           "subgoal_distance_p90", "steps_to_final")
PERCENT_METRICS = ("final_success", "final_train_success")
PHASES = 3
VERDICTS = ("reproduced", "partly", "negligible", "not reproduced", "not run")
SIDE_KINDS = ("difference", "range", "mean_of")  # besides a single cell
SOURCE_KINDS = ("quote", "table")
CONVERGED_WINDOW = 5       # evaluations averaged by steps_to_final
CONVERGED_SHARE = 0.9      # of the member's final success
NOT_CONVERGED_BELOW = 10.0  # final success (%) under which a member counts as never converging


class ClaimsError(SpecError):
    """A bad field of the claims file; the message is one line naming file and field."""


@dataclass(frozen=True)
class Side:
    """One side of a comparison: a cell, or several cells combined seed by seed.

    ``kind`` is ``cell`` (one cell), ``difference`` (a − b), ``range`` (largest − smallest) or
    ``mean_of``; left empty it is ``cell`` for one cell and ``difference`` for two.
    """

    cells: tuple[dict[str, Any], ...]
    kind: str = ""

    def __post_init__(self) -> None:
        if not self.kind:
            object.__setattr__(self, "kind", "cell" if len(self.cells) == 1 else "difference")

    @property
    def is_difference(self) -> bool:
        return self.kind == "difference"

    def with_axes(self, overrides: dict[str, Any]) -> "Side":
        """The same side with ``overrides`` applied to each of its cells (one part of an ``each`` claim)."""
        return Side(tuple({**c, **overrides} for c in self.cells), self.kind)


@dataclass(frozen=True)
class Claim:
    id: str
    hypothesis: str
    text: str
    artefact: str
    budget: str
    metric: str = "final_success"
    phases: tuple[int, ...] = ()
    larger: Side | None = None
    smaller: Side | None = None
    at_least: float | None = None
    at_least_cells: tuple[dict[str, Any], ...] = ()
    source_kind: str = "quote"  # quote: a sentence of the paper (a paper claim); table: a cell comparison
    source: str = ""
    each: tuple[dict[str, Any], ...] = ()

    @property
    def is_paper_claim(self) -> bool:
        return self.source_kind == "quote"


@dataclass(frozen=True)
class Item:
    label: str
    artefact: str
    budget: str


@dataclass(frozen=True)
class Table:
    hypothesis: str
    artefact: str
    budget: str


@dataclass(frozen=True)
class Claims:
    path: Path
    cell_slack: float
    alpha: float
    metric_reading: str
    hypotheses: dict[str, str]
    claims: tuple[Claim, ...]
    items: tuple[Item, ...]
    tables: tuple[Table, ...] = ()
    criteria_text: str = ""
    negligible_points: float = 1.0
    negligible_relative: float = 0.01

    def negligible(self, metric: str, larger_mean: float) -> float:
        """The smallest difference in the paper's direction that is not negligible, for ``metric``."""
        if metric in PERCENT_METRICS:
            return self.negligible_points
        return self.negligible_relative * abs(larger_mean)


def _cell(path: Path, raw: Any, fieldname: str) -> dict[str, Any]:
    if not isinstance(raw, dict) or not raw:
        raise ClaimsError(path, fieldname, "a mapping of grid axes to values", raw)
    return {k: (float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and k != "window" and k != "phase"
                else v) for k, v in raw.items()}


def _side(path: Path, raw: Any, fieldname: str) -> Side:
    kind = next((k for k in SIDE_KINDS if isinstance(raw, dict) and k in raw), None)
    if kind is None:
        return Side((_cell(path, raw, fieldname),))
    cells = raw[kind]
    if kind == "difference" and (not isinstance(cells, list) or len(cells) != 2):
        raise ClaimsError(path, f"{fieldname}.difference", "a list of two cells", cells)
    if not isinstance(cells, list) or len(cells) < 2:
        raise ClaimsError(path, f"{fieldname}.{kind}", "a list of at least two cells", cells)
    return Side(tuple(_cell(path, c, f"{fieldname}.{kind}[{j}]") for j, c in enumerate(cells)), kind)


def _source(path: Path, raw: Any, fieldname: str) -> tuple[str, str]:
    """(kind, text) of a claim's ``source``: ``{quote: "a sentence of the paper"}`` or ``{table: "Table 1"}``."""
    if (not isinstance(raw, dict) or len(raw) != 1 or next(iter(raw)) not in SOURCE_KINDS
            or not isinstance(next(iter(raw.values())), str) or not next(iter(raw.values())).strip()):
        raise ClaimsError(path, fieldname, "{quote: <a sentence of the paper>} or {table: <the table it reads>}", raw)
    kind, text = next(iter(raw.items()))
    return kind, text


def load_claims(path: Path) -> Claims:
    """Read and validate a claims file."""
    path = Path(path)
    try:
        text = path.read_text()
        data = yamlio.load(text)
    except (OSError, yaml.YAMLError) as err:
        raise ClaimsError(path, "file", "a readable YAML file", getattr(err, "problem", None) or type(err).__name__) from None
    if not isinstance(data, dict):
        raise ClaimsError(path, "file", "a mapping", type(data).__name__)
    hypotheses = data.get("hypotheses") or {}
    claims = []
    for i, raw in enumerate(data.get("claims") or []):
        prefix = f"claims[{i}]"
        if not isinstance(raw, dict):
            raise ClaimsError(path, prefix, "a mapping", raw)
        for key in ("id", "hypothesis", "text", "artefact", "budget"):
            if not isinstance(raw.get(key), str):
                raise ClaimsError(path, f"{prefix}.{key}", "a string", raw.get(key))
        if raw["hypothesis"] not in hypotheses:
            raise ClaimsError(path, f"{prefix}.hypothesis", f"one of {', '.join(hypotheses)}", raw["hypothesis"])
        metric = raw.get("metric", "final_success")
        if metric not in METRICS:
            raise ClaimsError(path, f"{prefix}.metric", f"one of {', '.join(METRICS)}", metric)
        phases = tuple(raw.get("phases") or ())
        if any(p not in range(1, PHASES + 1) for p in phases):
            raise ClaimsError(path, f"{prefix}.phases", f"phases among 1..{PHASES}", list(phases))
        source_kind, source = _source(path, raw.get("source"), f"{prefix}.source")
        each_raw = raw.get("each") or []
        if not isinstance(each_raw, list) or (each_raw and phases):
            raise ClaimsError(path, f"{prefix}.each", "a list of axis values (and no phases beside it)", each_raw)
        each = tuple(_cell(path, e, f"{prefix}.each[{j}]") for j, e in enumerate(each_raw))
        common = dict(source_kind=source_kind, source=source, each=each)
        if "at_least" in raw:
            block = raw["at_least"]
            if not isinstance(block, dict) or not isinstance(block.get("value"), (int, float)):
                raise ClaimsError(path, f"{prefix}.at_least", "{value: number, cells: [...]}", block)
            cells = tuple(_cell(path, c, f"{prefix}.at_least.cells[{j}]") for j, c in enumerate(block.get("cells") or []))
            claims.append(Claim(raw["id"], raw["hypothesis"], raw["text"], raw["artefact"], raw["budget"], metric,
                                phases, at_least=float(block["value"]), at_least_cells=cells, **common))
            continue
        for key in ("larger", "smaller"):
            if key not in raw:
                raise ClaimsError(path, f"{prefix}.{key}", "a cell (or at_least)", None)
        claims.append(Claim(raw["id"], raw["hypothesis"], raw["text"], raw["artefact"], raw["budget"], metric, phases,
                            larger=_side(path, raw["larger"], f"{prefix}.larger"),
                            smaller=_side(path, raw["smaller"], f"{prefix}.smaller"), **common))
    items = tuple(Item(str(it["label"]), str(it["artefact"]), str(it["budget"])) for it in data.get("items") or [])
    tables = tuple(Table(str(t["hypothesis"]), str(t["artefact"]), str(t["budget"])) for t in data.get("tables") or [])
    header = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        header.append(line[2:] if line.startswith("# ") else line[1:])
    criteria = "\n".join(header)
    negligible = data.get("negligible") or {}
    if not isinstance(negligible, dict) or not all(
            isinstance(negligible.get(k, 0.0), (int, float)) for k in ("points", "relative")):
        raise ClaimsError(path, "negligible", "{points: number, relative: number}", negligible)
    return Claims(path, float(data.get("cell_slack", 1.0)), float(data.get("alpha", 0.05)),
                  str(data.get("metric_reading", "eval")), dict(hypotheses), tuple(claims), items, tables, criteria,
                  float(negligible.get("points", 1.0)), float(negligible.get("relative", 0.01)))


# ----------------------------------------------------------------------------- per-seed metrics

def final_train_success(ref: MemberRef) -> float:
    """Mean training-episode success over the evaluation rows in the last 10 % of training steps.

    Each row's ``train_success`` covers the training episodes since the previous evaluation (the
    same number in every row), so the mean of rows is the mean over those episodes.
    """
    rows = ref.metrics()
    return asrd_runs.window_means(rows, ref.index, (1 - asrd_runs.FINAL_FRACTION) * ref.steps, math.inf, "train_success")


def distance_statistic(ref: MemberRef, metric: str, phase: int) -> float:
    """Mean, std or 90th percentile of the subgoal distances of one member in training phase ``phase`` (1-based)."""
    steps, dist = subgoal_distances(ref)
    d = dist[phase_of(steps, ref.steps, PHASES) == phase - 1]
    if d.size == 0:
        return math.nan
    if metric == "subgoal_distance_mean":
        return float(d.mean())
    if metric == "subgoal_distance_std":
        return float(d.std())
    return float(np.quantile(d, 0.9))


def steps_to_final(ref: MemberRef) -> float:
    """Env steps at the first evaluation from which the mean evaluation success of it and the next
    ``CONVERGED_WINDOW - 1`` evaluations (fewer at the end) is at least ``CONVERGED_SHARE`` of the
    member's final success; the member's whole training where its final success is below
    ``NOT_CONVERGED_BELOW`` percent or no window reaches it. NaN before its first evaluation."""
    final = 100.0 * ref.final_success()
    if math.isnan(final):
        return math.nan
    if final < NOT_CONVERGED_BELOW:
        return float(ref.steps)
    rows = sorted((r for r in ref.metrics() if r["eval_success"] == r["eval_success"]), key=lambda r: r["env_steps"])
    success = [100.0 * r["eval_success"] for r in rows]
    for i, row in enumerate(rows):
        if np.mean(success[i:i + CONVERGED_WINDOW]) >= CONVERGED_SHARE * final:
            return float(row["env_steps"])
    return float(ref.steps)


def member_metric(ref: MemberRef, metric: str, phase: int | None) -> float:
    if metric == "final_success":
        return 100.0 * ref.final_success()
    if metric == "final_train_success":
        return 100.0 * final_train_success(ref)
    if metric == "steps_to_final":
        return steps_to_final(ref)
    return distance_statistic(ref, metric, phase or PHASES)


# ----------------------------------------------------------------------------- tests

def _matches(cell: dict[str, Any], want: dict[str, Any]) -> bool:
    for axis, value in want.items():
        if axis == "phase":
            continue
        have = cell.get(axis)
        if value is None or have is None:
            if value is not have:
                return False
        elif isinstance(value, float) and isinstance(have, (int, float)):
            if not math.isclose(float(have), value):
                return False
        elif have != value:
            return False
    return True


@dataclass
class CellValues:
    """Per-seed values of one side of a claim."""

    by_seed: dict[int, float] = field(default_factory=dict)
    n_cells: int = 0

    @property
    def values(self) -> np.ndarray:
        return np.array([v for v in self.by_seed.values() if not math.isnan(v)], dtype=float)


def cell_values(plan: grid.Plan, found: dict[str, MemberRef], want: dict[str, Any], metric: str,
                phase: int | None) -> CellValues:
    """Seed -> metric of the finished runs of the plan's unique cell that matches ``want``."""
    keys = {cell_key(plan.spec, r.cell) for r in plan.runs if _matches(r.cell, want)}
    out = CellValues(n_cells=len(keys))
    for r in plan.runs:
        if _matches(r.cell, want) and r.run_id in found:
            out.by_seed[r.seed] = member_metric(found[r.run_id], metric, want.get("phase", phase))
    return out


_COMBINE: dict[str, Callable[[list[float]], float]] = {
    "difference": lambda v: v[0] - v[1],
    "range": lambda v: max(v) - min(v),
    "mean_of": lambda v: float(np.mean(v)),
}


def side_values(plan: grid.Plan, found: dict[str, MemberRef], side: Side, metric: str, phase: int | None) -> np.ndarray:
    """Per-seed values of a side: its cell's, or its cells' combined seed by seed over the seeds all of them have."""
    per_cell = [cell_values(plan, found, c, metric, phase) for c in side.cells]
    if side.kind == "cell":
        return per_cell[0].values
    seeds = sorted(set.intersection(*(set(cv.by_seed) for cv in per_cell)))
    rows = [[cv.by_seed[s] for cv in per_cell] for s in seeds]
    return np.array([_COMBINE[side.kind](row) for row in rows if not any(math.isnan(v) for v in row)], dtype=float)


@dataclass(frozen=True)
class Comparison:
    """One test of a claim (one part: a phase, a setting of ``each``, or the claim itself)."""

    phase: int | None
    larger: tuple[float, ...]
    smaller: tuple[float, ...]
    p: float
    verdict: str
    ci: tuple[float, float] = (math.nan, math.nan)
    label: str = ""  # the part: "phase 2", "srd_multiplier 0.5"; empty for a claim of one part

    @property
    def difference(self) -> float:
        return float(np.mean(self.larger) - np.mean(self.smaller)) if self.larger and self.smaller else math.nan


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: str
    comparisons: tuple[Comparison, ...] = ()
    at_least_means: tuple[float, ...] = ()
    note: str = ""


def compare(larger: np.ndarray, smaller: np.ndarray, alpha: float, phase: int | None = None,
            negligible: float = 0.0, label: str = "") -> Comparison:
    """The test of one part: reproduced, partly, negligible (the paper's sign, below ``negligible``
    and not significant), not reproduced, or not run (no seed on a side)."""
    if len(larger) == 0 or len(smaller) == 0:
        return Comparison(phase, tuple(larger), tuple(smaller), math.nan, "not run", label=label)
    p = permutation_p(larger, smaller)
    diff = float(np.mean(larger) - np.mean(smaller))
    if diff > 0 and p <= alpha:
        verdict = "reproduced"
    elif diff > 0:
        verdict = "partly" if diff >= negligible else "negligible"
    else:
        verdict = "not reproduced"
    return Comparison(phase, tuple(map(float, larger)), tuple(map(float, smaller)), p, verdict,
                      difference_ci(larger, smaller), label)


def combine(verdicts: Sequence[str]) -> str:
    """A claim over parts, or a hypothesis over claims: the rule of the claims file (negligible counts as partly)."""
    have = [v for v in verdicts if v != "not run"]
    if not have:
        return "not run"
    if all(v == "reproduced" for v in have):
        return "reproduced"
    if all(v == "not reproduced" for v in have):
        return "not reproduced"
    return "partly"


def _axis_label(overrides: dict[str, Any]) -> str:
    return ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}" for k, v in overrides.items())


def evaluate(claim: Claim, plan: grid.Plan, found: dict[str, MemberRef], alpha: float,
             negligible: Callable[[str, float], float] = lambda metric, mean: 0.0) -> ClaimResult:
    """The verdict of one claim on the finished runs ``found`` of ``plan``; ``negligible(metric,
    mean of the larger side)`` is the smallest difference that is not negligible."""
    if claim.at_least is not None:
        means = []
        for want in claim.at_least_cells:
            vals = cell_values(plan, found, want, claim.metric, None).values
            means.append(float(vals.mean()) if len(vals) else math.nan)
        if any(math.isnan(m) for m in means):
            return ClaimResult(claim, "not run", at_least_means=tuple(means))
        held = sum(m >= claim.at_least for m in means)
        verdict = "reproduced" if held == len(means) else "not reproduced" if held == 0 else "partly"
        return ClaimResult(claim, verdict, at_least_means=tuple(means))
    assert claim.larger is not None and claim.smaller is not None
    parts: list[tuple[int | None, dict[str, Any], str]] = (
        [(ph, {}, f"phase {ph}") for ph in claim.phases] if claim.phases
        else [(None, o, _axis_label(o)) for o in claim.each] if claim.each else [(None, {}, "")])
    comps = []
    for phase, overrides, label in parts:
        larger = side_values(plan, found, claim.larger.with_axes(overrides), claim.metric, phase)
        smaller = side_values(plan, found, claim.smaller.with_axes(overrides), claim.metric, phase)
        threshold = negligible(claim.metric, float(np.mean(larger))) if len(larger) else 0.0
        comps.append(compare(larger, smaller, alpha, phase, threshold, label))
    verdicts = [c.verdict for c in comps]
    verdict = "not run" if "not run" in verdicts else verdicts[0] if len(verdicts) == 1 else combine(verdicts)
    return ClaimResult(claim, verdict, tuple(comps))


def evaluate_all(claims: Claims, plan_of: Callable[[str, str], grid.Plan],
                 sources: Sequence[Path]) -> list[ClaimResult]:
    """Every claim's verdict; plans come from ``plan_of(artefact, budget)``, runs from ``sources``."""
    cache: dict[tuple[str, str], tuple[grid.Plan, dict[str, MemberRef]]] = {}
    out = []
    for claim in claims.claims:
        key = (claim.artefact, claim.budget)
        if key not in cache:
            plan = plan_of(*key)
            cache[key] = (plan, plan_members(plan, sources))
        plan, found = cache[key]
        out.append(evaluate(claim, plan, found, claims.alpha, claims.negligible))
    return out
