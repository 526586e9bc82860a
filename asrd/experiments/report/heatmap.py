"""Table 1 as a heat map of our mean final success minus the paper's, one square per cell.

Rows are the table's rows (env, algorithm, fixed SRD or quantile order), columns its SRD
multipliers, both in the spec's order. A square is coloured by ours − paper in percentage points
(blue: ours higher, red: the paper's higher), written inside with the number of seeds behind ours
where it is fewer than the paper's five, and marked † where the paper's mean lies outside our 95 % CI
widened by the claims file's slack; a cell without a finished seed is grey. The PNG is written
without a timestamp, so the same results give the same bytes.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from asrd.experiments.results.aggregate import CellResult
from asrd.experiments.sweeps.spec import Spec
from asrd.experiments.results.tables import show

NOT_RUN_GREY = "#d9d9d9"
SPAN = 100.0  # colour scale: −SPAN .. +SPAN points


def _row_label(row: tuple[Any, ...]) -> str:
    env, algo, quantile = row
    return f"{show('env', env)} {show('algo', algo)} {'fixed SRD' if quantile is None else f'q = {quantile:g}'}"


def difference_grid(results: Sequence[CellResult], spec: Spec) -> tuple[list[tuple[Any, ...]], list[Any],
                                                                        np.ndarray, np.ndarray]:
    """(rows, multipliers, ours − paper per square (NaN where not run or not reported), seeds per square)."""
    rows = list(dict.fromkeys((r.cell["env"], r.cell["algo"], r.cell["quantile"]) for r in results))
    columns = list(spec.axis_values("srd_multiplier"))
    diff = np.full((len(rows), len(columns)), math.nan)
    seeds = np.zeros((len(rows), len(columns)), dtype=int)
    for res in results:
        i = rows.index((res.cell["env"], res.cell["algo"], res.cell["quantile"]))
        j = columns.index(res.cell["srd_multiplier"])
        seeds[i, j] = res.stats.n
        if res.stats.n and res.reported is not None:
            diff[i, j] = res.stats.mean - res.reported.mean
    return rows, columns, diff, seeds


def outside_ci(res: CellResult, slack: float) -> bool:
    """The paper's mean lies outside our CI widened by ``slack`` points (the cell criterion)."""
    if res.reported is None or res.stats.n < 2 or math.isnan(res.stats.ci_low):
        return False
    return not res.stats.ci_low - slack <= res.reported.mean <= res.stats.ci_high + slack


def write_table1_minus_paper(results: Sequence[CellResult], spec: Spec, path: Path, slack: float) -> Path:
    """Draw the heat map of ``results`` (every cell of Table 1) to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, columns, diff, seeds = difference_grid(results, spec)
    marked = {(r.cell["env"], r.cell["algo"], r.cell["quantile"], r.cell["srd_multiplier"]) for r in results
              if outside_ci(r, slack)}
    cmap = plt.get_cmap("RdBu").with_extremes(bad=NOT_RUN_GREY)
    fig, ax = plt.subplots(figsize=(6.4, 0.27 * len(rows) + 1.6))
    image = ax.imshow(np.ma.masked_invalid(diff), cmap=cmap, vmin=-SPAN, vmax=SPAN, aspect="auto")
    for i in range(len(rows)):
        for j in range(len(columns)):
            if math.isnan(diff[i, j]):
                continue
            text = (f"{round(diff[i, j]):+d}" + ("†" if (*rows[i], columns[j]) in marked else "")
                    + (f" ({seeds[i, j]})" if seeds[i, j] < len(spec.seeds) else ""))
            ax.text(j, i, text, ha="center", va="center", fontsize=7,
                    color="white" if abs(diff[i, j]) > 0.6 * SPAN else "black")
    ax.set_xticks(range(len(columns)), [f"{c:g}" for c in columns])
    ax.set_yticks(range(len(rows)), [_row_label(r) for r in rows], fontsize=7)
    ax.set_xlabel("SRD multiplier")
    ax.set_title("Table 1: ours minus the paper, final success (points)\n"
                 "grey: not run; †: the paper's mean outside our 95 % CI; (n): seeds where fewer than five", fontsize=9)
    fig.colorbar(image, ax=ax, fraction=0.05, pad=0.02, label="ours − paper (points)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, format="png", dpi=120, metadata={"Software": None})
    plt.close(fig)
    tmp.replace(path)
    return path
