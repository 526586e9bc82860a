"""Figure numbers: the paper's final success drawn on learning curves."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import pytest
import yaml

from asrd.experiments import aggregate, grid, plots, references, reproduce
from asrd.experiments.spec import Reported, parse_spec
from test_experiments_aggregate import synthetic  # noqa: F401  (the module fixture)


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
    plt.close(fig)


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
