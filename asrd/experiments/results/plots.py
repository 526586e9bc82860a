"""Figures: learning curves (Figure 4 style, with the paper's final success where it is reported),
learner diagnostics (α, Q, TD error and entropy per level), subgoal-distance histograms (Figure 5
style, with a table of their statistics) and a plot of a table's cells. Each figure is saved as PNG and PDF, each
written atomically (a failed write leaves the file as it was); every title states the budget and the number of
seeds.
"""

from __future__ import annotations

import csv
import io
import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402
from matplotlib.transforms import ScaledTranslation  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from asrd.config import ALGOS  # noqa: E402
from asrd.experiments.sweeps import store  # noqa: E402
from asrd.experiments.results.aggregate import CellResult, MemberRef  # noqa: E402
from asrd.experiments.sweeps.budgets import AXES  # noqa: E402
from asrd.experiments.sweeps.progress import steps_text  # noqa: E402
from asrd.experiments.results.references import CellValues  # noqa: E402
from asrd.experiments.sweeps.spec import Reported  # noqa: E402
from asrd.experiments.results.tables import AXIS_TITLES, show  # noqa: E402
from asrd.runs import FINAL_FRACTION, atomic_write, atomic_write_text  # noqa: E402

CURVE_POINTS = 60
X_AXES = {"env_steps": "training env steps (per agent)", "wall_time_s": "wall-clock seconds of training"}
CURVE_RESAMPLES = 2000


def step_label(value: float, _position: Any = None) -> str:
    """An env-step tick: 250000 -> "250k", 1500000 -> "1.5M" (plain digits run together at 200k steps)."""
    if abs(value) >= 1e6:
        return f"{value / 1e6:g}M"
    if abs(value) >= 1e3:
        return f"{value / 1e3:g}k"
    return f"{value:g}"


def _label_steps(ax: plt.Axes, fontsize: float | None = None) -> None:
    ax.set_xlabel(X_AXES["env_steps"], fontsize=fontsize)
    ax.xaxis.set_major_formatter(FuncFormatter(step_label))


def axis_value(ref: MemberRef, axis: str) -> Any:
    if axis == "env":
        return ref.env
    if axis == "algo":
        return ref.algo
    v = ref.member.get(axis)
    if isinstance(v, list):
        return tuple(v)
    return v


def variant_label(axis: str, value: Any, algo: str | None = None) -> str:
    """A readable legend text for one axis value."""
    if axis == "quantile":
        base = show("algo", algo) if algo else ""
        if value is None and algo is not None and algo not in ALGOS:  # a flat agent has no SRD
            return base
        if value is None:
            return f"{base} (fixed SRD)".strip() if base else "fixed SRD"
        return f"{base}+ASRD q={value:g}".strip("+") if base else f"ASRD q={value:g}"
    if axis == "srd_multiplier":
        return f"SRD x{value:g}"
    if axis == "window":
        return f"window {value}"
    if axis == "goal_tolerance_scale":
        return f"goal tolerance x{value:g}"
    return show(axis, value)


def varying_axes(refs: Sequence[MemberRef], axes: Iterable[str] = AXES) -> list[str]:
    """Axes with more than one value; a member without a value (a flat agent's window) does not count,
    except for ``quantile``, where none is the fixed SRD."""
    return [a for a in axes
            if len({repr(axis_value(r, a)) for r in refs if a == "quantile" or axis_value(r, a) is not None}) > 1]


def _group(refs: Sequence[MemberRef], axes: Sequence[str]) -> dict[tuple[Any, ...], list[MemberRef]]:
    out: dict[tuple[Any, ...], list[MemberRef]] = {}
    for r in refs:
        out.setdefault(tuple(axis_value(r, a) for a in axes), []).append(r)
    return out


def _save(fig: plt.Figure, out_base: Path) -> list[Path]:
    """``fig`` as ``out_base``.png and .pdf, each written atomically (``atomic_write``): a write that fails
    (disk full, no permission) leaves the file as it was and raises ``RunFolderError`` naming it."""
    paths = [out_base.with_suffix(".png"), out_base.with_suffix(".pdf")]
    try:
        for p in paths:  # no creation date in the PDF: the same runs render to the same bytes
            atomic_write(p, lambda f, p=p: fig.savefig(f, format=p.suffix[1:], dpi=130, bbox_inches="tight",
                                                       metadata={"CreationDate": None} if p.suffix == ".pdf" else None))
    finally:
        plt.close(fig)
    return paths


def budget_text(refs: Sequence[MemberRef]) -> str:
    """The budget line of a figure's title: the budget names in the sweep manifests of the runs (else
    that they are plain run folders), and their env steps per run."""
    names = set()
    for r in refs:
        if (r.run_dir / store.MANIFEST).exists():
            names.add(store.read_manifest(r.run_dir).get("budget"))
    steps = sorted({r.steps for r in refs})
    step_text = steps_text(steps[0]) if len(steps) == 1 else f"{steps_text(steps[0])}-{steps_text(steps[-1])}"
    known = sorted(n for n in names if n)
    prefix = f"budget {', '.join(known)}" if known else "budget n/a (plain run folders)"
    return f"{prefix}; {step_text} env steps per run"


def _seed_text(refs: Sequence[MemberRef]) -> str:
    groups = _group(refs, [a for a in AXES])
    counts = sorted({len(v) for v in groups.values()})
    n = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return f"{n} seed(s) per line"


def _panel_title(axes: Sequence[str], key: tuple[Any, ...]) -> str:
    return ", ".join(show(a, v) for a, v in zip(axes, key)) or "all runs"


def _line_label(axes: Sequence[str], key: tuple[Any, ...], panel_axes: Sequence[str], panel_key: tuple[Any, ...]) -> str:
    algo = None
    if "algo" in panel_axes:
        algo = panel_key[list(panel_axes).index("algo")]
    elif "algo" in axes:
        algo = key[list(axes).index("algo")]
    parts = []
    for a, v in zip(axes, key):
        if a == "algo" and "quantile" in axes:
            continue
        parts.append(variant_label(a, v, algo if a == "quantile" else None))
    return ", ".join(parts) or "all"


def _band(y: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """95 % percentile-bootstrap band of the mean over seeds (rows), per grid point (columns)."""
    if y.shape[0] < 2:
        return None
    if np.all(np.ptp(y, axis=0) == 0):
        return y[0], y[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = stats.bootstrap((y,), np.mean, axis=0, confidence_level=0.95, n_resamples=CURVE_RESAMPLES,
                              method="percentile", vectorized=True, random_state=np.random.default_rng(0))
    low, high = np.asarray(res.confidence_interval.low), np.asarray(res.confidence_interval.high)
    flat = np.ptp(y, axis=0) == 0
    low[flat], high[flat] = y[0, flat], y[0, flat]
    return low, high


def paper_reference(refs: Sequence[MemberRef], references: Mapping[CellValues, Reported]) -> Reported | None:
    """The paper's final success of the one cell all ``refs`` belong to; None if they span several cells
    or the paper reports none for theirs."""
    cells = {tuple(axis_value(r, a) for a in AXES) for r in refs}
    return references.get(cells.pop()) if len(cells) == 1 else None


LEGEND_FONTSIZE = 7
LEGEND_GAP_PT = 32  # from the bottom of a panel to its legend: room for the tick labels and the x label
LEGEND_WIDTH_CHARS = 74  # about as many characters of 7 pt text as a 5.2 inch panel holds in a row


def _legend_columns(labels: Sequence[str]) -> int:
    """As many legend columns (1 to 3) as fit the width of a panel with its longest label."""
    longest = max((len(t) for t in labels), default=0)
    return max(1, min(3, LEGEND_WIDTH_CHARS // (longest + 6)))


def _legend_below(ax: plt.Axes) -> int:
    """The legend of ``ax`` under its x label, where it covers no curve; returns its number of rows."""
    handles, labels = ax.get_legend_handles_labels()
    if not labels:
        return 0
    ncol = _legend_columns(labels)
    anchor = ax.transAxes + ScaledTranslation(0, -LEGEND_GAP_PT / 72, ax.figure.dpi_scale_trans)
    ax.legend(handles, labels, fontsize=LEGEND_FONTSIZE, loc="upper center", bbox_to_anchor=(0.5, 0),
              bbox_transform=anchor, ncol=ncol)
    return math.ceil(len(labels) / ncol)


def _legend_height(rows: int) -> float:
    """Inches a panel row grows by to hold a legend of ``rows`` rows below its panels."""
    return 0.0 if rows == 0 else 0.3 + rows * LEGEND_FONTSIZE * 1.5 / 72


Line = tuple[str, Sequence[MemberRef], Reported | None]  # label, members, the paper's final success or None
Panel = tuple[str, Sequence[Line]]                         # title, its lines


def curves_figure(refs: Sequence[MemberRef], title: str = "Success rate vs env steps", budget_text: str = "",
                  panels: Sequence[str] | None = None, lines: Sequence[str] | None = None, x: str = "env_steps",
                  references: Mapping[CellValues, Reported] | None = None) -> plt.Figure:
    """Eval success (%) vs env steps (or another ``X_AXES`` column): mean over seeds and a 95 % bootstrap
    CI band, one line per variant.

    With ``references`` (``asrd.experiments.results.references.paper_finals``), a line whose cell has the
    paper's final success gets it as a dashed horizontal line in its colour over the last 10 % of its
    x range: the window the paper's metric averages when x is env steps. Each panel's legend stands
    under it (``_legend_below``), where it covers no curve; the figure grows by its height.
    """
    if not refs:
        raise ValueError("no runs to plot")
    vary = varying_axes(refs)
    panel_axes = list(panels) if panels is not None else [a for a in ("env", "algo") if a in vary]
    line_axes = list(lines) if lines is not None else [a for a in vary if a not in panel_axes]
    drawn: list[Panel] = [
        (_panel_title(panel_axes, pkey),
         [(_line_label(line_axes, lkey, panel_axes, pkey), lrefs, paper_reference(lrefs, references or {}))
          for lkey, lrefs in _group(prefs, line_axes).items()])
        for pkey, prefs in _group(refs, panel_axes).items()]
    return labelled_curves_figure(drawn, f"{title}. {budget_text + '; ' if budget_text else ''}{_seed_text(refs)}", x)


def labelled_curves_figure(panels: Sequence[Panel], title: str, x: str = "env_steps",
                           colour_by_label: bool = False) -> plt.Figure:
    """``curves_figure`` for lines grouped and labelled by the caller: one panel per (title, lines), one
    line per (label, members, the paper's final success or None), up to four panels a row. Each panel
    takes its colours from the default cycle in line order; with ``colour_by_label``, a label has one
    colour in every panel instead (the cycle in the order labels first appear). The suptitle is
    ``title`` and what the lines and bands are."""
    if not panels:
        raise ValueError("no panels to plot")
    labels = list(dict.fromkeys(label for _, panel_lines in panels for label, _, _ in panel_lines))
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colour = {label: {"color": cycle[i % len(cycle)]} if colour_by_label else {} for i, label in enumerate(labels)}
    n = len(panels)
    ncols = min(n, 4)
    nrows = math.ceil(n / ncols)
    fig, axs = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 3.8 * nrows), squeeze=False)
    drawn_paper = False
    legend_rows = 0
    for ax, (panel_title, panel_lines) in zip(axs.flat, panels):
        for base_label, lrefs, paper in panel_lines:
            series = []
            for r in lrefs:
                rows = sorted(r.metrics(), key=lambda row: row[x])
                if rows:
                    series.append((np.array([row[x] for row in rows]),
                                   100.0 * np.array([row["eval_success"] for row in rows])))
            if not series:
                continue
            label = base_label + f" (n={len(series)})"
            lo = max(s[0][0] for s in series)
            hi = min(s[0][-1] for s in series)
            if hi <= lo:
                xs = np.array([hi])
            else:
                xs = np.linspace(lo, hi, CURVE_POINTS)
            y = np.stack([np.interp(xs, sx, sy) for sx, sy in series])
            mean = y.mean(axis=0)
            (line,) = ax.plot(xs, mean, marker="o" if len(xs) == 1 else None, label=label, **colour[base_label])
            band = _band(y)
            if band is not None and len(xs) > 1:
                ax.fill_between(xs, band[0], band[1], color=line.get_color(), alpha=0.2, linewidth=0)
            elif band is not None:
                ax.errorbar(xs, mean, yerr=[mean - band[0], band[1] - mean], color=line.get_color(), capsize=3)
            if paper is not None:
                ax.plot([(1 - FINAL_FRACTION) * xs[-1], xs[-1]], [paper.mean] * 2, linestyle="--",
                        color=line.get_color(), label=f"paper ({paper.source}): {paper.text()}")
                drawn_paper = True
        ax.set_title(panel_title)
        if x == "env_steps":
            _label_steps(ax)
        else:
            ax.set_xlabel(X_AXES[x])
        ax.set_ylabel("eval success rate (%)")
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
        legend_rows = max(legend_rows, _legend_below(ax))
    for ax in list(axs.flat)[n:]:
        ax.set_visible(False)
    fig.set_size_inches(5.2 * ncols, (3.8 + _legend_height(legend_rows)) * nrows)
    paper_text = "; dashed = the paper's final success (last 10% of steps)" if drawn_paper else ""
    fig.suptitle(_wrap(f"{title}; line = mean over seeds, band = 95% bootstrap CI{paper_text}", 110 * ncols // 2 + 40),
                 fontsize=9)
    fig.tight_layout()
    return fig


def plot_labelled_curves(panels: Sequence[Panel], out_base: Path, title: str, x: str = "env_steps",
                         colour_by_label: bool = False) -> list[Path]:
    """``labelled_curves_figure`` saved as ``out_base``.png and .pdf."""
    return _save(labelled_curves_figure(panels, title, x, colour_by_label), out_base)


def plot_curves(refs: Sequence[MemberRef], out_base: Path, title: str = "Success rate vs env steps",
                budget_text: str = "", panels: Sequence[str] | None = None, lines: Sequence[str] | None = None,
                x: str = "env_steps", references: Mapping[CellValues, Reported] | None = None) -> list[Path]:
    """``curves_figure`` saved as ``out_base``.png and .pdf."""
    return _save(curves_figure(refs, title, budget_text, panels, lines, x, references), out_base)


# learner panels: (column, y label); "entropy" is −log π(ã|s)
LEARNER_PANELS = (("eval_success", "eval success rate (%)"), ("alpha", "α (log scale)"), ("q", "mean Q(s, a)"),
                  ("td_rms", "RMS TD error"), ("entropy", "−mean log π(ã|s)"))


def _learner_series(ref: MemberRef, level: str, column: str) -> tuple[np.ndarray, np.ndarray]:
    """(env steps, values) of one member: eval success (%) from metrics.csv, the others from learner.csv
    (rows of a level that took no gradient step are left out)."""
    if column == "eval_success":
        rows = ref.metrics()
        return (np.array([r["env_steps"] for r in rows]), 100.0 * np.array([r["eval_success"] for r in rows]))
    rows = [r for r in ref.learner() if r["level"] == level and r["grad_steps"] > 0]
    values = [-r["log_prob"] if column == "entropy" else r[column] for r in rows]
    return np.array([r["env_steps"] for r in rows]), np.array(values)


def learner_figure(refs: Sequence[MemberRef], title: str = "Learner diagnostics", budget_text: str = "") -> plt.Figure:
    """Per level (rows: top, low), each member's eval success and the means of its gradient steps
    between evaluations (``learner.csv``): α, Q(s, a), RMS TD error and −log π(ã|s). One thin line per
    member, one colour per variant, so a collapse shows at the env step where it happens in each seed."""
    if not refs:
        raise ValueError("no runs to plot")
    if not any(r.learner() for r in refs):
        raise ValueError("the runs have no learner.csv (written by asrd runs trained after it existed)")
    line_axes = varying_axes(refs)
    groups = _group(refs, line_axes)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axs = plt.subplots(2, len(LEARNER_PANELS), figsize=(4.2 * len(LEARNER_PANELS), 6.6), squeeze=False)
    for row, level in enumerate(("top", "low")):
        for col, (column, ylabel) in enumerate(LEARNER_PANELS):
            ax = axs[row, col]
            if column == "eval_success" and row == 1:
                ax.set_visible(False)
                continue
            for g, (key, members) in enumerate(groups.items()):
                colour = colours[g % len(colours)]
                for n, ref in enumerate(members):
                    x, y = _learner_series(ref, level, column)
                    if len(x):
                        ax.plot(x, y, color=colour, linewidth=0.8, alpha=0.8,
                                label=f"{_line_label(line_axes, key, (), ())} (n={len(members)})" if n == 0 else None)
            if column == "alpha":
                ax.set_yscale("log")
            ax.set_title(f"{'both levels' if column == 'eval_success' else level + ' level'}: {ylabel}", fontsize=9)
            _label_steps(ax, fontsize=8)
            ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=7, loc="best")
    fig.suptitle(_wrap(f"{title}. {budget_text + '; ' if budget_text else ''}{_seed_text(refs)}; one line per "
                       f"member; learner values are means over the gradient steps between two evaluations", 200),
                 fontsize=9)
    fig.tight_layout()
    return fig


def plot_learner(refs: Sequence[MemberRef], out_base: Path, title: str = "Learner diagnostics",
                 budget_text: str = "") -> list[Path]:
    """``learner_figure`` saved as ``out_base``.png and .pdf."""
    return _save(learner_figure(refs, title, budget_text), out_base)


def subgoal_distances(ref: MemberRef) -> tuple[np.ndarray, np.ndarray]:
    """(env step, l2 norm of the achieved − subgoal vector) of every ended subgoal of a member."""
    data = ref.subgoals()
    delta = np.asarray(data["delta"], dtype=float)
    if delta.size == 0:
        return np.zeros(0), np.zeros(0)
    return np.asarray(data["env_step"], dtype=float), np.linalg.norm(delta.reshape(len(delta), -1), axis=1)


def phase_of(env_step: np.ndarray, total_steps: int, phases: int) -> np.ndarray:
    """Index of the equal training phase (by env steps) each record falls in: 0 .. phases-1."""
    return np.clip((env_step * phases // max(total_steps, 1)).astype(int), 0, phases - 1)


@dataclass(frozen=True)
class DistanceStats:
    """Number, mean, population std and 90th percentile of a sample of subgoal distances (NaN if empty)."""

    n: int
    mean: float
    std: float
    p90: float


def _phase_sample(seeds: Sequence[tuple[np.ndarray, np.ndarray]], phase: int) -> np.ndarray:
    """The distances of one phase, pooled over seeds (each an array of phase indices and one of distances)."""
    return np.concatenate([dist[p == phase] for p, dist in seeds] or [np.zeros(0)])


def phase_distance_stats(samples: Mapping[Any, Sequence[tuple[np.ndarray, np.ndarray]]],
                         phases: int) -> dict[Any, list[DistanceStats]]:
    """Per variant and training phase: n, mean, population std and 90th percentile (linear
    interpolation) of the distance to the subgoal at the end of each high-level action.

    ``samples[variant]`` holds, per seed, the phase index (``phase_of``) and the distance
    (``subgoal_distances``) of each of its ended subgoals. A phase's statistics pool the ended
    subgoals of that phase over the variant's seeds: the samples its histogram shows.
    """
    return {variant: [_distance_stats(_phase_sample(seeds, phase)) for phase in range(phases)]
            for variant, seeds in samples.items()}


def _distance_stats(d: np.ndarray) -> DistanceStats:
    if d.size == 0:
        return DistanceStats(0, math.nan, math.nan, math.nan)
    return DistanceStats(d.size, float(d.mean()), float(d.std()), float(np.quantile(d, 0.9)))


def stats_files(out_base: Path) -> tuple[Path, Path]:
    """The statistics table ``plot_histograms`` writes beside its figure: ``<out_base>_stats.md`` and ``.csv``."""
    return out_base.with_name(out_base.name + "_stats.md"), out_base.with_name(out_base.name + "_stats.csv")


StatsRow = tuple[tuple[Any, ...], str, str, DistanceStats]  # axis values, variant label, phase name, statistics


def _write_stats(rows: Sequence[StatsRow], axes: Sequence[str], out_base: Path, title: str,
                 budget_text: str) -> list[Path]:
    """The rows of ``plot_histograms``'s statistics as Markdown (for REPORT.md) and CSV (every axis value)."""
    md_path, csv_path = stats_files(out_base)
    panel_axes = axes[:-1]
    lines = [f"# {title}: mean, std and 90th percentile per training phase", "",
             *([f"{budget_text}.", ""] if budget_text else []),
             "Distance to the subgoal at the end of each high-level action (l2 norm of achieved - subgoal), pooled "
             "over the ended subgoals of every seed in the phase (the samples of the histogram); n = number of "
             "ended subgoals, std = population std, p90 = 90th percentile.", "",
             "| " + " | ".join([AXIS_TITLES.get(a, a) for a in panel_axes] + ["variant", "phase", "n", "mean", "std",
                                                                            "p90"]) + " |",
             "|" + "---|" * (len(panel_axes) + 6)]
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(list(axes) + ["variant", "phase", "n", "mean", "std", "p90"])
    for values, variant, phase, st in rows:
        numbers = [f"{v:.4g}" if st.n else "—" for v in (st.mean, st.std, st.p90)]
        lines.append("| " + " | ".join([show(a, v) for a, v in zip(panel_axes, values)] + [variant, phase, str(st.n)]
                                       + numbers) + " |")
        w.writerow(list(values) + [variant, phase, st.n, st.mean, st.std, st.p90])
    atomic_write_text(md_path, "\n".join(lines) + "\n")  # it makes the folder
    atomic_write_text(csv_path, buf.getvalue())
    return [md_path, csv_path]


def plot_histograms(refs: Sequence[MemberRef], out_base: Path, title: str = "Distance to the subgoal",
                    budget_text: str = "", panels: str | None = None, compare: str = "quantile",
                    phases: int = 3) -> list[Path]:
    """Normalised histograms of the subgoal distance, one row per training phase (Figure 5 style).

    Each legend gives the variant's mean, std and 90th percentile in that phase
    (``phase_distance_stats``); the same numbers are written beside the figure (``stats_files``).
    """
    if not refs:
        raise ValueError("no runs to plot")
    if panels is None:
        vary = [a for a in varying_axes(refs) if a != compare]
        panel_axes = vary
    else:
        panel_axes = [panels]
    by_panel = _group(refs, panel_axes)
    ncols = len(by_panel)
    fig, axs = plt.subplots(phases, ncols, figsize=(5.0 * ncols, 2.6 * phases), squeeze=False)
    names = ["early", "middle", "late"] if phases == 3 else [f"phase {i + 1}" for i in range(phases)]
    rows: list[StatsRow] = []
    for col, (pkey, prefs) in enumerate(by_panel.items()):
        pooled: dict[Any, list[tuple[np.ndarray, np.ndarray]]] = {}
        for r in prefs:
            steps, dist = subgoal_distances(r)
            pooled.setdefault(axis_value(r, compare), []).append((phase_of(steps, r.steps, phases), dist))
        stats_by_variant = phase_distance_stats(pooled, phases)
        every = np.concatenate([d for v in pooled.values() for _, d in v] or [np.zeros(0)])
        hi = float(np.quantile(every, 0.99)) if every.size else 1.0
        bins = np.linspace(0.0, hi if hi > 0 else 1.0, 40)
        algo = pkey[panel_axes.index("algo")] if "algo" in panel_axes else None
        rows += [(pkey + (value,), variant_label(compare, value, algo), names[ph], st)
                 for value, per_phase in stats_by_variant.items() for ph, st in enumerate(per_phase)]
        for ph in range(phases):
            ax = axs[ph][col]
            for value, items in pooled.items():
                d = _phase_sample(items, ph)
                st = stats_by_variant[value][ph]
                label = f"{variant_label(compare, value, algo)} (n={len(items)}, {d.size} subgoals)"
                if d.size:
                    ax.hist(np.clip(d, 0, bins[-1]), bins=bins, density=True, histtype="stepfilled", alpha=0.45,
                            label=f"{label}\nmean {st.mean:.3g}, std {st.std:.3g}, p90 {st.p90:.3g}")
                else:
                    ax.plot([], [], label=label + " - none")
            ax.set_title(f"{_panel_title(panel_axes, pkey)}: {names[ph]} third of training", fontsize=9)
            ax.set_xlabel("distance to subgoal at end of HL action (l2 norm, subgoal units)", fontsize=8)
            ax.set_ylabel("density (normalised)", fontsize=8)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(_wrap(f"{title}. {budget_text + '; ' if budget_text else ''}{len(refs)} runs, "
                       f"{_seed_text(refs)}; phases split by training env steps", 60 * ncols + 20), fontsize=9)
    fig.tight_layout()
    return _save(fig, out_base) + _write_stats(rows, panel_axes + [compare], out_base, title, budget_text)


def plot_table_cells(results: Sequence[CellResult], rows_axes: Sequence[str], column: str, out_base: Path,
                     title: str, budget_text: str, n_seeds: int) -> list[Path]:
    """Final success (mean ± std over seeds) against the table's column axis; paper values hollow.

    One panel per value of all row axes but the last (e.g. env x algorithm for Table 1), one line
    per value of the last row axis (e.g. the quantile order).
    """
    rows_axes = list(rows_axes)
    panel_axes = rows_axes[:-1] if len(rows_axes) > 1 else []
    line_axes = rows_axes[-1:]
    panels: dict[tuple[Any, ...], list[CellResult]] = {}
    for r in results:
        panels.setdefault(tuple(r.cell[a] for a in panel_axes), []).append(r)
    n = max(len(panels), 1)
    ncols = min(n, 4)
    nrows = math.ceil(n / ncols)
    fig, axs = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.3 * nrows + 0.8), squeeze=False)
    cols: list[Any] = []
    for r in results:
        if r.cell[column] not in cols:
            cols.append(r.cell[column])
    xpos = {c: i for i, c in enumerate(cols)}
    handles: dict[str, Any] = {}
    for ax, (pkey, cells) in zip(axs.flat, panels.items()):
        lines: dict[tuple[Any, ...], list[CellResult]] = {}
        for r in cells:
            lines.setdefault(tuple(r.cell[a] for a in line_axes), []).append(r)
        for i, (lkey, lcells) in enumerate(lines.items()):
            lcells = sorted(lcells, key=lambda r: xpos[r.cell[column]])
            x = np.array([xpos[r.cell[column]] for r in lcells]) + (i - (len(lines) - 1) / 2) * 0.06
            m = np.array([r.stats.mean for r in lcells])
            s = np.array([r.stats.std for r in lcells])
            label = ", ".join(variant_label(a, v) for a, v in zip(line_axes, lkey))
            color = f"C{i}"
            eb = ax.errorbar(x, m, yerr=s, marker="o", capsize=3, color=color, label=label)
            handles.setdefault(label, eb)
            paper = [(xx, r.reported.mean) for xx, r in zip(x, lcells) if r.reported is not None]
            if paper:
                (pl,) = ax.plot([p[0] for p in paper], [p[1] for p in paper], linestyle="--", marker="o",
                                markerfacecolor="none", color=color, alpha=0.6)
                handles.setdefault("paper (dashed, hollow)", pl)
        ax.set_xticks(range(len(cols)), [show(column, c) for c in cols])
        ax.set_xlabel(AXIS_TITLES.get(column, column))
        ax.set_ylabel("final success rate (%)")
        ax.set_ylim(-3, 103)
        ax.set_title(_panel_title(panel_axes, pkey), fontsize=10)
        ax.grid(alpha=0.3)
    for ax in list(axs.flat)[n:]:
        ax.set_visible(False)
    fig.legend(list(handles.values()), list(handles.keys()), loc="lower center", ncol=min(len(handles), 6),
               fontsize=8, frameon=False)
    fig.suptitle(_wrap(f"{title}. Ours: mean ± std over {n_seeds} seed(s) per point. {budget_text}"), fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return _save(fig, out_base)


def _wrap(text: str, width: int = 150) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))
