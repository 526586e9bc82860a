"""REPORT.md's section "Why ASRD helps in the paper and not here": readings of the paper (and one
choice where the original code departs from the HAC paper), each trained on the cells where our ASRD
falls short (``paper/asrd_gap.yaml``) and judged by the criteria of ``paper/asrd_gap_criteria.yaml``,
each hypothesis's committed before any of its runs.

The criteria file names *gaps* and *hypotheses*. A gap is a cell of ours (``ours``) that disagrees
with the paper, either with a cell it should beat (``baseline``: fixed SRD) or with the paper's own
mean ± std (``paper``). A hypothesis is a budget of ``asrd_gap.yaml`` (a reading of the paper made
into a configuration) and the cells (``variants``) it trains for each gap. The rules, as the file
states them:

- G1 is explained when a variant's final success exceeds the baseline cell's with p ≤ alpha;
- G2 is explained when a variant's mean lies within the paper's mean ± 1 std, or it exceeds our
  own cell (``ours``, seeds of the variant's plan) with p ≤ alpha;
- a hypothesis explains a gap when one of its variants does.

p is the one-sided exact permutation test over seeds (``results.significance``); a variant is
judged only with every planned seed finished. Beside the verdicts, not judged: per cell, how the
lower level ended its subgoals in the last training phase (reached in every dimension at once, and
within ε per dimension), the ε it ended with, and how many seeds collapsed (an evaluation at
``COLLAPSE_PEAK`` or more, and a final success at ``COLLAPSE_FINAL`` or less); and, for each
hypothesis with finished runs, a figure (``FIGURE``) of eval success against env steps with one
panel per gap: its variants beside the cells they are set against, the paper's final success dashed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import yaml

from asrd.experiments.report import claims as claims_mod
from asrd.experiments.results import diagnose, plots
from asrd.experiments.results.aggregate import MemberRef, plan_members, summarise
from asrd.experiments.results.significance import permutation_p
from asrd.experiments.results.tables import show
from asrd.experiments.sweeps import grid
from asrd.experiments.sweeps.spec import Reported, SpecError, cell_key

ARTEFACT = "asrd_gap"
CRITERIA = "asrd_gap_criteria.yaml"  # beside the specs, in paper/
TITLE = "Why ASRD helps in the paper and not here"
COLLAPSE_PEAK, COLLAPSE_FINAL = 50.0, 10.0  # percent
FIGURE = "report/asrd_gap-{}.png"  # per hypothesis, beside REPORT.md, drawn by ``asrd report``
VERDICTS = ("explains", "does not explain", "not judged yet")


class GapCriteriaError(SpecError):
    """The criteria file is malformed; the message names the file and the field."""


@dataclass(frozen=True)
class CellRef:
    """A cell of a committed artefact's plan under one budget."""

    artefact: str
    budget: str
    cell: dict[str, Any]


@dataclass(frozen=True)
class Gap:
    name: str
    text: str
    ours: CellRef
    explained_when: str
    baseline: CellRef | None = None           # a cell the variant must beat (G1)
    paper: tuple[float, float] | None = None  # the paper's mean and std the variant must land within (G2)


@dataclass(frozen=True)
class Test:
    gap: str
    variants: tuple[dict[str, Any], ...]


@dataclass(frozen=True)
class Hypothesis:
    name: str
    text: str
    budget: str
    tests: tuple[Test, ...]


@dataclass(frozen=True)
class Criteria:
    alpha: float
    gaps: dict[str, Gap]
    hypotheses: dict[str, Hypothesis]


MISSING = "<missing>"


def _need(path: Path, raw: Any, key: str, at: str, kind: type | tuple[type, ...], expected: str) -> Any:
    """``raw[key]``, of type ``kind``; else ``GapCriteriaError`` naming ``at.key``."""
    field = f"{at}.{key}" if at else key
    value = raw.get(key, MISSING) if isinstance(raw, dict) else MISSING
    if value is MISSING or not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise GapCriteriaError(path, field, expected, value)
    return value


def _cell_ref(path: Path, raw: Any, at: str) -> CellRef:
    return CellRef(_need(path, raw, "artefact", at, str, "an artefact name"),
                   _need(path, raw, "budget", at, str, "a budget name"),
                   dict(_need(path, raw, "cell", at, dict, "a mapping of grid axes to values")))


def load_criteria(path: Path) -> Criteria:
    """Read and check ``paper/asrd_gap_criteria.yaml``; a malformed field raises ``GapCriteriaError``,
    one line naming the file and the field."""
    raw = yaml.safe_load(Path(path).read_text())
    alpha = _need(path, raw, "alpha", "", (int, float), "a level in (0, 1)")
    if not 0 < alpha < 1:
        raise GapCriteriaError(path, "alpha", "a level in (0, 1)", alpha)
    gaps = {}
    for name, g in _need(path, raw, "gaps", "", dict, "a mapping of gap names to gaps").items():
        at = f"gaps.{name}"
        ours = _cell_ref(path, _need(path, g, "ours", at, dict, "a cell reference"), f"{at}.ours")
        baseline = paper = None
        if isinstance(g, dict) and "baseline" in g:
            baseline = _cell_ref(path, _need(path, g, "baseline", at, dict, "a cell reference"), f"{at}.baseline")
        if isinstance(g, dict) and "paper" in g:
            numbers = _need(path, g, "paper", at, dict, "the paper's mean and std")
            paper = tuple(float(_need(path, numbers, k, f"{at}.paper", (int, float), "a number")) for k in ("mean", "std"))
        if baseline is None and paper is None:
            raise GapCriteriaError(path, at, "a baseline cell or the paper's mean and std", MISSING)
        gaps[name] = Gap(name, _need(path, g, "text", at, str, "a sentence"), ours,
                         _need(path, g, "explained_when", at, str, "a sentence"), baseline, paper)
    hypotheses = {}
    for name, h in _need(path, raw, "hypotheses", "", dict, "a mapping of hypothesis names to hypotheses").items():
        at = f"hypotheses.{name}"
        tests = []
        for i, t in enumerate(_need(path, h, "tests", at, list, "a list of tests")):
            gap = _need(path, t, "gap", f"{at}.tests[{i}]", str, f"one of {', '.join(gaps)}")
            if gap not in gaps:
                raise GapCriteriaError(path, f"{at}.tests[{i}].gap", f"one of {', '.join(gaps)}", gap)
            variants = _need(path, t, "variants", f"{at}.tests[{i}]", list, "a list of cells")
            if not variants or not all(isinstance(v, dict) for v in variants):
                raise GapCriteriaError(path, f"{at}.tests[{i}].variants", "a list of cells", variants)
            tests.append(Test(gap, tuple(dict(v) for v in variants)))
        hypotheses[name] = Hypothesis(name, _need(path, h, "text", at, str, "a sentence"),
                                      _need(path, h, "budget", at, str, "a budget of asrd_gap.yaml"), tuple(tests))
    return Criteria(float(alpha), gaps, hypotheses)


# ----------------------------------------------------------------------------- evaluation

@dataclass(frozen=True)
class CellRuns:
    """The finished members of one cell, by seed, among the seeds planned for it."""

    label: str
    members: dict[int, MemberRef]
    planned: tuple[int, ...]

    @property
    def finals(self) -> np.ndarray:
        return np.array([100.0 * self.members[s].final_success() for s in sorted(self.members)], dtype=float)

    @property
    def complete(self) -> bool:
        return len(self.members) == len(self.planned) > 0


def cell_runs(plan: grid.Plan, found: dict[str, MemberRef], cell: dict[str, Any], label: str,
              seeds: Sequence[int] | None = None) -> CellRuns:
    """The cell of ``plan`` matching ``cell`` (every axis it names), restricted to ``seeds``. A member
    stopped before any evaluation of its last 10 % has no final success and is left out, as an
    unfinished seed is (as ``aggregate.aggregate`` leaves it out)."""
    runs = [r for r in plan.runs if claims_mod._matches(r.cell, cell) and (seeds is None or r.seed in seeds)]
    if len({cell_key(plan.spec, r.cell) for r in runs}) > 1:
        raise GapCriteriaError(plan.spec.artefact, label, "a cell matching one cell of the plan", cell)
    return CellRuns(label, {r.seed: found[r.run_id] for r in runs
                            if r.run_id in found and math.isfinite(found[r.run_id].final_success())},
                    tuple(sorted(r.seed for r in runs)))


@dataclass(frozen=True)
class VariantResult:
    hypothesis: str
    gap: str
    variant: CellRuns
    against: CellRuns          # the cell a variant must beat: the baseline (G1) or ours (G2)
    p: float
    within_paper: bool | None  # G2 only
    verdict: str               # explains | does not explain | not judged yet


def judge(gap: Gap, variant: np.ndarray, against: np.ndarray, alpha: float) -> tuple[float, bool | None, str]:
    """(p, within the paper's mean ± 1 std, verdict) of a variant's per-seed final success against the
    cell it must beat, by the rule of the criteria file: it explains the gap when it beats that cell
    (higher mean, p ≤ alpha) or, where the gap has the paper's numbers, when its mean lies within the
    paper's mean ± 1 std."""
    p = permutation_p(variant, against)
    beats = p <= alpha and variant.mean() > against.mean()
    within = None
    if gap.paper is not None:
        mean, std = gap.paper
        within = bool(mean - std <= variant.mean() <= mean + std)
    return p, within, VERDICTS[0] if beats or within else VERDICTS[1]


Found = Callable[[str, str], tuple[grid.Plan, dict[str, MemberRef]]]


def finder(plan_of: Callable[[str, str], grid.Plan], sources: Sequence[Path]) -> Found:
    """(artefact, budget) -> its plan and the plan's finished members in ``sources``, each read once."""
    cache: dict[tuple[str, str], tuple[grid.Plan, dict[str, MemberRef]]] = {}

    def found(artefact: str, budget: str) -> tuple[grid.Plan, dict[str, MemberRef]]:
        if (artefact, budget) not in cache:
            plan = plan_of(artefact, budget)
            cache[(artefact, budget)] = (plan, plan_members(plan, sources))
        return cache[(artefact, budget)]
    return found


def evaluate(criteria: Criteria, found: Found) -> list[VariantResult]:
    """Every variant of every hypothesis, judged against its gap."""
    out = []
    for h in criteria.hypotheses.values():
        plan, members = found(ARTEFACT, h.budget)
        seeds = plan.seeds()
        for test in h.tests:
            gap = criteria.gaps[test.gap]
            ref = gap.baseline if gap.baseline is not None else gap.ours
            against = cell_runs(*found(ref.artefact, ref.budget), ref.cell,
                                "fixed SRD" if gap.baseline is not None else "per-dimension ASRD", seeds)
            for v in test.variants:
                variant = cell_runs(plan, members, {**gap.ours.cell, **v}, cell_text(v), seeds)
                p, within, verdict = math.nan, None, VERDICTS[2]
                if variant.complete and against.complete:
                    p, within, verdict = judge(gap, variant.finals, against.finals, criteria.alpha)
                out.append(VariantResult(h.name, gap.name, variant, against, p, within, verdict))
    return out


def hypothesis_verdict(results: Sequence[VariantResult]) -> str:
    """A hypothesis explains a gap when one of its variants does; it does not when every variant was
    judged and none does."""
    if any(r.verdict == VERDICTS[0] for r in results):
        return VERDICTS[0]
    return VERDICTS[1] if results and all(r.verdict == VERDICTS[1] for r in results) else VERDICTS[2]


# ----------------------------------------------------------------------------- the section

def collapsed(ref: MemberRef) -> bool:
    """Whether the member learned and lost it: some evaluation at ``COLLAPSE_PEAK`` % or more, and a
    final success at ``COLLAPSE_FINAL`` % or less."""
    evals = [100.0 * r["eval_success"] for r in ref.metrics() if not math.isnan(r["eval_success"])]
    return bool(evals) and max(evals) >= COLLAPSE_PEAK and 100.0 * ref.final_success() <= COLLAPSE_FINAL


def collapsed_text(cell: CellRuns) -> str:
    """How many of the cell's finished seeds collapsed, and which (the criteria file asks for it per seed)."""
    seeds = [s for s in sorted(cell.members) if collapsed(cell.members[s])]
    which = f" (seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))})" if seeds else ""
    return f"{len(seeds)} of {len(cell.members)}{which}"


def _count(n: int) -> str:
    return {2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}.get(n, str(n))


def _fmt(x: float, digits: int = 1) -> str:
    return "—" if math.isnan(x) else f"{x:.{digits}f}"


def cell_row(name: str, cell: CellRuns) -> str:
    """One row: final success over the seeds, and what the lower level did in the last training phase."""
    n, planned = len(cell.members), len(cell.planned)
    if n == 0:
        return f"| {name} | not run (0 of {planned} seeds) | | | | | |"
    stats = summarise(list(cell.finals), sorted(cell.members))
    last = diagnose.cell_phases([cell.members[s] for s in sorted(cell.members)])[-1]
    seeds = "" if n == planned else f" ({n} of {planned} seeds)"
    return (f"| {name} | {stats.mean:.1f} ± {stats.std:.1f} [{stats.ci_low:.1f}, {stats.ci_high:.1f}]{seeds} | "
            f"{_fmt(last.subgoals_reached)} | {diagnose.within_text(last)} | "
            f"{', '.join(f'{e:.4g}' for e in last.epsilon) or '—'} | "
            f"{collapsed_text(cell)} | "
            f"{_fmt(last.eval_success)} |")


ROW_HEADER = ["| cell | final success % (mean ± std [95 % CI]) | last phase: subgoals reached % | within ε per goal "
              "dim % | ε per goal dim | seeds collapsed | last phase: eval success % |",
              "|---|---|---|---|---|---|---|"]


def reference_cells(gap: Gap) -> list[tuple[str, CellRef]]:
    """The committed cells a gap's variants are shown beside, by role: fixed SRD (the gap's baseline,
    where it has one), then our per-dimension ASRD."""
    return [(role, ref) for role, ref in (("fixed SRD", gap.baseline), ("per-dimension ASRD", gap.ours))
            if ref is not None]


def comparison_cells(criteria: Criteria, h: Hypothesis, found: Found, seeds: Sequence[int]) -> list[tuple[str, CellRuns]]:
    """The committed cells a hypothesis's variants are set against, per gap it tests: fixed SRD (where the
    gap has a baseline) and our per-dimension ASRD, on the hypothesis's seeds."""
    out = []
    for gap in (criteria.gaps[name] for name in dict.fromkeys(t.gap for t in h.tests)):
        for role, ref in reference_cells(gap):
            cell = cell_runs(*found(ref.artefact, ref.budget), ref.cell, f"{gap.name} {role}", seeds)
            out.append((f"{gap.name}: {role} ({ref.artefact}, `{ref.budget}`)", cell))
    return out


def plan_cells(plan: grid.Plan) -> list[dict[str, Any]]:
    """The plan's cells (a run's axes without its seed), in the plan's order, each once."""
    return list({cell_key(plan.spec, r.cell): r.cell for r in plan.runs}.values())


AXIS_WORDS = {"quantile": "q = ", "goal_tolerance_scale": "goal tolerance × ", "srd_multiplier": "multiplier "}


def cell_text(cell: dict[str, Any]) -> str:
    """A cell in words, as "UR5Reacher HAC, q = 0.1, goal tolerance × 0.1" ("UR5Reacher HAC, fixed SRD,
    goal tolerance × 0.1" for a null quantile), leaving out the defaults every cell here shares (window,
    multiplier 1, goal tolerance × 1)."""
    name = " ".join(show(a, cell[a]) for a in ("env", "algo") if cell.get(a) is not None)
    if "quantile" in cell and cell["quantile"] is None:
        name = f"{name}, fixed SRD" if name else "fixed SRD"
    shown = [(k, v) for k, v in cell.items() if k in AXIS_WORDS and v is not None
             and not (k == "srd_multiplier" and v == 1) and not (k == "goal_tolerance_scale" and v == 1)]
    return ", ".join(([name] if name else []) + [f"{AXIS_WORDS[k]}{show(k, v)}" for k, v in shown])


@dataclass(frozen=True)
class Study:
    """The criteria file, what it says, the plans and members it reads, and every variant's verdict."""

    path: Path
    criteria: Criteria
    found: Found
    results: tuple[VariantResult, ...]

    def verdicts(self, hypothesis: str) -> dict[str, str]:
        """Gap -> this hypothesis's verdict on it, for the gaps it tests."""
        h = self.criteria.hypotheses[hypothesis]
        return {g: hypothesis_verdict([r for r in self.results if r.hypothesis == hypothesis and r.gap == g])
                for g in dict.fromkeys(t.gap for t in h.tests)}

    def runs(self) -> tuple[int, int]:
        """(finished, planned) runs over every hypothesis's budget."""
        plans = [self.found(ARTEFACT, h.budget) for h in self.criteria.hypotheses.values()]
        return sum(r.run_id in m for p, m in plans for r in p.runs), sum(len(p.runs) for p, _ in plans)


def study(criteria_path: Path, plan_of: Callable[[str, str], grid.Plan], sources: Sequence[Path]) -> Study:
    """Read the criteria and judge every variant on the finished runs of ``sources``."""
    criteria = load_criteria(criteria_path)
    found = finder(plan_of, sources)
    return Study(Path(criteria_path), criteria, found, tuple(evaluate(criteria, found)))


def sentence(st: Study) -> str:
    """The first screen's sentence: which reading explains which gap, so far."""
    gaps = "; ".join(f"{g.name}: {cell_text(g.ours.cell)}" for g in st.criteria.gaps.values())
    done, planned = st.runs()
    each = "; ".join(f"`{h}`: " + ", ".join(f"{g} {v}" for g, v in st.verdicts(h).items())
                     for h in st.criteria.hypotheses)
    return (f"Where our ASRD falls short of the paper's ({gaps}), {_count(len(st.criteria.hypotheses))} hypotheses "
            f"that could explain it (readings of the paper, and a choice of the original code) are tested by "
            f"criteria fixed before their runs ({done} of {planned} runs finished): {each}. The section "
            f"\"{TITLE}\" below has them.")


def has_runs(st: Study, hypothesis: str) -> bool:
    """Whether any run of the hypothesis's budget has finished (its figure is drawn then)."""
    plan, members = st.found(ARTEFACT, st.criteria.hypotheses[hypothesis].budget)
    return any(r.run_id in members for r in plan.runs)


def figure_panels(st: Study, hypothesis: str) -> list[plots.Panel]:
    """One panel per gap the hypothesis tests: the cells it is set against (fixed SRD where the gap has a
    baseline, our per-dimension ASRD with the paper's final success where the gap has it), then each
    variant, all on the hypothesis's seeds."""
    h = st.criteria.hypotheses[hypothesis]
    plan, members = st.found(ARTEFACT, h.budget)
    panels: list[plots.Panel] = []
    for test in h.tests:
        gap = st.criteria.gaps[test.gap]
        lines: list[plots.Line] = []
        for role, ref in reference_cells(gap):
            ref_plan, ref_members = st.found(ref.artefact, ref.budget)
            cell = cell_runs(ref_plan, ref_members, ref.cell, role, plan.seeds())
            paper = (Reported(*gap.paper, ref_plan.spec.paper_ref) if gap.paper is not None and ref is gap.ours
                     else None)
            lines.append((role, [cell.members[s] for s in sorted(cell.members)], paper))
        for v in test.variants:
            cell = cell_runs(plan, members, {**gap.ours.cell, **v}, cell_text(v))
            lines.append((f"{h.name}, {cell_text(v)}", [cell.members[s] for s in sorted(cell.members)], None))
        panels.append((f"{gap.name}: {cell_text(gap.ours.cell)}", lines))
    return panels


def write_figures(st: Study, out_dir: Path) -> list[Path]:
    """``FIGURE`` (PNG and PDF) of every hypothesis with finished runs, under ``out_dir`` (REPORT.md's folder)."""
    written = []
    for name, h in st.criteria.hypotheses.items():
        if has_runs(st, name):
            out_base = Path(out_dir) / Path(FIGURE.format(name)).with_suffix("")
            written += plots.plot_labelled_curves(figure_panels(st, name), out_base, f"{TITLE}: {name}, {h.text}",
                                                  colour_by_label=True)
    return written


def section(st: Study, results_dir: Path, rel: Callable[[Path], str], findings: str | None = None) -> list[str]:
    """The section: the gaps and their criteria, which hypothesis explains which gap, and per hypothesis
    its variants' verdicts and every cell beside the cells it is compared with."""
    criteria, found, results = st.criteria, st.found, st.results
    lines = [f"## {TITLE}", "",
             f"Beyond the paper. Where our ASRD falls short of the paper's, {_count(len(criteria.hypotheses))} hypotheses "
             "could each explain it: readings of the paper, and where the criteria file says so, a choice of the "
             "original code that departs from the HAC paper. Each is trained on the cells that disagree and judged "
             "by criteria committed before its "
             f"runs (`{rel(st.path)}`), applied unchanged: one-sided exact permutation tests over "
             f"seeds, alpha {criteria.alpha:g}, a variant judged only when all its seeds have finished. The runs: "
             f"`paper/{ARTEFACT}.yaml`, one budget per hypothesis.", ""]
    lines += [f"- **{g.name}**: {g.text}. Explained when {g.explained_when}." for g in criteria.gaps.values()]
    lines += ["", "| hypothesis | " + " | ".join(criteria.gaps) + " |", "|---|" + "---|" * len(criteria.gaps)]
    for h in criteria.hypotheses.values():
        verdicts = [st.verdicts(h.name).get(g, "not tested") for g in criteria.gaps]
        lines.append(f"| `{h.name}`: {h.text} | " + " | ".join(f"**{v}**" for v in verdicts) + " |")
    lines.append("")
    for h in criteria.hypotheses.values():
        plan, members = found(ARTEFACT, h.budget)
        done = sum(r.run_id in members for r in plan.runs)
        budget = plan.budget.describe()
        figures = Path(results_dir) / ARTEFACT / h.budget
        where = (f"tables and curves in `{rel(figures)}/`" if figures.is_dir()
                 else "no tables or curves committed yet")
        lines += [f"### `{h.name}`", "",
                  f"{h.text}. {budget[:1].upper() + budget[1:]}; {len(plan.runs)} runs planned, {done} finished; {where} "
                  f"(`asrd reproduce paper/{ARTEFACT}.yaml --budget {h.budget}`).", ""]
        if has_runs(st, h.name):
            lines += [f"![`{h.name}`: eval success vs env steps, its variants beside the cells they are set against]"
                      f"({FIGURE.format(h.name)})", ""]
        lines += ["| gap | variant | its final success % | set against | theirs % | p | within the paper's ± 1 std | "
                  "verdict |", "|---|---|---|---|---|---|---|---|"]
        for r in (r for r in results if r.hypothesis == h.name):
            mean = lambda c: f"{c.finals.mean():.1f}" if c.members else "—"  # noqa: E731
            within = "—" if r.within_paper is None else "yes" if r.within_paper else "no"
            lines.append(f"| {r.gap} | {r.variant.label} | {mean(r.variant)} | {r.against.label} | "
                         f"{mean(r.against)} | {_fmt(r.p, 3)} | {within} | **{r.verdict}** |")
        lines += ["", "Its cells beside those they are set against (not judged):", ""] + ROW_HEADER
        for name, cell in comparison_cells(criteria, h, found, plan.seeds()):
            lines.append(cell_row(name, cell))
        for c in plan_cells(plan):
            lines.append(cell_row(f"`{h.name}`: {cell_text(c)}", cell_runs(plan, members, c, h.name)))
        lines.append("")
    if findings:
        lines += ["*What we found, looking for the causes* (written after the results came in, from "
                  f"`{rel(Path(results_dir) / 'findings.md')}`; not a criterion):", "", findings, ""]
    return lines
