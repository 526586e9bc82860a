"""``results/REPORT.md``: each claim of the paper, our numbers beside it, and a verdict.

Everything in the report is computed from the committed run folders (every
``results/<artefact>/<budget>/sweep``), the paper specs (``paper/*.yaml``, which hold the paper's
numbers) and the claims file (``paper/claims.yaml``, which holds the claims and the verdict
criteria). ``asrd report`` rebuilds it; cells and claims without committed runs say "not run",
never a number taken from the paper.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from asrd import runs as asrd_runs
from asrd.experiments.studies import ablate
from asrd.experiments.results import aggregate, diagnose
from asrd.experiments.report import asrd_gap, claims as claims_mod, other_envs
from asrd.experiments.sweeps import committed, cost, grid, store
from asrd.experiments.studies import tune as tune_mod
from asrd.experiments.results.aggregate import CellResult, MemberRef
from asrd.experiments.sweeps.budgets import AXES
from asrd.experiments.sweeps.coverage_cost import coverage_cost
from asrd.experiments.sweeps.spec import Spec
from asrd.experiments.results.tables import show


ABLATE, TUNE = "ablate", "tune"  # results/ablate/<name>/sweep, results/tune/<name>/{run, tune.json}


def _fmt(x: float, digits: int = 1) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def _mean_std(values: Sequence[float]) -> str:
    arr = np.array([v for v in values if not math.isnan(v)], dtype=float)
    return "—" if arr.size == 0 else f"{arr.mean():.1f} ± {arr.std():.1f}"


def cell_label(spec: Spec, cell: dict[str, Any]) -> str:
    """The cell's varying axes, as the paper prints them."""
    axes = [a for a in AXES
            if len(spec.axis_values(a)) > 1 or a in ("env", "algo")]
    names = {"quantile": "q", "srd_multiplier": "m", "window": "N", "goal_tolerance_scale": "tol ×"}
    parts = []
    for a in axes:
        v = cell[a]
        if a == "quantile":
            parts.append("fixed SRD" if v is None else f"q = {v:g}")
        elif a in ("env", "algo"):
            parts.append(show(a, v))
        else:
            parts.append(f"{names[a]} {show(a, v)}".replace("× ", "×"))
    return " ".join(parts)


# ----------------------------------------------------------------------------- cells

def inside(res: CellResult, slack: float) -> str:
    """Whether the paper's mean lies in our 95 % CI widened by ``slack`` points: yes / no / —."""
    if res.reported is None or res.stats.n < 2 or math.isnan(res.stats.ci_low):
        return "—"
    ok = res.stats.ci_low - slack <= res.reported.mean <= res.stats.ci_high + slack
    return "yes" if ok else "**no**"


def train_values(res: CellResult) -> list[float]:
    return [100.0 * claims_mod.final_train_success(m) for m in res.members]


def window_counts(ref: MemberRef) -> tuple[int, int]:
    """(evaluation episodes, training episodes) in a member's last 10 % of training steps."""
    rows = ref.metrics()
    lo = (1 - 0.1) * ref.steps
    inside_rows = [r for r in rows if r["env_steps"] >= lo]
    before = [r for r in rows if r["env_steps"] < lo]
    cfg = _config_of(ref.run_dir)
    n_test = int(cfg.get("n_test_episodes", 1))
    last_train = inside_rows[-1]["train_episodes"] if inside_rows else 0
    first_train = before[-1]["train_episodes"] if before else 0
    return len(inside_rows) * n_test, int(last_train - first_train)


def final_evaluations(ref: MemberRef) -> int:
    """Evaluations (metric rows) in a member's last 10 % of training steps."""
    return sum(1 for r in ref.metrics() if r["env_steps"] >= (1 - asrd_runs.FINAL_FRACTION) * ref.steps)


def runs_of(members: Sequence[MemberRef]) -> frozenset[tuple[Path, int]]:
    """The runs behind some members (folder and member index): one cell read under two budgets
    or artefacts has the same runs, and is shown once."""
    return frozenset((m.run_dir, m.index) for m in members)


_CONFIGS: dict[Path, dict[str, Any]] = {}


def _config_of(run_dir: Path) -> dict[str, Any]:
    if run_dir not in _CONFIGS:
        _CONFIGS[run_dir] = asrd_runs.read_config(run_dir)
    return _CONFIGS[run_dir]


def achievable(mean: float, std: float, counts: Sequence[int], tolerance: float = 0.05) -> bool | None:
    """Can seeds with these numbers of episodes give the reported mean ± std (rounded to 0.1)?

    Each seed's success rate is k/n for its n episodes. Decided by enumeration for reported stds
    of at most 2 points (where the grid of k/n values decides anything); None otherwise.
    """
    if std > 2.0 or not counts:
        return None
    span = std * math.sqrt(len(counts)) + tolerance
    choices = []
    for n in counts:
        if n <= 0:
            return None
        vals = [100.0 * k / n for k in range(n + 1) if abs(100.0 * k / n - mean) <= span + 1e-9]
        if not vals:
            return False
        choices.append(vals)
    grids = np.meshgrid(*choices, indexing="ij") if math.prod(len(c) for c in choices) <= 2_000_000 else None
    if grids is None:
        return None
    stack = np.stack([g.ravel() for g in grids])
    m, s = stack.mean(axis=0), stack.std(axis=0)
    return bool(np.any((np.abs(m - mean) <= tolerance + 1e-9) & (np.abs(s - std) <= tolerance + 1e-9)))


@dataclass
class TableBlock:
    artefact: str
    budget: str
    plan: grid.Plan
    results: list[CellResult]


def cell_table(block: TableBlock, slack: float) -> list[str]:
    lines = ["| cell | paper | ours, eval success | 95 % CI (ours) | paper mean in CI | ours, training-episode success | seeds |",
             "|---|---|---|---|---|---|---|"]
    for res in block.results:
        label = cell_label(block.plan.spec, res.cell)
        paper = res.reported.text() if res.reported is not None else "—"
        if res.stats.n == 0:
            lines.append(f"| {label} | {paper} | not run | | | | 0/{len(res.expected_seeds)} |")
            continue
        ci = f"[{_fmt(res.stats.ci_low)}, {_fmt(res.stats.ci_high)}]"
        lines.append(f"| {label} | {paper} | {res.stats.text()} | {ci} | {inside(res, slack)} | "
                     f"{_mean_std(train_values(res))} | {res.stats.n}/{len(res.expected_seeds)} |")
    return lines


# ----------------------------------------------------------------------------- claims

CLAIM_HEADER = ["| claim | source | the paper says | ours: larger vs smaller side (mean over seeds) | "
                "difference [95 % CI] | one-sided p | verdict |",
                "|---|---|---|---|---|---|---|"]


def _value(x: float, metric: str, sign: str = "") -> str:
    """A claim's value in its metric's unit: env steps in thousands, distances to 3 decimals, percent to 1;
    ``sign="+"`` writes the sign of a difference."""
    if math.isnan(x):
        return "n/a"
    if metric == "steps_to_final":
        return f"{x / 1000:{sign}.0f} k"
    return f"{x:{sign}.{3 if metric.startswith('subgoal') else 1}f}"


def claim_row(result: claims_mod.ClaimResult, source: str = "") -> str:
    """One claim: each part's means, difference with its CI and p, and the verdict; ``source`` is
    the claim's source as the table cites it (a quote's letter, or its table)."""
    c = result.claim
    source = source or (c.source if c.source_kind == "table" else "quote")
    if c.at_least is not None:
        ours = ", ".join(_fmt(m) for m in result.at_least_means)
        return f"| {c.id} | {source} | {c.text} | cell means {ours} (≥ {c.at_least:g}?) | — | — | **{result.verdict}** |"
    parts, diffs, ps = [], [], []
    comparisons = result.comparisons
    if all(comp.verdict == "not run" for comp in comparisons):  # no part has results: one "not run"
        parts, comparisons = ["not run"], ()
    for comp in comparisons:
        tag = f"{comp.label}: " if comp.label else ""
        if comp.verdict == "not run":
            parts.append(f"{tag}not run")
            continue
        parts.append(f"{tag}{_value(float(np.mean(comp.larger)), c.metric)} vs {_value(float(np.mean(comp.smaller)), c.metric)} "
                     f"(n = {len(comp.larger)}, {len(comp.smaller)})")
        low, high = comp.ci
        diffs.append(f"{tag}{_value(comp.difference, c.metric, '+')} [{_value(low, c.metric)}, {_value(high, c.metric)}]")
        ps.append(f"{comp.p:.3f}")
    metric = "" if c.metric == "final_success" else f" [{c.metric}]"
    return (f"| {c.id} | {source} | {c.text}{metric} | {'; '.join(parts)} | {'; '.join(diffs) or '—'} | "
            f"{', '.join(ps) or '—'} | **{result.verdict}** |")


def quote_letters(results: Sequence[claims_mod.ClaimResult]) -> dict[str, str]:
    """Quote -> its letter (a, b, ...), in the order the claims cite them."""
    letters: dict[str, str] = {}
    for r in results:
        if r.claim.is_paper_claim and r.claim.source not in letters:
            letters[r.claim.source] = chr(ord("a") + len(letters)) if len(letters) < 26 else f"q{len(letters) + 1}"
    return letters


def claims_section(h: str, results: Sequence[claims_mod.ClaimResult]) -> list[str]:
    """A hypothesis's paper claims (with the sentences they quote), then its cell comparisons, then its verdict."""
    paper = [r for r in results if r.claim.is_paper_claim]
    cells = [r for r in results if not r.claim.is_paper_claim]
    letters = quote_letters(paper)
    lines = ["*The sentences of the paper its claims test:*", ""]
    lines += [f"- ({letter}) “{quote}”" for quote, letter in letters.items()]
    lines += ["", f"**Paper claims** ({len(paper)}):", ""] + CLAIM_HEADER
    lines += [claim_row(r, f"({letters[r.claim.source]})") for r in paper]
    if cells:
        lines += ["", f"**Cell comparisons** ({len(cells)}; read from the paper's tables, not counted in {h}'s verdict):", ""]
        lines += CLAIM_HEADER + [claim_row(r) for r in cells]
    verdict = claims_mod.combine([r.verdict for r in paper])
    n_run = sum(r.verdict != "not run" for r in paper)
    lines += ["", f"**{h}: {verdict}.** {sum(r.verdict == 'reproduced' for r in paper)} of the {n_run} paper claims "
              f"with results are reproduced ({len(paper) - n_run} not run yet).", ""]
    return lines


# ----------------------------------------------------------------------------- compute

def commits_of(plan: grid.Plan, sources: Sequence[Path]) -> list[str]:
    """The asrd commits (short) the finished runs of a plan were trained with, as their run folders record."""
    found = aggregate.plan_members(plan, sources)
    run_dirs = {m.run_dir for m in found.values()}
    return sorted({commit[:10] for run_dir in run_dirs for commit in asrd_runs.trained_with(run_dir)})


def compute_of(plan: grid.Plan, sources: Sequence[Path]) -> tuple[int, float, float, int]:
    """(finished runs, CPU hours, peak RSS in GB, processes) of a plan's finished runs.

    A process's CPU time (``cpu_time_s`` of its summary, else its wall time, which is CPU time for
    a one-thread process on a core of its own) is shared equally among its members, and a plan
    is charged for its own members only.
    """
    index = store.scan_all(sources)
    wanted = {r.run_id for r in plan.runs}
    per_proc: dict[Path, int] = {}
    for rid in wanted:
        loc = index.get(rid)
        if loc is not None and loc.proc.done:
            per_proc[loc.proc.path] = per_proc.get(loc.proc.path, 0) + 1
    hours, rss = 0.0, 0.0
    for path, n in per_proc.items():
        try:
            summary = json.loads((path / "summary.json").read_text())
        except (OSError, json.JSONDecodeError):
            continue
        seconds = summary.get("cpu_time_s") or summary.get("wall_time_s") or 0.0
        hours += float(seconds) / 3600 * n / max(1, len(summary.get("members", [])) or n)
        rss = max(rss, float(summary.get("peak_rss_mb") or 0.0) / 1024)
    return sum(per_proc.values()), hours, rss, len(per_proc)


# ----------------------------------------------------------------------------- the report

def _relative(path: Path) -> str:
    try:
        return Path(path).resolve().relative_to(Path.cwd()).as_posix()
    except ValueError:
        return Path(path).as_posix()


def build_report(claims_path: Path, paper_dir: Path, results_dir: Path, out_dir: Path | None = None,
                 figures: bool = False) -> str:
    """The report's text, its links relative to ``out_dir`` (default ``results_dir``, where REPORT.md
    lives); with ``figures``, also the figures it embeds that it draws itself (``first_screen.HEATMAP`` and
    ``asrd_gap.FIGURE``, beside the report)."""
    from asrd.experiments.report import first_screen, heatmap

    out_dir = Path(results_dir) if out_dir is None else Path(out_dir)
    cl = claims_mod.load_claims(claims_path)
    sources = committed.committed_sweeps(results_dir)
    findings_path = Path(results_dir) / FINDINGS
    findings = read_findings(findings_path)
    plan_of = grid.plans_in(paper_dir)

    results = claims_mod.evaluate_all(cl, plan_of, sources)
    blocks = [TableBlock(t.artefact, t.budget, plan_of(t.artefact, t.budget),
                         aggregate.aggregate(plan_of(t.artefact, t.budget), sources)) for t in cl.tables]
    table1 = plan_of("table1", "paper")
    if figures:  # the heat map aggregates all 800 runs of Table 1: only where it is drawn
        heatmap.write_table1_minus_paper(aggregate.aggregate(table1, sources), table1.spec,
                                         out_dir / first_screen.HEATMAP, cl.cell_slack)
    headline = next(r.claim for r in results if r.claim.id == first_screen.HEADLINE_CLAIM)
    headline_blocks = [(b.budget, b.plan, b.results) for b in blocks]
    tighter_rows = final_eps_rows(blocks, sources, cl.alpha)
    headline_label = cell_label(plan_of(headline.artefact, headline.budget).spec, headline.larger.cells[0])
    lines = ["# Reproduction report",
             "",
             "Each claim of the paper (§5-§7), our numbers beside the paper's, and a verdict by criteria fixed before "
             f"the results came in (`{_relative(claims_path)}`, amended once, openly: see its header). Rebuilt by "
             "`asrd report` from the committed run folders under `results/`; nothing here is copied from the paper "
             "except the numbers marked *paper*. Cells and claims without committed runs say *not run*.",
             ""]
    gap_criteria = Path(paper_dir) / asrd_gap.CRITERIA
    gap_study = asrd_gap.study(gap_criteria, plan_of, sources) if gap_criteria.is_file() else None
    if figures and gap_study is not None:
        asrd_gap.write_figures(gap_study, out_dir)
    lines += first_screen.screen(
        cl, results, first_screen.coverage_lines(plan_of, sources),
        first_screen.headline_lines(headline, headline_blocks, lambda c: cell_label(table1.spec, c)),
        first_screen.tighter_sentence(tighter_rows, headline_label),
        first_screen.figure_lines(results_dir, out_dir),
        asrd_gap.sentence(gap_study) if gap_study is not None else None)
    lines += ["## Criteria", "", "```text", cl.criteria_text.strip(), "```", ""]
    lines += metric_section(blocks)
    for h, text in cl.hypotheses.items():
        lines += [f"## {h}", "", f"*The paper:* {text}", ""]
        for block in [b for b, t in zip(blocks, cl.tables) if t.hypothesis == h]:
            n_done, hours, rss, n_procs = compute_of(block.plan, sources)
            figure = Path(results_dir) / block.artefact / block.budget
            rebuild = f"`asrd reproduce {block.artefact} --budget {block.budget}`"
            compute = (f"compute of the finished runs {hours:.1f} CPU hours in {n_procs} "
                       f"process{'es' if n_procs != 1 else ''} (peak RSS {rss:.1f} GB); trained with asrd "
                       f"{', '.join(commits_of(block.plan, sources))}" if n_done else "nothing trained yet")
            where = (f"Tables and figures: `{figure.as_posix()}/` ({rebuild})" if figure.is_dir()
                     else f"Tables and figures: none committed yet ({rebuild} writes them)")
            lines += [f"### {block.artefact}, budget `{block.budget}`", "",
                      f"{block.plan.budget.describe()}; {len(block.plan.runs)} runs planned, {n_done} finished; "
                      f"seeds {', '.join(map(str, block.plan.seeds()))}; {compute}. {where}.", ""]
            lines += cell_table(block, cl.cell_slack) + [""]
        lines += claims_section(h, [r for r in results if r.claim.hypothesis == h])
        if findings.get(h):
            lines += [f"*What we found, looking for the causes* (written after the results came in, from "
                      f"`{_relative(findings_path)}`; not a criterion):", "", findings[h], ""]
    lines += reach_section(blocks)
    lines += final_eps_section(tighter_rows, cl.alpha)
    if gap_study is not None:
        lines += asrd_gap.section(gap_study, results_dir, _relative, findings.get(asrd_gap.TITLE))
    lines += tune_section(blocks, results_dir)
    lines += other_envs.section(results_dir, findings.get(OTHER_ENVS_FINDINGS))
    lines += outside_section(blocks, cl.cell_slack)
    lines += compute_section(cl, plan_of, sources, results_dir)
    return "\n".join(lines) + "\n"


def reach_section(blocks: Sequence[TableBlock], min_cells: int = 5) -> list[str]:
    """Per block with enough cells: final success beside how the lower level ended its subgoals in the
    last training phase, and the rank correlation across cells (Spearman) of the two."""
    from scipy import stats as scipy_stats

    lines = ["## Final success and the lower level's subgoals, cell by cell", "",
             f"For every table with at least {min_cells} cells with results: each cell's final success beside the "
             f"last of {diagnose.PHASES} training phases of its lower level (mean over seeds): the share of "
             "high-level actions whose subgoal it reached, the share within ε in each goal dimension (a subgoal "
             "is reached only when it is within ε in all of them at once), the env steps a subgoal lasted, and "
             "the return of failed evaluations (minus their length in the built-in envs). ρ is Spearman's rank "
             "correlation across cells of final success with the share of subgoals reached.", ""]
    n_tables = 0
    seen: set[frozenset[tuple[Path, int]]] = set()
    for block in blocks:
        cells = [r for r in block.results if r.members]
        runs_of_block = runs_of([m for r in cells for m in r.members])
        if len(cells) < min_cells or runs_of_block in seen:
            continue
        seen.add(runs_of_block)
        n_tables += 1
        last = [diagnose.cell_phases(r.members)[-1] for r in cells]
        reached, final = [p.subgoals_reached for p in last], [r.stats.mean for r in cells]
        if len(set(reached)) > 1 and len(set(final)) > 1:
            rho = scipy_stats.spearmanr(reached, final)
            corr = f"ρ = {rho.statistic:.2f} (p = {rho.pvalue:.2g}, {len(cells)} cells)"
        else:
            corr = f"ρ undefined: one of the two is the same in all {len(cells)} cells"
        lines += [f"### {block.artefact}, budget `{block.budget}`: {corr}", "",
                  "| cell | final success % | subgoals reached % | within ε per goal dim % | env steps per subgoal | "
                  "return of failed evaluations |",
                  "|---|---|---|---|---|---|"]
        for r, p in zip(cells, last):
            lines.append(f"| {cell_label(block.plan.spec, r.cell)} | {_fmt(r.stats.mean)} | {_fmt(p.subgoals_reached)} | "
                         f"{diagnose.within_text(p)} | {_fmt(p.steps_per_subgoal, 0)} | {_fmt(p.failed_eval_return, 0)} |")
        lines.append("")
    if n_tables == 0:
        lines += [f"No table has {min_cells} cells with results yet.", ""]
    return lines


def final_eps_rows(blocks: Sequence[TableBlock], sources: Sequence[Path], alpha: float) -> list[tuple[str, ablate.Row, str]]:
    """(cell label, row, word) for every ASRD cell with committed controls of ``asrd ablate final-eps``,
    each cell once: word is **yes** where adaptation beats its own final ε (p ≤ alpha), **not shown**
    where its mean is higher but p is not, **no** otherwise."""
    out = []
    seen: set[tuple[Any, ...]] = set()
    controls = ablate.finished_controls(sources)
    for block in blocks:
        asrd_cells = [r for r in block.results if r.cell.get("quantile") is not None and r.members]
        if not asrd_cells:
            continue
        refs = [m for r in block.results for m in r.members]
        found = ablate.sources(refs, strict=False)
        for row in ablate.compare(found, refs, controls):
            if row.control.n == 0 or ablate.axes_key(row.cell) in seen:
                continue
            seen.add(ablate.axes_key(row.cell))
            diff = row.asrd.mean - row.control.mean
            word = "yes" if row.p <= alpha and diff > 0 else "not shown" if diff > 0 else "no"
            out.append((cell_label(block.plan.spec, row.cell), row, word))
    return out


def final_eps_section(rows: Sequence[tuple[str, ablate.Row, str]], alpha: float) -> list[str]:
    """Adaptive, or just tighter: the rows of ``final_eps_rows``."""
    lines = ["## Adaptive, or just tighter?", "",
             "Beyond the paper. ASRD usually ends below ε0, so a gain may come from the smaller threshold it "
             "settles on rather than from adapting it. The control of an ASRD run is a fixed-SRD run with the "
             "same env, algorithm, seed and hyperparameters whose ε is, from step 0, the ASRD run's final ε (per "
             "norm group, the median ε over its last 10 % of steps): `asrd ablate final-eps`. Criterion, fixed "
             f"before the controls ran: adaptation beats its own final threshold when the one-sided exact "
             f"permutation test over seeds that ASRD's mean exceeds the control's gives p ≤ {alpha:g} (**yes**); "
             "a higher ASRD mean with p above that is **not shown**; an equal or lower one is **no**.", "",
             "| cell | final ε (mean over seeds) | ASRD | fixed at ε0 × multiplier | fixed at ASRD's final ε | p | "
             "adaptation beats its final ε? |",
             "|---|---|---|---|---|---|---|"]
    for label, row, word in rows:
        lines.append(f"| {label} | {', '.join(f'{e:.4g}' for e in row.final_epsilon)} | "
                     f"{ablate.stats_text(row.asrd, row.asrd.n)} | {ablate.stats_text(row.fixed, row.asrd.n)} | "
                     f"{ablate.stats_text(row.control, row.asrd.n)} | {row.p:.3f} | **{word}** |")
    if not rows:
        lines.append("| not run: no committed controls yet | | | | | | |")
    return lines + [""]


def tune_section(blocks: Sequence[TableBlock], results_dir: Path) -> list[str]:
    """q without a grid: every committed ``asrd tune-q`` beside the campaign's ASRD cells of the same
    env, algorithm, SRD multiplier, window and goal tolerance (the cell with the most seeds where
    one is read under several budgets)."""
    lines = ["## q without a grid", "",
             "Beyond the paper. `asrd tune-q` chooses q by successive halving over candidate orders (every "
             "candidate × seed a member of one process; at each rung the worse half stops, at the last only the "
             "best goes on). Criterion, fixed before the result of any tuning was seen: the choice **agrees** with the grid when "
             "the campaign's mean for the chosen q lies inside the 95 % CI of the campaign's best ASRD cell (the "
             "one with the highest mean) of the same setting, it is **worse** when it lies below, and **not in "
             "the grid** when the campaign did not run the chosen q. The verdict waits (**grid not run**, **grid not complete**) until "
             "every ASRD cell the campaign plans for the setting has all its seeds (a rule added before the Pendulum grid "
             "ran, so that no partial grid is judged). Where the campaign did not run the chosen q, the tuning's confirmation run "
             "(`asrd tune-q --confirm-seeds`: the chosen q trained to the end on seeds the tuning did not use) stands in for "
             "the campaign's cell, by the same rule (this rule was added after the Drawbridge tuning chose a q outside "
             "the grid, before its confirmation ran). Compute: agent-env-steps of the tuning "
             "against its own full grid (every candidate × seed to the end); for a tuning trained before asrd held members "
             "at the rungs, also the most it would have cost held (`tune.md` gives both bounds). The campaign's best cell is also shown over the "
             "tuning's own seeds, the like-for-like comparison where the two share seeds.", "",
             "| tuning | candidates | chosen q | its final success (tuning seeds) | compute | campaign's best q | "
             "campaign's best q on the tuning's seeds | campaign, chosen q | verdict |",
             "|---|---|---|---|---|---|---|---|---|"]
    folders = sorted(p.parent for p in (Path(results_dir) / TUNE).glob(f"*/{tune_mod.FILES[2]}"))
    for folder in folders:
        res = tune_mod.load_result(folder)
        plan = res.plan
        setting = {"env": plan.env, "algo": plan.algo, **plan.member_fields}
        cells: dict[float, CellResult] = {}
        for block in blocks:
            for r in block.results:
                q = r.cell.get("quantile")
                same = all(r.cell.get(k, d) == setting[k] for k, d in
                           (("env", None), ("algo", None), ("srd_multiplier", 1.0), ("window", 1000),
                            ("goal_tolerance_scale", 1.0)))
                if same and isinstance(q, float) and (q not in cells or r.stats.n > cells[q].stats.n):
                    cells[q] = r
        chosen = aggregate.summarise([100 * v for v in res.final_success], list(plan.seeds))
        compute = f"{100 * res.agent_env_steps / res.full_grid_agent_env_steps:.0f} % of {res.full_grid_agent_env_steps:,}"
        if res.held_agent_env_steps is not None:
            compute += f" (held at the rungs: {100 * res.held_agent_env_steps[1] / res.full_grid_agent_env_steps:.0f} % at most)"
        name = (f"`{_relative(folder)}`: {show('env', plan.env)} {show('algo', plan.algo)}, m "
                f"{setting['srd_multiplier']:g}, tol ×{setting['goal_tolerance_scale']:g}")
        head = (f"| {name} | {', '.join(f'{q:g}' for q in plan.quantiles)} | {res.chosen_q:g} | "
                f"{chosen.text()} [{_fmt(chosen.ci_low)}, {_fmt(chosen.ci_high)}] | {compute} | ")
        if all(not r.stats.n for r in cells.values()):
            lines.append(head + "— (no campaign cell of this setting yet) | — | — | **grid not run** |")
            continue
        if any(r.missing_seeds for r in cells.values()):
            seeds_run = ", ".join(f"q = {q:g}: {cells[q].stats.n}/{len(cells[q].expected_seeds)}" for q in sorted(cells))
            lines.append(head + f"— (seeds run: {seeds_run}) | — | — | **grid not complete** |")
            continue
        best = max(cells.values(), key=lambda r: r.stats.mean)
        best_text = (f"q = {best.cell['quantile']:g}: {best.stats.text()} [{_fmt(best.stats.ci_low)}, "
                     f"{_fmt(best.stats.ci_high)}] ({best.stats.n} seeds)")
        same_seeds = [v for v, seed in zip(best.stats.values, best.stats.seeds) if seed in plan.seeds]
        best_text += (f" | {_mean_std(same_seeds)} (seeds {', '.join(str(x) for x in best.stats.seeds if x in plan.seeds)})"
                      if same_seeds else " | —")
        mine = cells.get(res.chosen_q)
        conf = res.confirmation
        if mine is not None:
            stats, source = mine.stats, f"{mine.stats.n} seeds"
        elif conf is not None:
            stats = aggregate.summarise([100 * v for v in conf.final_success], list(conf.seeds))
            source = (f"{stats.n} seeds, confirmation `{_relative(folder / tune_mod.CONFIRM)}`; "
                      f"[{_fmt(stats.ci_low)}, {_fmt(stats.ci_high)}]")
        else:
            lines.append(head + f"{best_text} | not run | **not in the grid** |")
            continue
        agrees = mine is best or stats.mean >= best.stats.ci_low
        lines.append(head + f"{best_text} | {stats.text()} ({source}) | **{'agrees' if agrees else 'worse'}** |")
    if not folders:
        lines.append("| not run: no committed tuning yet | | | | | | | | |")
    return lines + [""]


def outside_section(blocks: Sequence[TableBlock], slack: float) -> list[str]:
    """For every cell whose paper mean lies outside our CI: its training phase by phase.

    Beside an ASRD cell stands its fixed-SRD counterpart (the same cell with a constant
    threshold), so the level whose behaviour differs can be seen.
    """
    lines = ["## Cells outside our CI, phase by phase", "",
             f"Every cell whose paper mean lies outside our 95 % CI, read over {diagnose.PHASES} equal phases of "
             "training (mean over seeds). Evaluation success is the deterministic policy's, training-episode "
             "success the stochastic one's; a subgoal is reached when the lower level ends its high-level action "
             "within ε of it in every goal dimension; ε and the distance to the subgoal are taken at the end of "
             "every high-level action of the training episodes. The last column of the window table is the "
             "paper's metric; the others move its window, to show how much the verdict owes to where the "
             "window starts.", ""]
    n_cells = 0
    shown_before: dict[frozenset[tuple[Path, int]], str] = {}
    tables_shown: dict[frozenset[tuple[Path, int]], str] = {}  # runs -> the cell whose section holds their phases
    for block in blocks:
        by_key = {tuple(sorted(r.cell.items())): r for r in block.results}
        for res in block.results:
            if inside(res, slack) != "**no**":
                continue
            n_cells += 1
            label = cell_label(block.plan.spec, res.cell)
            heading = (f"{label} ({block.artefact}, budget `{block.budget}`): paper {res.reported.text()}, "
                       f"ours {res.stats.text()}")
            runs_of_cell = runs_of(res.members)
            if runs_of_cell in shown_before:
                lines += [f"### {heading}", "", f"The same runs as {shown_before[runs_of_cell]}, above.", ""]
                continue
            shown_before[runs_of_cell] = f"{label} ({block.artefact})"
            lines += [f"### {heading}", ""]
            counts = [window_counts(m)[0] for m in res.members]
            evaluations = [final_evaluations(m) for m in res.members]
            note = (f"{min(evaluations)}-{max(evaluations)} evaluations ({min(counts)}-{max(counts)} episodes) per "
                    "seed in the last 10 % of training steps.")
            if diagnose.all_or_nothing(res.members):
                note += (" Every evaluation of these seeds succeeded in all of its episodes or in none (the env "
                         "has no randomness, so the deterministic policies play one episode n times): a seed's "
                         f"final success moves in steps of 1/{max(evaluations)} to 1/{min(evaluations)}.")
            window = {m.member["seed"]: [diagnose.final_success_over(m, f) for f in diagnose.FINAL_FRACTIONS]
                      for m in res.members}
            lines += [note, "",
                      "| eval success % over the last … of steps | " + " | ".join(
                          f"{100 * f:g} %" for f in diagnose.FINAL_FRACTIONS) + " |",
                      "|---|" + "---|" * len(diagnose.FINAL_FRACTIONS)]
            lines += [f"| seed {seed} | " + " | ".join(_fmt(v) for v in values) + " |" for seed, values in sorted(window.items())]
            lines += ["| mean over seeds | " + " | ".join(_fmt(float(np.mean(col))) for col in zip(*window.values())) + " |", ""]
            compared = [(label, res)]
            if res.cell.get("quantile") is not None:
                fixed = by_key.get(tuple(sorted({**res.cell, "quantile": None}.items())))
                if fixed is not None and fixed.members:
                    compared.append((cell_label(block.plan.spec, fixed.cell), fixed))
            for name, r in compared:
                runs_of_table = runs_of(r.members)
                if runs_of_table in tables_shown:  # a fixed SRD beside two ASRD cells, say: its tables once
                    lines += [f"{name} ({len(r.members)} seeds): its tables are under "
                              f"{tables_shown[runs_of_table]}, above.", ""]
                    continue
                tables_shown[runs_of_table] = shown_before[runs_of_cell]
                lines += [f"{name} ({len(r.members)} seeds):", ""] + diagnose.PHASE_TABLE_HEADER
                lines += diagnose.phase_table(diagnose.cell_phases(r.members)) + [""]
                learner = diagnose.cell_learner_phases(r.members)
                if learner:
                    lines += ["Its learner (`learner.csv`, mean over seeds):", ""] + diagnose.LEARNER_TABLE_HEADER
                    lines += diagnose.learner_table(learner) + [""]
    if n_cells == 0:
        lines += ["No cell with committed runs has the paper's mean outside our CI.", ""]
    return lines


FINDINGS = "findings.md"
OTHER_ENVS_FINDINGS = "Other envs"  # the findings heading printed under the section on envs outside the paper


def read_findings(path: Path) -> dict[str, str]:
    """Hypothesis -> the text under its ``## H...`` heading in the findings file (none if it is missing).

    The findings are what we wrote after the numbers came in (the causes we looked for and what we
    saw); the report prints each hypothesis's findings under its verdict, never in its place.
    """
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        return {}
    out: dict[str, list[str]] = {}
    current: list[str] | None = None
    for line in text.splitlines():
        if line.startswith("## "):
            current = out.setdefault(line[3:].split(":")[0].strip(), [])
        elif current is not None:
            current.append(line)
    return {h: "\n".join(body).strip() for h, body in out.items() if "\n".join(body).strip()}


def metric_section(blocks: Sequence[TableBlock]) -> list[str]:
    """Evaluation vs training-episode success, and which reading the paper's numbers allow."""
    lines = ["## The metric: evaluation or training-episode success?", "",
             "The paper reports \"the average success rate from the final training performance, i.e. last 10 % of "
             "time steps\". That reads as the mean success of the evaluation episodes in the last 10 % of training "
             "steps (what the verdicts use: the original logs a test success rate per evaluation phase, and the "
             "paper's Figure 4 plots success against steps), or as the success of the training episodes in that "
             "window. Every cell table gives both.", "",
             "Which reading can the paper's numbers come from? Over 5 seeds, each seed's success is k/n for its n "
             "episodes in the window; cells with a small reported std pin the possible k/n down. The table takes n "
             "from our runs of the same cell (same schedule; the range over our seeds) and asks whether 5 seeds with "
             "a common n in that range can give the paper's mean ± std after rounding to 0.1. Where every "
             "evaluation of a cell succeeded in all of its episodes or in none (an env without randomness, whose "
             "deterministic policies play one episode n times), n counts evaluations, marked *(evaluations)*. It "
             "is a check of granularity, not proof: the paper's runs may have had other episode counts.", "",
             "| cell | paper | eval episodes per seed (ours) | possible? | training episodes per seed (ours) | possible? |",
             "|---|---|---|---|---|---|"]
    # one row per cell: where two artefacts or budgets share runs (a budget with more seeds of a
    # cell), the row of the most runs stands in the place of the first
    chosen: list[tuple[TableBlock, CellResult, frozenset[tuple[Path, int]]]] = []
    for block in blocks:
        for res in block.results:
            if res.reported is None or res.reported.std > 2.0 or not res.members:
                continue
            runs_of_cell = runs_of(res.members)
            shared = [i for i, (_, _, other) in enumerate(chosen) if runs_of_cell & other]
            if not shared:
                chosen.append((block, res, runs_of_cell))
            elif all(len(chosen[i][2]) < len(runs_of_cell) for i in shared):
                chosen[shared[0]] = (block, res, runs_of_cell)
                chosen = [c for i, c in enumerate(chosen) if i not in shared[1:]]
    for block, res, _ in chosen:
        counts = [window_counts(m) for m in res.members]
        identical = diagnose.all_or_nothing(res.members)
        evals = [final_evaluations(m) for m in res.members] if identical else [c[0] for c in counts]
        trains = [c[1] for c in counts]
        mean, std = res.reported.mean, res.reported.std
        lines.append(f"| {cell_label(block.plan.spec, res.cell)} | {res.reported.text()} | "
                     f"{min(evals)}-{max(evals)}{' (evaluations)' if identical else ''} | "
                     f"{_word(possible_with(mean, std, evals))} | "
                     f"{min(trains)}-{max(trains)} | {_word(possible_with(mean, std, trains))} |")
    if not chosen:
        lines.append("| no cell with a reported std of at most 2 points has committed runs yet | | | | | |")
    return lines + [""]


def possible_with(mean: float, std: float, counts: Sequence[int], n_seeds: int = 5) -> bool | None:
    """``achievable`` with every seed at one common n anywhere in the range of our per-seed counts."""
    answers = [achievable(mean, std, [n] * n_seeds) for n in range(min(counts), max(counts) + 1)]
    if any(a for a in answers):
        return True
    return None if any(a is None for a in answers) else False


def _word(x: bool | None) -> str:
    return "—" if x is None else "yes" if x else "**no**"


def beyond_compute(results_dir: Path) -> list[str]:
    """Rows of the studies beyond the paper: each committed ``asrd ablate final-eps`` sweep and
    ``asrd tune-q`` run (with its confirmation), with what its finished processes cost."""
    studies = [(p.parent, [rec.path for rec in store.processes(p) if rec.done])
               for p in sorted((Path(results_dir) / ABLATE).glob("*/sweep"))]
    studies += [(p.parent, [d for d in (p, p.parent / tune_mod.CONFIRM) if asrd_runs.is_done(d)])
                for p in sorted((Path(results_dir) / TUNE).glob(f"*/{tune_mod.RUN}"))]
    rows = []
    for folder, run_dirs in studies:
        costs = [c[0] for c in map(cost.process_cost, run_dirs) if c is not None]
        members, processes = sum(c.members for c in costs), sum(c.processes for c in costs)
        rows.append(f"| beyond the paper: `{_relative(folder)}` | {members} members in {processes} "
                    f"process{'es' if processes != 1 else ''} | {sum(c.agent_env_steps for c in costs):,} | "
                    f"{sum(c.cpu_seconds for c in costs) / 3600:.1f} | "
                    f"{max((c.peak_rss_mb for c in costs), default=0.0) / 1024:.1f} | — |")
    return rows


def compute_section(cl: claims_mod.Claims, plan_of, sources: Sequence[Path], results_dir: Path) -> list[str]:
    benchmark = cost.measured_speeds(Path(results_dir) / "benchmarks" / "throughput.md")
    measured = cost.run_speeds(sources)
    factor = cost.calibration(benchmark, measured)
    scaled = "" if factor is None else f" × {factor:.2f} (the median ratio of whole-run to benchmark speed)"
    lines = ["## Compute per campaign item", "",
             "CPU hours of the finished runs (each process's CPU time shared among its members; one torch thread "
             "per process), from the run folders' `summary.json`. *CPU hours left* is an estimate, not a "
             "measurement: the runs no committed folder holds yet, at the whole-run speed of their env and "
             f"algorithm below, else at `results/benchmarks/throughput.md`'s{scaled} (what `asrd reproduce` "
             "prints before it trains; items that share runs count them in each).", "",
             "| item | runs finished / planned | agent-env-steps finished | CPU hours | peak RSS per process (GB) "
             "| CPU hours left (est.) |",
             "|---|---|---|---|---|---|"]
    for item in cl.items:
        plan = plan_of(item.artefact, item.budget)
        n_done, hours, rss, _ = compute_of(plan, sources)
        cov = committed.coverage(plan, sources)
        left = coverage_cost(cov, 1, benchmark, measured).hours_here if cov.missing else 0.0
        left_text = "—" if not cov.missing else "unknown" if left is None else f"{left:.1f}"
        lines.append(f"| {item.label} (`{item.artefact} --budget {item.budget}`) | {n_done}/{len(plan.runs)} | "
                     f"{cov.done_agent_env_steps:,} | {hours:.1f} | {rss:.1f} | {left_text} |")
    lines += beyond_compute(results_dir)
    lines += ["", "Training speed of whole runs at the paper's budget, per env, algorithm and members per process K "
              "(every finished process of the committed sweeps; evaluations, checkpoints and full buffers "
              "included). `asrd reproduce` estimates the cost of missing runs from these where they exist.", "",
              "| env | algo | K | processes | agent-env-steps per CPU second | peak RSS per process (GB) |",
              "|---|---|---|---|---|---|"]
    by_kind: dict[tuple[str, str, int], list[cost.FinishedProcess]] = {}
    for proc in cost.finished_processes(sources):
        by_kind.setdefault((proc.env, proc.algo, proc.members), []).append(proc)
    for (env, algo, k), procs in sorted(by_kind.items()):
        speed = sum(p.agent_env_steps for p in procs) / sum(p.cpu_seconds for p in procs)
        lines.append(f"| {env} | {algo} | {k} | {len(procs)} | {speed:,.0f} | "
                     f"{max(p.peak_rss_mb for p in procs) / 1024:.2f} |")
    return lines + [""]
