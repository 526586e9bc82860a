"""Tables in the paper's layout (Tables 1 and 2): Markdown, LaTeX and CSV.

Every cell reads ``ours (paper)``: our mean ± std of the final success rate in percent over the
seeds behind the cell, then the paper's reported mean ± std. A cell with fewer finished seeds than
planned says so (``[n=3/5]``); ``seeds.csv`` lists every cell's seeds and per-seed values. The
header of every file states the budget, including any restriction of seeds or cells.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

from asrd.experiments.results.aggregate import CellResult
from asrd.experiments.sweeps.budgets import AXES
from asrd.experiments.sweeps.grid import Plan
from asrd.experiments.sweeps.spec import Spec
from asrd.runs import atomic_write_text

ENV_NAMES = {"drawbridge": "Drawbridge", "pendulum": "Pendulum", "platforms": "Platforms", "ur5reacher": "UR5Reacher"}
ALGO_NAMES = {"hac": "HAC", "hits": "HiTS", "sac_her": "SAC+HER (flat)"}  # sac_her: benchmarks/flat_baseline.py
AXIS_TITLES = {"env": "Env", "algo": "Method", "quantile": "Q order", "srd_multiplier": "SRD multiplier",
               "window": "Window length", "goal_tolerance_scale": "Goal tolerance scale"}


def show(axis: str, value: Any) -> str:
    """How the paper prints one axis value."""
    if axis == "env":
        return ENV_NAMES.get(value, str(value))
    if axis == "algo":
        return ALGO_NAMES.get(value, str(value))
    if axis == "quantile":
        return "-" if value is None else f"{value:g}"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _fmt(x: float) -> str:
    return "nan" if math.isnan(x) else f"{x:.1f}"


def cell_text(res: CellResult | None, n_planned: int, latex: bool = False) -> str:
    pm = r"$\pm$" if latex else "±"
    if res is None:
        return "not run"
    ours = "—" if res.stats.n == 0 else f"{_fmt(res.stats.mean)} {pm} {_fmt(res.stats.std)}"
    paper = "" if res.reported is None else f" ({res.reported.mean:.1f} {pm} {res.reported.std:.1f})"
    n = "" if res.stats.n == n_planned else f" [n={res.stats.n}/{n_planned}]"
    return ours + paper + n


def header_lines(plan: Plan) -> list[str]:
    spec = plan.spec
    seeds = plan.seeds()
    lines = [f"{spec.paper_ref or spec.artefact}: {spec.title}",
             f"{plan.budget.describe()}.",
             f"Each cell: ours = mean ± std (population std, as the paper) of the final success rate in % "
             f"(mean eval success over the last 10% of training steps) over seeds {', '.join(map(str, seeds))}; "
             f"(paper) = the paper's reported value."]
    if plan.budget.is_restricted:
        full = len(spec.cells()) * len(spec.seeds)
        lines.append(f"NOTE: budget '{plan.budget.name}' restricts seeds and/or cells: {len(plan.runs)} of the "
                     f"{full} runs of the full grid.")
    return lines


def _layout(spec: Spec, results: list[CellResult]) -> tuple[list[tuple[Any, ...]], list[Any], dict[tuple[Any, ...], CellResult]]:
    rows_axes = spec.render.rows
    col_axis = spec.render.columns
    assert col_axis is not None
    by_key = {r.key: r for r in results}
    rows: list[tuple[Any, ...]] = []
    cols: list[Any] = []
    for cell in spec.cells():
        row = tuple(cell[a] for a in rows_axes)
        if row not in rows:
            rows.append(row)
        if cell[col_axis] not in cols:
            cols.append(cell[col_axis])
    present_rows = [r for r in rows if any(r + (c,) in by_key for c in cols)]
    present_cols = [c for c in cols if any(r + (c,) in by_key for r in rows)]
    return present_rows, present_cols, by_key


def _row_labels(spec: Spec, rows: list[tuple[Any, ...]]) -> list[list[str]]:
    """Row header texts, with a leading value left blank when it repeats the row above (paper style)."""
    out = []
    prev: tuple[Any, ...] | None = None
    for row in rows:
        labels = []
        for i, (axis, v) in enumerate(zip(spec.render.rows, row)):
            same_prefix = prev is not None and prev[: i + 1] == row[: i + 1]
            labels.append("" if same_prefix and i < len(row) - 1 else show(axis, v))
        out.append(labels)
        prev = row
    return out


def markdown(plan: Plan, results: list[CellResult]) -> str:
    spec = plan.spec
    rows, cols, by_key = _layout(spec, results)
    n_planned = len(plan.seeds())
    col_axis = spec.render.columns
    head = [AXIS_TITLES[a] for a in spec.render.rows] + [f"{AXIS_TITLES[col_axis]} {show(col_axis, c)}" for c in cols]
    out = [f"# {line}" if i == 0 else line for i, line in enumerate(header_lines(plan))]
    out.insert(1, "")
    out.append("")
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "|".join(["---"] * len(head)) + "|")
    for labels, row in zip(_row_labels(spec, rows), rows):
        cells = [cell_text(by_key.get(row + (c,)), n_planned) for c in cols]
        out.append("| " + " | ".join(labels + cells) + " |")
    out += ["", "## 95% bootstrap CI of the mean and IQM over seeds (ours)", ""]
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "|".join(["---"] * len(head)) + "|")
    for labels, row in zip(_row_labels(spec, rows), rows):
        cells = []
        for c in cols:
            r = by_key.get(row + (c,))
            if r is None or r.stats.n == 0:
                cells.append("—")
            else:
                cells.append(f"[{_fmt(r.stats.ci_low)}, {_fmt(r.stats.ci_high)}] IQM {_fmt(r.stats.iqm)}")
        out.append("| " + " | ".join(labels + cells) + " |")
    return "\n".join(out) + "\n"


def _tex_escape(text: str) -> str:
    return text.replace("%", r"\%").replace("_", r"\_").replace("&", r"\&").replace("#", r"\#")


def latex(plan: Plan, results: list[CellResult]) -> str:
    spec = plan.spec
    rows, cols, by_key = _layout(spec, results)
    n_planned = len(plan.seeds())
    col_axis = spec.render.columns
    n_row_axes = len(spec.render.rows)
    lines = [f"% {_tex_escape(line)}" for line in header_lines(plan)]
    lines += ["% requires \\usepackage{booktabs}", r"\begin{table}[t]", r"\centering", r"\small",
              r"\begin{tabular}{" + "l" * n_row_axes + "c" * len(cols) + "}", r"\toprule",
              " & " * n_row_axes + r"\multicolumn{%d}{c}{%s} \\" % (len(cols), AXIS_TITLES[col_axis]),
              " & ".join([AXIS_TITLES[a] for a in spec.render.rows] + [show(col_axis, c) for c in cols]) + r" \\",
              r"\midrule"]
    prev_first: Any = None
    for labels, row in zip(_row_labels(spec, rows), rows):
        if prev_first is not None and row[0] != prev_first:
            lines.append(r"\midrule")
        prev_first = row[0]
        cells = [cell_text(by_key.get(row + (c,)), n_planned, latex=True) for c in cols]
        lines.append(" & ".join([_tex_escape(x) for x in labels] + [_tex_escape(c) for c in cells]) + r" \\")
    caption = (f"{_tex_escape(spec.title)}. Each cell: ours (paper), mean $\\pm$ std over seeds "
               f"{', '.join(map(str, plan.seeds()))}; {_tex_escape(plan.budget.describe())}.")
    lines += [r"\bottomrule", r"\end{tabular}", r"\caption{" + caption + "}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def cells_csv(plan: Plan, results: list[CellResult]) -> str:
    """One row per cell: axes, n, seeds, mean, std, CI, IQM (percent), paper mean and std, budget."""
    buf = io.StringIO()
    axes = list(plan.spec.render.rows) + [plan.spec.render.columns] if plan.spec.render.kind == "table" else list(results[0].cell) if results else []
    w = csv.writer(buf)
    w.writerow(axes + ["n", "seeds", "mean", "std", "ci_low", "ci_high", "iqm", "paper_mean", "paper_std", "budget"])
    for r in results:
        s = r.stats
        w.writerow([r.cell[a] for a in axes] + [s.n, " ".join(map(str, s.seeds)), s.mean, s.std, s.ci_low, s.ci_high,
                                                 s.iqm, None if r.reported is None else r.reported.mean,
                                                 None if r.reported is None else r.reported.std, plan.budget.name])
    return buf.getvalue()


def seeds_csv(plan: Plan, results: list[CellResult]) -> str:
    """One row per seed behind every cell: the cell's axes, seed, final success (%), run folder."""
    buf = io.StringIO()
    w = csv.writer(buf)
    axes = list(AXES)
    w.writerow(axes + ["seed", "final_success", "run_id", "run_dir", "member_index", "budget"])
    for r in results:
        for m in r.members:
            v = 100.0 * m.final_success()
            w.writerow([r.cell[a] for a in axes] + [m.member["seed"], v, m.run_id, m.run_dir, m.index, plan.budget.name])
    return buf.getvalue()


def write_tables(plan: Plan, results: list[CellResult], out_dir: Path) -> list[Path]:
    """table.md, table.tex, cells.csv and seeds.csv in ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {"table.md": markdown(plan, results), "table.tex": latex(plan, results),
             "cells.csv": cells_csv(plan, results), "seeds.csv": seeds_csv(plan, results)}
    paths = []
    for name, text in files.items():
        atomic_write_text(out_dir / name, text)
        paths.append(out_dir / name)
    return paths
