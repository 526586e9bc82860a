"""Aggregation on synthetic run folders whose metrics are known: mean, std, CI, IQM by hand."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

import envs
from asrd import runs
from asrd.experiments.results import aggregate, plots, tables
from asrd.experiments.sweeps import grid, store
from asrd.experiments import reproduce
from asrd.experiments.sweeps.spec import load_spec

SPEC = """
artefact: synthetic
title: synthetic table
seeds: [0, 1, 2, 3, 4]
blocks:
  - {env: drawbridge, algo: hac, quantile: [null, 0.1], srd_multiplier: 1}
render: {kind: table, rows: [env, algo, quantile], columns: srd_multiplier}
reported:
  - {env: drawbridge, algo: hac, quantile: null, values: ["10.8 ± 6.7"]}
budgets:
  tiny: {steps: 1000, members_per_process: 1}
"""

# final success per (quantile, seed) in percent; None = the run never finished
FINAL = {None: [0, 10, 20, 30, 100], 0.1: [20, 50, 80, None, None]}


def write_synthetic_run(proc: store.ProcRecord, plan: grid.Plan, final: float | None) -> None:
    """A trainer-like run folder: evaluations every 100 steps, the last two (>= 900) averaging to ``final``."""
    process = next(p for p in plan.processes if p.process_id == proc.process_id)
    cfg = process.resolve()
    runs.write_config(proc.path, cfg.to_dict())
    n_groups = envs.hierarchy_view("drawbridge").n_groups
    rows = []
    target = 0.0 if final is None else final / 100
    for i, step in enumerate(range(100, 1001, 100)):
        # before the last 10% of steps: values that would change the metric if they were counted
        value = 1.0 if step == 800 else 0.0
        if step == 900:
            value = min(1.0, target + 0.1) if target <= 0.9 else target - 0.1
        if step == 1000:
            value = 2 * target - (min(1.0, target + 0.1) if target <= 0.9 else target - 0.1)
        rows.append({"member": 0, "round": i + 1, "env_steps": step, "train_episodes": i + 1,
                     "eval_success": value, "train_success": 0.0, "eval_return": 0.0, "n_subgoals": 1.0,
                     "mean_subgoal_distance": 0.1, "steps_per_s": 1.0, "wall_time_s": float(i),
                     **{f"eps_{j}": 0.1 for j in range(n_groups)}})
    runs.write_metrics(proc.path, rows, n_groups)
    rng = np.random.default_rng(0)
    runs.write_subgoal_part(proc.path, 1, {
        "member": np.zeros(30, np.int16), "env_step": np.linspace(0, 999, 30).astype(np.int64),
        "delta": rng.random((30, 3)).astype(np.float32), "achieved": np.zeros(30, bool),
        "epsilon": np.full((30, n_groups), 0.1, np.float32)})
    if final is not None:
        runs.write_summary(proc.path, {"final_success": [final / 100], "steps": 1000})
        runs.mark_done(proc.path)


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory: pytest.TempPathFactory) -> tuple[grid.Plan, Path]:
    root = tmp_path_factory.mktemp("synthetic")
    spec_path = root / "synthetic.yaml"
    spec_path.write_text(SPEC)
    spec = load_spec(spec_path)
    plan = grid.expand(spec, spec.budget("tiny"))
    sweep = root / "sweep"
    for proc in plan.processes:
        rec = store.write_manifest(sweep, proc, "tiny")
        run = proc.runs[0]
        write_synthetic_run(rec, plan, FINAL[run.member["quantile"]][run.seed])
    return plan, sweep


def by_quantile(results: list[aggregate.CellResult]) -> dict[float | None, aggregate.CellResult]:
    return {r.cell["quantile"]: r for r in results}


def test_final_success_uses_only_last_ten_percent(synthetic: tuple[grid.Plan, Path]) -> None:
    plan, sweep = synthetic
    refs = aggregate.plan_members(plan, sweep)
    assert len(refs) == 8  # two runs unfinished
    got = sorted(round(100 * m.final_success(), 6) for m in refs.values())
    assert got == sorted([0, 10, 20, 30, 100, 20, 50, 80])


def test_five_seed_cell_hand_computed(synthetic: tuple[grid.Plan, Path]) -> None:
    plan, sweep = synthetic
    cell = by_quantile(aggregate.aggregate(plan, sweep))[None]
    s = cell.stats
    assert s.n == 5 and s.seeds == (0, 1, 2, 3, 4)
    assert s.mean == pytest.approx(32.0)
    # population std: sqrt(((0-32)^2 + (10-32)^2 + (20-32)^2 + (30-32)^2 + (100-32)^2) / 5) = sqrt(1256)
    assert s.std == pytest.approx(math.sqrt(1256))
    # IQM: trim one seed at each end -> mean(10, 20, 30)
    assert s.iqm == pytest.approx(20.0)
    # exact bootstrap distribution of the mean: all 5^5 equally likely resamples
    means = np.sort([np.mean(c) for c in itertools.product([0, 10, 20, 30, 100], repeat=5)])
    lo, hi = np.percentile(means, [2.5, 97.5])
    # resample means lie on a lattice of step 2; 10 000 Monte Carlo resamples land within one step
    assert s.ci_low == pytest.approx(lo, abs=2.0)
    assert s.ci_high == pytest.approx(hi, abs=2.0)
    assert cell.reported is not None and cell.reported.mean == 10.8 and cell.reported.std == 6.7


def test_three_seed_cell_hand_computed(synthetic: tuple[grid.Plan, Path]) -> None:
    plan, sweep = synthetic
    cell = by_quantile(aggregate.aggregate(plan, sweep))[0.1]
    s = cell.stats
    assert s.n == 3 and cell.missing_seeds == (3, 4)
    assert s.mean == pytest.approx(50.0)
    assert s.std == pytest.approx(math.sqrt(600))  # (30^2 + 0 + 30^2) / 3
    # with 3 values each extreme resample has probability 1/27 > 2.5%, so the 95% CI is [min, max]
    assert (s.ci_low, s.ci_high) == pytest.approx((20.0, 80.0))
    assert s.iqm == pytest.approx(50.0)


def test_tables_and_figures_render(synthetic: tuple[grid.Plan, Path], tmp_path: Path) -> None:
    plan, sweep = synthetic
    out = reproduce.render(plan, sweep, tmp_path / "out")
    md = (tmp_path / "out" / "table.md").read_text()
    assert "32.0 ± 35.4 (10.8 ± 6.7)" in md
    assert "50.0 ± 24.5 [n=3/5]" in md
    assert "budget 'tiny'" in md and "budget 'tiny'" in (tmp_path / "out" / "table.tex").read_text()
    seeds = (tmp_path / "out" / "seeds.csv").read_text().splitlines()
    assert len(seeds) == 1 + 8
    for name in ("table.md", "table.tex", "cells.csv", "cells.png", "cells.pdf", "curves.png", "curves.pdf"):
        assert (tmp_path / "out" / name).stat().st_size > 0, name
    assert len(out.results) == 2


def test_histogram_phases_and_plot(synthetic: tuple[grid.Plan, Path], tmp_path: Path) -> None:
    plan, sweep = synthetic
    assert plots.phase_of(np.array([0, 332, 333, 334, 666, 667, 999, 1000]), 1000, 3).tolist() == [0, 0, 0, 1, 1, 2, 2, 2]
    refs = aggregate.discover([sweep])
    assert len(refs) == 10
    steps, dist = plots.subgoal_distances(refs[0])
    delta = refs[0].subgoals()["delta"]
    assert dist == pytest.approx(np.sqrt((delta.astype(float) ** 2).sum(axis=1)))
    files = plots.plot_histograms(refs, tmp_path / "h", budget_text="budget tiny")
    assert all(f.stat().st_size > 0 for f in files)


def test_cell_text_marks_missing_seeds() -> None:
    stats = aggregate.summarise([50.0, float("nan")], [0, 1])
    assert stats.n == 1 and math.isnan(stats.ci_low)
    cell = aggregate.CellResult(key=(), cell={}, stats=stats, expected_seeds=(0, 1), reported=None)
    assert tables.cell_text(cell, 2) == "50.0 ± 0.0 [n=1/2]"
