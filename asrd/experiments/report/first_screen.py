"""The opening of ``results/REPORT.md``: does the paper hold? Coverage, verdicts, the headline cells,
"adaptive, or just tighter?", "why not here?", and the figures, within about forty lines.

- coverage: per artefact, the paper's cells that have all their seeds finished (a member that
  stopped before its budget leaves its cell incomplete) and the runs behind them, at the paper's
  step counts; what is incomplete, per env and algorithm;
- verdicts: per hypothesis (the paper's words), the verdict over its paper claims and the count of
  each verdict, cell comparisons beside;
- headline: the two cells the abstract and conclusion rest on, the paper's row against ours, with
  95 % CIs, under every budget that holds them;
- one sentence from the final-ε controls (``asrd ablate final-eps``);
- one sentence from the readings of the paper that could explain where ASRD falls short here
  (``asrd_gap``: which explains which gap, by criteria fixed before their runs);
- the figures, embedded: Table 1 as ours minus the paper, Figure 4, the headline cells' curves.
"""

from __future__ import annotations

import math
import os
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from asrd.experiments.report import claims as claims_mod
from asrd.experiments.sweeps import committed, grid
from asrd.experiments.results.aggregate import CellResult
from asrd.experiments.sweeps.spec import cell_key
from asrd.experiments.results.significance import difference_ci, permutation_p
from asrd.experiments.results.tables import show

ARTEFACTS = ("table1", "table2", "figure4", "figure5")
HEADLINE_CLAIM = "H1.1"  # Drawbridge HAC at multiplier 1: fixed SRD 10.8 % against ASRD q = 0.1 98.5 % in the paper
HEATMAP = Path("report") / "table1-minus-paper.png"  # beside REPORT.md, written by ``asrd report``


def _fmt(x: float, digits: int = 1) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


@dataclass(frozen=True)
class ArtefactCoverage:
    """How much of one artefact the committed runs hold at the paper's budget."""

    paper_ref: str
    cells_complete: int
    cells: int
    runs_done: int
    runs: int
    incomplete: tuple[tuple[str, int, int], ...]  # (env and algorithm, complete cells, cells) where not all complete


def artefact_coverage(plan: grid.Plan, sweep_dirs: Sequence[Path]) -> ArtefactCoverage:
    """A cell counts as complete when every seed of it finished without a stopped member."""
    cov = committed.coverage(plan, sweep_dirs)
    good = {r.run_id for r in cov.done} - {r.run_id for r in cov.stopped}
    by_cell: dict[tuple[Any, ...], list[grid.Run]] = {}
    for run in plan.runs:
        by_cell.setdefault(cell_key(plan.spec, run.cell), []).append(run)
    complete_per_group: Counter[str] = Counter()
    cells_per_group: Counter[str] = Counter()
    for runs in by_cell.values():
        group = f"{show('env', runs[0].env)} {show('algo', runs[0].algo)}"
        cells_per_group[group] += 1
        complete_per_group[group] += all(r.run_id in good for r in runs)
    incomplete = tuple((g, complete_per_group[g], n) for g, n in cells_per_group.items() if complete_per_group[g] < n)
    return ArtefactCoverage(plan.spec.paper_ref or plan.spec.artefact, sum(complete_per_group.values()), len(by_cell),
                            len(good), len(plan.runs), incomplete)


def coverage_lines(plan_of: Callable[[str, str], grid.Plan], sweep_dirs: Sequence[Path]) -> list[str]:
    lines = ["| artefact | cells complete / the paper's | runs finished / planned | incomplete (complete / cells) |",
             "|---|---|---|---|"]
    for artefact in ARTEFACTS:
        c = artefact_coverage(plan_of(artefact, "paper"), sweep_dirs)
        missing = ", ".join(f"{g} {done}/{n}" for g, done, n in c.incomplete) or "none"
        lines.append(f"| {c.paper_ref} | **{c.cells_complete} of {c.cells}** | {c.runs_done} of {c.runs} | {missing} |")
    return lines


def verdict_lines(cl: claims_mod.Claims, results: Sequence[claims_mod.ClaimResult]) -> list[str]:
    head = " / ".join(claims_mod.VERDICTS)
    lines = [f"| hypothesis (the paper's words, §5) | verdict | paper claims: {head} | cell comparisons: {head} |",
             "|---|---|---|---|"]
    for h, text in cl.hypotheses.items():
        paper = [r.verdict for r in results if r.claim.hypothesis == h and r.claim.is_paper_claim]
        cells = [r.verdict for r in results if r.claim.hypothesis == h and not r.claim.is_paper_claim]
        counts = lambda vs: " / ".join(str(vs.count(v)) for v in claims_mod.VERDICTS)  # noqa: E731
        lines.append(f"| {h}: {text} | **{claims_mod.combine(paper)}** | {counts(paper)} | {counts(cells)} |")
    return lines


def _stats_text(res: CellResult) -> str:
    s = res.stats
    if s.n == 0:
        return "not run"
    return f"{s.mean:.1f} ± {s.std:.1f} [{_fmt(s.ci_low)}, {_fmt(s.ci_high)}]"


def headline_lines(claim: claims_mod.Claim, blocks: Sequence[tuple[str, grid.Plan, Sequence[CellResult]]],
                   label: Callable[[dict[str, Any]], str]) -> list[str]:
    """The paper's two cells of ``claim`` against ours under every budget (``blocks``: budget, plan,
    results) of the claim's artefact that holds both."""
    assert claim.larger is not None and claim.smaller is not None
    wanted = (claim.smaller.cells[0], claim.larger.cells[0])
    columns = []
    for budget, plan, results in blocks:
        if plan.spec.artefact != claim.artefact:
            continue
        pair = [next((r for r in results if claims_mod._matches(r.cell, w)), None) for w in wanted]
        if all(p is not None and p.stats.n for p in pair):
            columns.append((budget, pair))
    if not columns:
        return [f"Headline cells ({claim.id}): not run."]
    head = " | ".join(f"ours, {pair[0].stats.n} seeds (`{budget}`)" for budget, pair in columns)
    lines = [f"| cell | paper | {head} |",
             "|---|---|" + "---|" * len(columns)]
    first = columns[0][1]
    for k in range(2):
        paper = first[k].reported.text() if first[k].reported is not None else "—"
        lines.append(f"| {label(first[k].cell)} | {paper} | " + " | ".join(_stats_text(pair[k]) for _, pair in columns) + " |")
    paper_diff = (f"{first[1].reported.mean - first[0].reported.mean:+.1f}"
                  if first[0].reported is not None and first[1].reported is not None else "—")
    diffs = []
    for _, (fixed, asrd) in columns:
        a, b = np.array(asrd.stats.values), np.array(fixed.stats.values)
        low, high = difference_ci(a, b)
        diffs.append(f"{a.mean() - b.mean():+.1f} [{_fmt(low)}, {_fmt(high)}], one-sided p = "
                     f"{permutation_p(a, b):.3f}")
    lines.append(f"| difference (ASRD − fixed) | {paper_diff} | " + " | ".join(diffs) + " |")
    return lines


def relative_link(target: Path, out_dir: Path) -> str:
    """``target`` as a Markdown link from a file in ``out_dir``."""
    return Path(os.path.relpath(Path(target).resolve(), Path(out_dir).resolve())).as_posix()


def figure_lines(results_dir: Path, out_dir: Path) -> list[str]:
    """The embedded figures that exist (a missing one is named, not linked)."""
    figures = [("Table 1, ours minus the paper (grey: not run; †: the paper's mean outside our CI)", Path(out_dir) / HEATMAP),
               ("Figure 4, UR5Reacher: success vs env steps at goal tolerance × 1, 0.25, 0.1",
                Path(results_dir) / "figure4" / "paper" / "curves.png"),
               ("Drawbridge HAC at multiplier 1, the headline cells, 10 seeds: success vs env steps",
                Path(results_dir) / "table1" / "drawbridge-hac-m1-10seeds" / "curves.png")]
    lines = []
    for alt, path in figures:
        lines += [f"![{alt}]({relative_link(path, out_dir)})" if path.exists() else f"*{alt}: not drawn yet.*", ""]
    return lines


def screen(cl: claims_mod.Claims, results: Sequence[claims_mod.ClaimResult], coverage: list[str],
           headline: list[str], tighter: str, figures: list[str], why_not: str | None = None) -> list[str]:
    """The first screen, in the order a reader asks: how much was run, what holds, the numbers, why ours
    differ where they do (``why_not``: the sentence of ``asrd_gap``), the figures."""
    return (["## Does the paper hold?", "",
             "**Coverage** at the paper's step counts and seeds (a cell is complete when all its seeds finished "
             "and none stopped):", ""] + coverage +
            ["", "**Verdicts.** A hypothesis's verdict rests on its *paper claims* (quoted sentences); *cell "
             "comparisons* (read from the paper's tables) are judged the same way and shown beside them.", ""]
            + verdict_lines(cl, results) +
            ["", f"**Headline** ({HEADLINE_CLAIM}; mean ± population std (ddof = 0, the paper's convention) "
             "[95 % percentile-bootstrap CI of the mean over seeds]):", ""] + headline +
            ["", f"**Adaptive, or just tighter?** {tighter}", ""]
            + ([f"**Why not here?** {why_not}", ""] if why_not else []) + figures)


def tighter_sentence(rows: Sequence[tuple[str, Any, str]], headline_label: str) -> str:
    """One sentence from the final-ε controls: ``rows`` are (cell label, ``ablate.Row``, word) with word
    yes / not shown / no (the criterion of the section "Adaptive, or just tighter?")."""
    if not rows:
        return "Not run: no committed final-ε controls yet."
    words = Counter(w for _, _, w in rows)
    sentence = (f"Against a fixed SRD at the ε each ASRD run settled on, set from step 0 (`asrd ablate final-eps`), "
                f"adaptation wins in {words['yes']} of {len(rows)} cells with controls, is not shown to win in "
                f"{words['not shown']}, and does no better in {words['no']}")
    head = next((row for label, row, _ in rows if label == headline_label), None)
    if head is not None:
        sentence += (f"; on {headline_label} the fixed final ε gives {head.control.mean:.1f} % against ASRD's "
                     f"{head.asrd.mean:.1f} % (one-sided p = {head.p:.3f} for ASRD above it)")
    return sentence + ". The section of that name below has the table."
