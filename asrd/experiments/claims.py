"""The paper's claims and their tests (``paper/claims.yaml``): which cells to compare and how.

A claim says that one side is larger than the other in the paper's direction, each side a cell of
an artefact's plan (or the seed-matched difference of two cells), on a per-seed metric:

- ``final_success``: mean evaluation success over the last 10 % of training steps (percent);
- ``final_train_success``: mean training-episode success over the same window (percent);
- ``subgoal_distance_mean`` / ``_std`` / ``_p90``: statistics of the l2 distance between the
  achieved state and the subgoal at the end of every high-level action in one training phase.

The test is a one-sided exact permutation test over seeds of the difference of means
(``scipy.stats.permutation_test``); the verdict rules are stated in the claims file itself.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import yaml
from scipy import stats

from asrd import runs as asrd_runs
from asrd import yamlio
from asrd.experiments import grid
from asrd.experiments.aggregate import MemberRef, plan_members
from asrd.experiments.plots import phase_of, subgoal_distances
from asrd.experiments.spec import SpecError, cell_key

METRICS = ("final_success", "final_train_success", "subgoal_distance_mean", "subgoal_distance_std",
           "subgoal_distance_p90")
PHASES = 3
VERDICTS = ("reproduced", "partly", "not reproduced", "not run")


class ClaimsError(SpecError):
    """A bad field of the claims file; the message is one line naming file and field."""


@dataclass(frozen=True)
class Side:
    """One side of a comparison: a cell, or the seed-matched difference of two cells (a − b)."""

    cells: tuple[dict[str, Any], ...]

    @property
    def is_difference(self) -> bool:
        return len(self.cells) == 2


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


def _cell(path: Path, raw: Any, fieldname: str) -> dict[str, Any]:
    if not isinstance(raw, dict) or not raw:
        raise ClaimsError(path, fieldname, "a mapping of grid axes to values", raw)
    return {k: (float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and k != "window" and k != "phase"
                else v) for k, v in raw.items()}


def _side(path: Path, raw: Any, fieldname: str) -> Side:
    if isinstance(raw, dict) and "difference" in raw:
        pair = raw["difference"]
        if not isinstance(pair, list) or len(pair) != 2:
            raise ClaimsError(path, f"{fieldname}.difference", "a list of two cells", pair)
        return Side((_cell(path, pair[0], f"{fieldname}.difference[0]"), _cell(path, pair[1], f"{fieldname}.difference[1]")))
    return Side((_cell(path, raw, fieldname),))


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
        if "at_least" in raw:
            block = raw["at_least"]
            if not isinstance(block, dict) or not isinstance(block.get("value"), (int, float)):
                raise ClaimsError(path, f"{prefix}.at_least", "{value: number, cells: [...]}", block)
            cells = tuple(_cell(path, c, f"{prefix}.at_least.cells[{j}]") for j, c in enumerate(block.get("cells") or []))
            claims.append(Claim(raw["id"], raw["hypothesis"], raw["text"], raw["artefact"], raw["budget"], metric,
                                phases, at_least=float(block["value"]), at_least_cells=cells))
            continue
        for key in ("larger", "smaller"):
            if key not in raw:
                raise ClaimsError(path, f"{prefix}.{key}", "a cell (or at_least)", None)
        claims.append(Claim(raw["id"], raw["hypothesis"], raw["text"], raw["artefact"], raw["budget"], metric, phases,
                            larger=_side(path, raw["larger"], f"{prefix}.larger"),
                            smaller=_side(path, raw["smaller"], f"{prefix}.smaller")))
    items = tuple(Item(str(it["label"]), str(it["artefact"]), str(it["budget"])) for it in data.get("items") or [])
    tables = tuple(Table(str(t["hypothesis"]), str(t["artefact"]), str(t["budget"])) for t in data.get("tables") or [])
    header = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        header.append(line[2:] if line.startswith("# ") else line[1:])
    criteria = "\n".join(header)
    return Claims(path, float(data.get("cell_slack", 1.0)), float(data.get("alpha", 0.05)),
                  str(data.get("metric_reading", "eval")), dict(hypotheses), tuple(claims), items, tables, criteria)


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


def member_metric(ref: MemberRef, metric: str, phase: int | None) -> float:
    if metric == "final_success":
        return 100.0 * ref.final_success()
    if metric == "final_train_success":
        return 100.0 * final_train_success(ref)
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


def side_values(plan: grid.Plan, found: dict[str, MemberRef], side: Side, metric: str, phase: int | None) -> np.ndarray:
    first = cell_values(plan, found, side.cells[0], metric, phase)
    if not side.is_difference:
        return first.values
    second = cell_values(plan, found, side.cells[1], metric, phase)
    seeds = sorted(set(first.by_seed) & set(second.by_seed))
    return np.array([first.by_seed[s] - second.by_seed[s] for s in seeds
                     if not (math.isnan(first.by_seed[s]) or math.isnan(second.by_seed[s]))], dtype=float)


def permutation_p(larger: np.ndarray, smaller: np.ndarray) -> float:
    """One-sided p-value that mean(larger) > mean(smaller), exact over all splits of the seeds.

    scipy's test takes two or more seeds a side. With one seed on a side there are only as many splits
    as seeds in all, and ``_enumerated_p`` counts them, with scipy's tolerance for ties.
    """
    if len(larger) < 1 or len(smaller) < 1:
        return math.nan
    if np.ptp(np.concatenate([larger, smaller])) == 0:
        return 1.0
    if min(len(larger), len(smaller)) < 2:
        return _enumerated_p(np.asarray(larger, dtype=float), np.asarray(smaller, dtype=float))
    res = stats.permutation_test((larger, smaller), lambda x, y, axis: np.mean(x, axis=axis) - np.mean(y, axis=axis),
                                 permutation_type="independent", alternative="greater", n_resamples=np.inf,
                                 vectorized=True)
    return float(res.pvalue)


def _enumerated_p(larger: np.ndarray, smaller: np.ndarray) -> float:
    """Share of the splits of the pooled seeds whose mean difference is at least the observed one."""
    pooled = np.concatenate([larger, smaller])
    observed = larger.mean() - smaller.mean()
    tie = abs(np.finfo(float).eps * 100 * observed)
    splits = list(itertools.combinations(range(len(pooled)), len(larger)))
    at_least = 0
    for chosen in splits:
        mask = np.zeros(len(pooled), dtype=bool)
        mask[list(chosen)] = True
        at_least += pooled[mask].mean() - pooled[~mask].mean() >= observed - tie
    return at_least / len(splits)


@dataclass(frozen=True)
class Comparison:
    """One test of a claim (one phase, or the claim itself)."""

    phase: int | None
    larger: tuple[float, ...]
    smaller: tuple[float, ...]
    p: float
    verdict: str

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


def compare(larger: np.ndarray, smaller: np.ndarray, alpha: float, phase: int | None = None) -> Comparison:
    if len(larger) == 0 or len(smaller) == 0:
        return Comparison(phase, tuple(larger), tuple(smaller), math.nan, "not run")
    p = permutation_p(larger, smaller)
    diff = float(np.mean(larger) - np.mean(smaller))
    verdict = "reproduced" if p <= alpha and diff > 0 else "partly" if diff > 0 else "not reproduced"
    return Comparison(phase, tuple(map(float, larger)), tuple(map(float, smaller)), p, verdict)


def combine(verdicts: Sequence[str]) -> str:
    """A claim over phases, or a hypothesis over claims: the rule of the claims file."""
    have = [v for v in verdicts if v != "not run"]
    if not have:
        return "not run"
    if all(v == "reproduced" for v in have):
        return "reproduced"
    if all(v == "not reproduced" for v in have):
        return "not reproduced"
    return "partly"


def evaluate(claim: Claim, plan: grid.Plan, found: dict[str, MemberRef], alpha: float) -> ClaimResult:
    """The verdict of one claim on the finished runs ``found`` of ``plan``."""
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
    phases: Sequence[int | None] = claim.phases or (None,)
    comps = tuple(compare(side_values(plan, found, claim.larger, claim.metric, ph),
                          side_values(plan, found, claim.smaller, claim.metric, ph), alpha, ph) for ph in phases)
    verdicts = [c.verdict for c in comps]
    return ClaimResult(claim, "not run" if "not run" in verdicts else combine(verdicts), comps)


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
        out.append(evaluate(claim, plan, found, claims.alpha))
    return out
