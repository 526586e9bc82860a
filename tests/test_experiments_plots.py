"""Figure numbers: the subgoal-distance statistics of the histogram panels and the table beside
them, the paper's final success drawn on learning curves, and the learner diagnostics of a real run."""

from __future__ import annotations

import csv
import math
import shutil
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from asrd.experiments.results import aggregate, plots, references
from asrd.experiments.sweeps import grid
from asrd.experiments import reproduce
from asrd.experiments.sweeps.spec import Reported, load_spec, parse_spec
from asrd_cli.main import app
from test_experiments_aggregate import SPEC, synthetic  # noqa: F401  (the module fixture)

# The synthetic runs as a histogram figure: same cells and budget, so the same run ids.
HISTOGRAM_SPEC = SPEC.split("render:")[0] + """render: {kind: histograms, panels: algo, compare: quantile}
budgets:
  tiny: {steps: 1000, members_per_process: 1}
"""


def test_phase_distance_stats_by_hand() -> None:
    # 900 steps in 3 phases: [0, 300), [300, 600), [600, 900]
    fixed = [(plots.phase_of(np.array([0, 299, 300, 899]), 900, 3), np.array([1.0, 3.0, 10.0, 100.0])),
             (plots.phase_of(np.array([100, 450]), 900, 3), np.array([2.0, 20.0]))]
    asrd = [(plots.phase_of(np.array([600, 700, 800, 850, 899]), 900, 3), np.array([0.0, 1.0, 2.0, 3.0, 4.0]))]
    got = plots.phase_distance_stats({None: fixed, 0.5: asrd}, 3)
    early, middle, late = got[None]
    # early pools both seeds: 1, 3, 2; the 90th percentile interpolates between 2 and 3
    assert (early.n, early.mean, early.std, early.p90) == pytest.approx((3, 2.0, math.sqrt(2 / 3), 2.8))
    assert (middle.n, middle.mean, middle.std, middle.p90) == pytest.approx((2, 15.0, 5.0, 19.0))
    assert (late.n, late.mean, late.std, late.p90) == pytest.approx((1, 100.0, 0.0, 100.0))
    none_early, none_middle, late = got[0.5]
    assert none_early.n == none_middle.n == 0 and math.isnan(none_early.mean) and math.isnan(none_middle.p90)
    assert (late.n, late.mean, late.std, late.p90) == pytest.approx((5, 2.0, math.sqrt(2), 3.6))


def _distances_by_phase() -> tuple[np.ndarray, np.ndarray]:
    """Phase and distance of one synthetic member's ended subgoals (``write_synthetic_run``)."""
    delta = np.random.default_rng(0).random((30, 3)).astype(np.float32).astype(float)
    steps = np.linspace(0, 999, 30).astype(np.int64)
    return steps * 3 // 1000, np.linalg.norm(delta, axis=1)


def test_render_writes_the_statistics_beside_the_histograms(synthetic: tuple[grid.Plan, Path],  # noqa: F811
                                                            tmp_path: Path) -> None:
    _, sweep = synthetic
    spec_path = tmp_path / "hist.yaml"
    spec_path.write_text(HISTOGRAM_SPEC)
    spec = load_spec(spec_path)
    rendered = reproduce.render(grid.expand(spec, spec.budget("tiny")), sweep, tmp_path / "out")
    md, table = tmp_path / "out" / "histograms_stats.md", tmp_path / "out" / "histograms_stats.csv"
    assert md in rendered.files and table in rendered.files
    rows = list(csv.DictReader(table.open()))
    assert [(r["quantile"], r["phase"]) for r in rows] == [
        (q, ph) for q in ("", "0.1") for ph in ("early", "middle", "late")]
    phase, dist = _distances_by_phase()
    finished = {"": 5, "0.1": 3}  # seeds of each variant that finished
    for r, ph in zip(rows, [0, 1, 2] * 2):
        d = np.tile(dist[phase == ph], finished[r["quantile"]])
        assert r["algo"] == "hac" and int(r["n"]) == d.size
        assert [float(r[k]) for k in ("mean", "std", "p90")] == pytest.approx([d.mean(), d.std(), np.quantile(d, 0.9)])
    early = dist[phase == 0]
    assert f"| HAC | HAC (fixed SRD) | early | {5 * early.size} | {early.mean():.4g} |" in md.read_text()


def test_plot_histograms_writes_the_statistics_beside_out(synthetic: tuple[grid.Plan, Path],  # noqa: F811
                                                          tmp_path: Path) -> None:
    _, sweep = synthetic
    result = CliRunner().invoke(app, ["plot", "histograms", str(sweep), "--out", str(tmp_path / "h.png")])
    assert result.exit_code == 0, result.output
    for name in ("h.png", "h.pdf", "h_stats.md", "h_stats.csv"):
        assert (tmp_path / name).stat().st_size > 0 and f"wrote {tmp_path / name}" in result.output
    rows = list(csv.DictReader((tmp_path / "h_stats.csv").open()))
    assert sum(int(r["n"]) for r in rows) == 10 * 30  # every ended subgoal of every member, finished or not
    (tmp_path / "taken_stats.md").mkdir()
    result = CliRunner().invoke(app, ["plot", "histograms", str(sweep), "--out", str(tmp_path / "taken.png")])
    assert result.exit_code == 2 and "--out" in result.output and "taken_stats.md is a folder" in result.output
    assert not (tmp_path / "taken.png").exists()


def _dashed(fig: plt.Figure) -> list:
    return [line for ax in fig.axes for line in ax.get_lines() if line.get_linestyle() == "--"]


def test_curves_draw_the_paper_value_only_where_it_is_reported(synthetic: tuple[grid.Plan, Path]) -> None:  # noqa: F811
    plan, sweep = synthetic
    refs = list(aggregate.plan_members(plan, sweep).values())
    fig = plots.curves_figure(refs, references=references.reported_cells(plan.spec))
    means = {line.get_label(): line for line in fig.axes[0].get_lines() if line.get_linestyle() == "-"}
    assert set(means) == {"fixed SRD (n=5)", "ASRD q=0.1 (n=3)"}
    (paper,) = _dashed(fig)  # the spec reports the fixed SRD cell only
    assert paper.get_label() == "paper (synthetic): 10.8 ± 6.7"
    assert paper.get_color() == means["fixed SRD (n=5)"].get_color()
    assert list(paper.get_xdata()) == pytest.approx([900, 1000]) and list(paper.get_ydata()) == [10.8, 10.8]
    plt.close(fig)
    fig = plots.curves_figure(refs)
    assert _dashed(fig) == []
    fig.canvas.draw()
    ticks = [t.get_text() for t in fig.axes[0].get_xticklabels()]
    assert "1k" in ticks and "1000" not in ticks, ticks  # the synthetic runs train 1000 env steps
    plt.close(fig)
    wall = plots.curves_figure(refs, x="wall_time_s")
    assert wall.axes[0].get_xlabel() == plots.X_AXES["wall_time_s"]
    plt.close(wall)


def test_each_panel_s_legend_lies_below_it_and_covers_no_curve(synthetic: tuple[grid.Plan, Path]) -> None:  # noqa: F811
    plan, sweep = synthetic
    refs = list(aggregate.plan_members(plan, sweep).values())
    fig = plots.curves_figure(refs, references=references.reported_cells(plan.spec), panels=["quantile"])
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 2
    for ax in panels:
        legend, box = ax.get_legend().get_window_extent(renderer), ax.get_window_extent(renderer)
        below = min(a.get_window_extent(renderer).y0 for a in (ax.xaxis.label, *ax.get_xticklabels()))
        assert legend.y1 < min(box.y0, below) and legend.x0 >= 0 and legend.y0 >= 0  # inside the figure
    plt.close(fig)


def test_env_step_ticks_read_in_thousands_and_millions() -> None:
    assert [plots.step_label(v) for v in (0, 500, 25_000, 200_000, 1_000_000, 1_500_000)] == \
        ["0", "500", "25k", "200k", "1M", "1.5M"]


def _by_cell(finals: dict[references.CellValues, Reported]) -> dict[tuple, tuple[str, float]]:
    """(env, algo, quantile, goal tolerance scale) -> (source, paper mean)."""
    return {(k[0], k[1], k[2], k[5]): (v.source, v.mean) for k, v in finals.items()}


def test_paper_references_of_figures_come_from_the_tables(synthetic: tuple[grid.Plan, Path]) -> None:  # noqa: F811
    figure5 = reproduce.load_artefact("figure5")
    assert _by_cell(reproduce.paper_references(figure5)) == {
        ("platforms", "hac", None, 1.0): ("Table 1", 43.5), ("platforms", "hac", 0.5, 1.0): ("Table 1", 35.1),
        ("platforms", "hits", None, 1.0): ("Table 1", 85.7), ("platforms", "hits", 0.5, 1.0): ("Table 1", 75.7)}
    # Figure 4: only goal tolerance x 1 is a cell of Table 1; no table reports x 0.25 or x 0.1
    assert _by_cell(reproduce.paper_references(reproduce.load_artefact("figure4"))) == {
        ("ur5reacher", "hac", None, 1.0): ("Table 1", 99.8), ("ur5reacher", "hac", 0.1, 1.0): ("Table 1", 99.7),
        ("ur5reacher", "hits", None, 1.0): ("Table 1", 100.0), ("ur5reacher", "hits", 0.1, 1.0): ("Table 1", 100.0)}
    # a spec's own number comes first; a cell it does not report takes Table 1's
    assert _by_cell(reproduce.paper_references(synthetic[0].spec)) == {
        ("drawbridge", "hac", None, 1.0): ("synthetic", 10.8), ("drawbridge", "hac", 0.1, 1.0): ("Table 1", 98.5)}
    # runs trained with other settings are not the paper's cells
    data = yaml.safe_load(figure5.path.read_text())
    data["overrides"] = {"deterministic_subgoal_tests": True}
    assert reproduce.paper_references(parse_spec(data, figure5.path)) == {}


TINY_RUN = {"steps": 6000, "test_frequency": 2, "n_test_episodes": 1, "low.batch_size": 64, "top.batch_size": 32,
            "low.learning_starts": 0, "top.learning_starts": 0}


@pytest.fixture(scope="module")
def learner_runs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Two real Drawbridge HAC runs of one member each: ASRD, then fixed SRD."""
    root = tmp_path_factory.mktemp("learner")
    for quantile in ("0.25", None):
        args = ["train", "--env", "drawbridge", "--algo", "hac", "--seeds", "0", "--quiet", "--out", str(root / str(quantile))]
        result = CliRunner().invoke(app, args + (["--quantile", quantile] if quantile else [])
                                    + [f"--set={k}={v}" for k, v in TINY_RUN.items()])
        assert result.exit_code == 0, result.output
    return [root / "0.25", root / "None"]


def test_the_learner_figure_draws_each_members_learner_rows(learner_runs: list[Path]) -> None:
    refs = aggregate.discover(learner_runs)
    fig = plots.learner_figure(refs)
    by_title = {ax.get_title(): ax for ax in fig.axes}
    top_alpha, low_q = by_title["top level: α (log scale)"], by_title["low level: mean Q(s, a)"]
    for ax, level, column in ((top_alpha, "top", "alpha"), (low_q, "low", "q")):
        lines = sorted((tuple(line.get_ydata()) for line in ax.get_lines()))
        expected = sorted(tuple(r[column] for r in ref.learner() if r["level"] == level and r["grad_steps"] > 0)
                          for ref in refs)
        assert len(lines) == 2 and lines == expected and all(len(y) >= 2 for y in lines)
    plt.close(fig)


def test_plot_learner_filters_members_and_refuses_runs_without_records(learner_runs: list[Path], tmp_path: Path) -> None:
    out = tmp_path / "learner.png"
    paths = [str(p) for p in learner_runs]
    only_fixed = CliRunner().invoke(app, ["plot", "learner", *paths, "--where", "quantile=none", "--out", str(out)])
    assert only_fixed.exit_code == 0, only_fixed.output
    assert out.exists() and out.with_suffix(".pdf").exists()
    none = CliRunner().invoke(app, ["plot", "learner", *paths, "--where", "quantile=0.5", "--out", str(out)])
    assert none.exit_code != 0 and "matching --where" in none.output
    bad = CliRunner().invoke(app, ["plot", "learner", *paths, "--where", "quantile=high", "--out", str(out)])
    assert bad.exit_code != 0 and "--where" in bad.output and len(bad.output.strip().splitlines()) == 1
    old = tmp_path / "old"
    shutil.copytree(learner_runs[1], old)
    (old / "learner.csv").unlink()  # a run trained before asrd wrote learner.csv
    missing = CliRunner().invoke(app, ["plot", "learner", str(old), "--out", str(out)])
    assert missing.exit_code != 0 and "learner.csv: expected learner records" in missing.output
