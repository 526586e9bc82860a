"""Claims and verdicts (``paper/claims.yaml``, ``asrd report``) on hand-built data with known answers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd import runs
from asrd.experiments.results import aggregate
from asrd.experiments.report import claims as claims_mod, build as report
from asrd.experiments.results.significance import difference_ci
from asrd.experiments.sweeps import grid
from asrd.experiments.sweeps.spec import cell_key, load_spec
from asrd_cli.main import app
from test_experiments_aggregate import FINAL, synthetic  # noqa: F401  (the module fixture)
from test_significance import brute_force_p

ROOT = Path(__file__).resolve().parents[1]


def test_verdict_rules() -> None:
    assert claims_mod.compare(np.array([3.0, 4, 5]), np.array([0.0, 1, 2]), 0.05).verdict == "reproduced"
    assert claims_mod.compare(np.array([3.0, 4, 5]), np.array([0.0, 1, 2]), 0.01).verdict == "partly"
    assert claims_mod.compare(np.array([0.0, 1]), np.array([3.0, 4]), 0.05).verdict == "not reproduced"
    assert claims_mod.compare(np.array([]), np.array([3.0]), 0.05).verdict == "not run"
    assert claims_mod.combine(["reproduced", "not run"]) == "reproduced"
    assert claims_mod.combine(["reproduced", "not reproduced"]) == "partly"
    assert claims_mod.combine(["not reproduced", "not reproduced"]) == "not reproduced"
    assert claims_mod.combine(["not run"]) == "not run"


def _claim(**kw) -> claims_mod.Claim:
    return claims_mod.Claim(id="X", hypothesis="H1", text="t", artefact="synthetic", budget="tiny", **kw)


def test_claims_on_synthetic_runs(synthetic) -> None:  # noqa: F811
    plan, sweep = synthetic
    found = aggregate.plan_members(plan, sweep)
    asrd_cell, fixed_cell = {"quantile": 0.1}, {"quantile": None}
    res = claims_mod.evaluate(_claim(larger=claims_mod.Side((asrd_cell,)), smaller=claims_mod.Side((fixed_cell,))),
                              plan, found, 0.05)
    (comp,) = res.comparisons
    assert sorted(comp.larger) == pytest.approx([20, 50, 80]) and sorted(comp.smaller) == pytest.approx(FINAL[None])
    assert comp.p == pytest.approx(brute_force_p([20.0, 50, 80], [0.0, 10, 20, 30, 100]))
    assert res.verdict == ("reproduced" if comp.p <= 0.05 else "partly")
    # seed-matched difference (q = 0.1 minus fixed): seeds 0, 1, 2 only
    diff = claims_mod.side_values(plan, found, claims_mod.Side((asrd_cell, fixed_cell)), "final_success", None)
    assert sorted(diff) == pytest.approx([20.0, 40.0, 60.0])
    at_least = claims_mod.evaluate(_claim(at_least=30.0, at_least_cells=(fixed_cell, asrd_cell)), plan, found, 0.05)
    assert at_least.at_least_means == pytest.approx((32.0, 50.0)) and at_least.verdict == "reproduced"
    missing = claims_mod.evaluate(_claim(larger=claims_mod.Side(({"quantile": 0.5},)),
                                         smaller=claims_mod.Side((fixed_cell,))), plan, found, 0.05)
    assert missing.verdict == "not run"


def test_bad_claims_file_is_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "claims.yaml"
    bad.write_text("hypotheses: {H1: x}\nclaims:\n  - {id: a, hypothesis: H1, text: t, artefact: table1, budget: paper,"
                   " metric: accuracy, larger: {quantile: 0.1}, smaller: {quantile: null}}\n")
    result = CliRunner().invoke(app, ["report", "--claims", str(bad), "--out", str(tmp_path / "R.md")])
    assert result.exit_code == 2
    line = result.output.strip()
    assert "\n" not in line and "claims[0].metric" in line and "accuracy" in line
    assert not (tmp_path / "R.md").exists()


def test_granularity_check() -> None:
    assert report.achievable(0.1, 0.0, [50] * 5) is False  # 1/50 = 2 % is the smallest non-zero rate
    assert report.achievable(2.0, 0.0, [50] * 5) is True
    assert report.achievable(0.4, 0.8, [50] * 5) is True  # one seed at 2 %, four at 0
    assert report.achievable(50.0, 30.0, [50] * 5) is None  # a wide std decides nothing


def test_granularity_table_shows_a_shared_cell_once_from_its_most_runs(synthetic) -> None:  # noqa: F811
    import dataclasses

    from asrd.experiments.sweeps.spec import Reported

    plan, sweep = synthetic
    fixed = next(r for r in aggregate.aggregate(plan, sweep) if r.cell["quantile"] is None)  # 5 seeds
    all_seeds = dataclasses.replace(fixed, reported=Reported(32.0, 1.0))
    # the same cell under another budget with 3 of the seeds (told apart here by its paper std)
    three_seeds = dataclasses.replace(fixed, reported=Reported(32.0, 1.5), members=fixed.members[:3])

    def rows(*blocks: list[aggregate.CellResult]) -> list[str]:
        lines = report.metric_section([report.TableBlock("synthetic", f"b{i}", plan, list(rs))
                                       for i, rs in enumerate(blocks)])
        return [ln.split("|")[2].strip() for ln in lines if ln.startswith("| ") and "32.0 ±" in ln]

    assert rows([three_seeds], [all_seeds]) == rows([all_seeds], [three_seeds]) == ["32.0 ± 1.0"]
    assert rows([three_seeds]) == ["32.0 ± 1.5"]


def test_cells_outside_the_ci_are_read_phase_by_phase_beside_their_fixed_srd_cell(synthetic) -> None:  # noqa: F811
    import dataclasses

    from asrd.experiments.sweeps.spec import Reported

    plan, sweep = synthetic
    results = aggregate.aggregate(plan, sweep)
    block = report.TableBlock("synthetic", "tiny", plan, results)
    assert report.outside_section([block], 1.0)[-2] == "No cell with committed runs has the paper's mean outside our CI."
    # the ASRD cell (seeds 0-2 finished: 20, 50, 80 %) against a paper mean far outside its CI
    moved = [dataclasses.replace(r, reported=Reported(99.0, 1.0)) if r.cell["quantile"] == 0.1 else r for r in results]
    lines = report.outside_section([report.TableBlock("synthetic", "tiny", plan, moved)], 1.0)
    headings = [ln for ln in lines if ln.startswith("### ")]
    assert len(headings) == 1 and "q = 0.1" in headings[0] and "paper 99.0 ± 1.0, ours 50.0 ± 24.5" in headings[0]
    seed_rows = [ln for ln in lines if ln.startswith("| seed ")]
    assert [ln.split("|")[1].strip() for ln in seed_rows] == ["seed 0", "seed 1", "seed 2"]
    # the paper's window (last 10 %: steps 900 and 1000) reproduces each seed's final success
    assert [float(ln.split("|")[3]) for ln in seed_rows] == [20.0, 50.0, 80.0]
    # the ASRD cell's phases, then its fixed-SRD counterpart's (5 seeds), five phases each
    assert "q = 0.1 (3 seeds):" in "\n".join(lines) and "fixed SRD (5 seeds):" in "\n".join(lines)
    assert sum(ln.startswith("| 0–200 |") for ln in lines) == 2
    assert not any(ln.startswith("Its learner") for ln in lines)  # these runs have no learner.csv
    # with learner records in the ASRD cell's runs, its learner table follows its phases: top and low per phase
    asrd_runs = [m.run_dir for r in moved if r.cell["quantile"] == 0.1 for m in r.members]
    try:
        for run_dir in asrd_runs:
            runs.write_learner(run_dir, [{"member": 0, "env_steps": 100, "level": level, "grad_steps": 5, "alpha": 0.5,
                                          "q": -3.0, "target": -3.5, "td_rms": 1.0, "log_prob": 2.0}
                                         for level in ("top", "low")])
        lines = report.outside_section([report.TableBlock("synthetic", "tiny", plan, moved)], 1.0)
        at = lines.index("Its learner (`learner.csv`, mean over seeds):")
        assert any(ln.endswith("q = 0.1 (3 seeds):") for ln in lines[:at])
        assert any(ln.endswith("fixed SRD (5 seeds):") for ln in lines[at:])
        assert lines[at + 4].startswith("| 0–200 | top | 15 | 0.500 | -3.00 | -3.50 | 1.00 | 2.00 |")
        assert sum(ln.startswith("Its learner") for ln in lines) == 1
    finally:
        for run_dir in asrd_runs:
            (run_dir / "learner.csv").unlink(missing_ok=True)


def test_a_fixed_srd_cell_beside_two_cells_outside_the_ci_has_its_tables_once(synthetic) -> None:  # noqa: F811
    """Two ASRD cells outside the CI (here the same cell under two budgets, one with fewer seeds; in
    REPORT.md Drawbridge HAC q = 0.1 and q = 0.25 at m 0.25) beside the same fixed-SRD runs: the
    fixed SRD's phase tables are printed under the first, and the second points to them."""
    import dataclasses

    from asrd.experiments.sweeps.spec import Reported

    plan, sweep = synthetic
    results = aggregate.aggregate(plan, sweep)

    def moved(n_seeds: int) -> list[aggregate.CellResult]:
        out = []
        for r in results:
            if r.cell["quantile"] == 0.1:
                kept = r.members[:n_seeds]
                r = dataclasses.replace(r, members=kept, reported=Reported(99.0, 1.0), stats=aggregate.summarise(
                    [v for v in r.stats.values[:n_seeds]], [m.member["seed"] for m in kept]))
            out.append(r)
        return out

    lines = report.outside_section([report.TableBlock("synthetic", "tiny", plan, moved(3)),
                                    report.TableBlock("synthetic", "fewer", plan, moved(2))], 1.0)
    assert sum(ln.startswith("### ") for ln in lines) == 2  # two run sets of the ASRD cell: two sections
    assert sum(ln.endswith("q = 0.1 (3 seeds):") for ln in lines) == sum(ln.endswith("q = 0.1 (2 seeds):")
                                                                          for ln in lines) == 1
    fixed = [ln for ln in lines if "fixed SRD (5 seeds)" in ln]
    assert fixed[0].endswith("fixed SRD (5 seeds):")
    assert len(fixed) == 2 and fixed[1].endswith("its tables are under Drawbridge HAC q = 0.1 (synthetic), above.")
    assert sum(ln.startswith("| 0–200 |") for ln in lines) == 3  # q = 0.1 with 3 seeds, fixed SRD, q = 0.1 with 2


def test_findings_are_read_per_hypothesis(tmp_path: Path) -> None:
    assert report.read_findings(tmp_path / "missing.md") == {}
    path = tmp_path / "findings.md"
    path.write_text("# Findings\n\nintro, not under a hypothesis\n\n## H1: robustness\n\nThe window moves it.\n\n"
                    "- a list item\n\n## H2\n\n## H0\nPrecise goals.\n")
    assert report.read_findings(path) == {"H1": "The window moves it.\n\n- a list item", "H0": "Precise goals."}


def test_final_success_beside_the_lower_level_s_subgoals_per_cell(synthetic) -> None:  # noqa: F811
    plan, sweep = synthetic
    block = report.TableBlock("synthetic", "tiny", plan, aggregate.aggregate(plan, sweep))
    assert report.reach_section([block])[-2] == "No table has 5 cells with results yet."
    lines = report.reach_section([block], min_cells=2)
    # the synthetic lower level never reaches a subgoal: no rank correlation to compute
    assert any(ln.startswith("### synthetic, budget `tiny`: ρ undefined") for ln in lines)
    rows = [ln for ln in lines if ln.startswith("| Drawbridge HAC")]
    assert [ln.split("|")[2].strip() for ln in rows] == ["32.0", "50.0"]  # fixed SRD, q = 0.1: mean final success
    assert all(ln.split("|")[3].strip() == "0.0" for ln in rows)
    # every member's record: 30 random deltas in [0, 1) at steps linspace(0, 999), ε = 0.1 in each dimension
    delta, steps = np.random.default_rng(0).random((30, 3)), np.linspace(0, 999, 30).astype(int)
    within = 100 * (delta[steps >= 800] < 0.1).mean(axis=0)
    assert all(ln.split("|")[4].strip() == ", ".join(f"{w:.1f}" for w in within) for ln in rows)
    # 30 ended subgoals per member over 1000 steps: 6 in the last fifth, 200 / 6 steps each
    assert all(ln.split("|")[5].strip() == f"{200 / 6:.0f}" for ln in rows)


# ----------------------------------------------------------------------------- the amended claims (issue 31)

def test_a_difference_below_the_negligible_threshold_is_named_apart_from_partly() -> None:
    larger, smaller = np.array([50.5, 50.5, 50.6]), np.array([50.0, 50.0, 50.1])  # +0.5 points, p = 1/20
    assert claims_mod.compare(larger, smaller, 0.01, negligible=1.0).verdict == "negligible"
    assert claims_mod.compare(larger, smaller, 0.01, negligible=0.1).verdict == "partly"
    assert claims_mod.compare(larger, smaller, 0.05, negligible=1.0).verdict == "reproduced"  # significant wins
    assert claims_mod.combine(["negligible", "negligible"]) == "partly"  # counts as partly in a combination
    # the bootstrap CI of the difference: resampled means of [0, 10] are 0, 5 or 10; of [0, 0] always 0
    assert claims_mod.compare(np.array([0.0, 10.0]), np.array([0.0, 0.0]), 0.05).ci == pytest.approx((0.0, 10.0))
    assert np.isnan(difference_ci(np.array([1.0]), np.array([0.0, 1.0]))).all()


def test_range_and_mean_of_sides_combine_cells_seed_by_seed(synthetic) -> None:  # noqa: F811
    plan, sweep = synthetic
    found = aggregate.plan_members(plan, sweep)
    cells = ({"quantile": None}, {"quantile": 0.1})  # finals 0, 10, 20, 30, 100 and 20, 50, 80 (seeds 0-2)
    spread = claims_mod.side_values(plan, found, claims_mod.Side(cells, "range"), "final_success", None)
    mean = claims_mod.side_values(plan, found, claims_mod.Side(cells, "mean_of"), "final_success", None)
    assert list(spread) == pytest.approx([20.0, 40.0, 60.0]) and list(mean) == pytest.approx([10.0, 30.0, 50.0])


def test_an_each_claim_is_tested_once_per_setting_and_needs_all_of_them(synthetic) -> None:  # noqa: F811
    plan, sweep = synthetic
    found = aggregate.plan_members(plan, sweep)
    sides = dict(larger=claims_mod.Side(({"quantile": 0.1},)), smaller=claims_mod.Side(({"quantile": None},)))
    one = claims_mod.evaluate(_claim(each=({"srd_multiplier": 1.0},), **sides), plan, found, 0.05)
    (comp,) = one.comparisons
    assert comp.label == "srd_multiplier 1" and comp.difference == pytest.approx(18.0) and one.verdict == "partly"
    # a setting without runs (this plan has multiplier 1 only) leaves the whole claim not run
    two = claims_mod.evaluate(_claim(each=({"srd_multiplier": 1.0}, {"srd_multiplier": 2.0}), **sides), plan, found, 0.05)
    assert [c.verdict for c in two.comparisons] == ["partly", "not run"] and two.verdict == "not run"
    row = report.claim_row(two)
    assert "srd_multiplier 1: 50.0 vs 32.0 (n = 3, 5); srd_multiplier 2: not run" in row and "+18.0 [" in row
    none = claims_mod.evaluate(_claim(each=({"srd_multiplier": 2.0}, {"srd_multiplier": 4.0}), **sides), plan, found, 0.05)
    assert "| not run | — | — | **not run** |" in report.claim_row(none)  # one "not run", not one per part


def test_steps_to_final_is_the_first_window_of_five_evaluations_at_90_percent_of_the_final(synthetic) -> None:  # noqa: F811
    plan, sweep = synthetic
    found = aggregate.plan_members(plan, sweep)
    # fixed SRD seeds (finals 0, 10, 20, 30, 100 %); evaluations every 100 steps: 0 until 700, 1 at 800,
    # then the two that average to the final. Final 0 is below 10 %: the whole run (1000). Final 10 and
    # 20: the window 400-800 averages 20 % >= 9 %, 18 %. Final 30: 400-800 gives 20 % < 27 %, 500-900
    # gives (1 + 0.4) / 5 = 28 %. Final 100 (0.9, 1.1 at 900, 1000): 800-1000 gives 100 % >= 90 %.
    values = claims_mod.cell_values(plan, found, {"quantile": None}, "steps_to_final", None).by_seed
    assert values == {0: 1000.0, 1: 400.0, 2: 400.0, 3: 500.0, 4: 800.0}


def test_claims_file_needs_a_source_per_claim_and_no_each_beside_phases(tmp_path: Path) -> None:
    base = ("hypotheses: {H1: x}\nclaims:\n  - {id: a, hypothesis: H1, text: t, artefact: table1, budget: paper, "
            "larger: {quantile: 0.1}, smaller: {quantile: null}%s}\n")
    path = tmp_path / "claims.yaml"
    for extra, field in (("", "claims[0].source"), (", source: {book: x}", "claims[0].source"),
                         (", source: {table: Table 1}, phases: [1], each: [{srd_multiplier: 1}]", "claims[0].each")):
        path.write_text(base % extra)
        with pytest.raises(claims_mod.ClaimsError, match=field.replace("[", r"\[").replace("]", r"\]")):
            claims_mod.load_claims(path)
    path.write_text(base % ", source: {quote: \"A sentence.\"}")
    (claim,) = claims_mod.load_claims(path).claims
    assert claim.is_paper_claim and claim.source == "A sentence."


def test_every_claim_of_the_paper_names_its_source_and_one_cell_per_setting() -> None:
    cl = claims_mod.load_claims(ROOT / "paper" / "claims.yaml")
    assert all(c.source.strip() for c in cl.claims)
    assert {c.source for c in cl.claims if not c.is_paper_claim} <= {"Table 1", "Table 2"}
    for claim in cl.claims:
        spec = load_spec(ROOT / "paper" / f"{claim.artefact}.yaml")
        plan = grid.expand(spec, spec.budget(claim.budget))
        for overrides in claim.each or ({},):
            for side in (claim.larger, claim.smaller):
                for cell in side.with_axes(overrides).cells if side else ():
                    keys = {cell_key(spec, r.cell) for r in plan.runs if claims_mod._matches(r.cell, cell)}
                    assert len(keys) == 1, f"{claim.id}: {cell} matches {len(keys)} cells"
    for t in cl.tables + tuple(cl.items):
        load_spec(ROOT / "paper" / f"{t.artefact}.yaml").budget(t.budget)


def test_first_screen_counts_complete_cells_and_shows_the_headline(synthetic) -> None:  # noqa: F811
    from asrd.experiments.report import first_screen, heatmap

    plan, sweep = synthetic
    cov = first_screen.artefact_coverage(plan, [sweep])
    # fixed SRD: all 5 seeds; q = 0.1: seeds 0-2 of 5
    assert (cov.cells_complete, cov.cells, cov.runs_done, cov.runs) == (1, 2, 8, 10)
    assert cov.incomplete == (("Drawbridge HAC", 1, 2),)
    results = aggregate.aggregate(plan, sweep)
    claim = _claim(larger=claims_mod.Side(({"quantile": 0.1},)), smaller=claims_mod.Side(({"quantile": None},)))
    lines = first_screen.headline_lines(claim, [("tiny", plan, results)], lambda c: report.cell_label(plan.spec, c))
    assert lines[2].startswith("| Drawbridge HAC fixed SRD | 10.8 ± 6.7 | 32.0 ± 35.4 [")
    assert lines[3].startswith("| Drawbridge HAC q = 0.1 | — | 50.0 ± 24.5 [20.0, 80.0] |")
    assert lines[4].startswith("| difference (ASRD − fixed) | — | +18.0 [")
    rows, columns, diff, seeds = heatmap.difference_grid(results, plan.spec)
    assert columns == [1.0] and [r[2] for r in rows] == [None, 0.1]
    assert diff[0, 0] == pytest.approx(32.0 - 10.8) and np.isnan(diff[1, 0]) and list(seeds[:, 0]) == [5, 3]


def test_the_heat_map_is_the_same_bytes_when_drawn_again(synthetic, tmp_path: Path) -> None:  # noqa: F811
    from asrd.experiments.report import heatmap

    plan, sweep = synthetic
    results = aggregate.aggregate(plan, sweep)
    first = heatmap.write_table1_minus_paper(results, plan.spec, tmp_path / "a.png", 1.0).read_bytes()
    assert first[:8] == b"\x89PNG\r\n\x1a\n"
    assert heatmap.write_table1_minus_paper(results, plan.spec, tmp_path / "b.png", 1.0).read_bytes() == first
