"""The section "Why ASRD helps in the paper and not here": the criteria file, its rules on known
numbers, and the verdicts on synthetic run folders whose final success is known."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from asrd.experiments.report import asrd_gap
from asrd.experiments.results import plots
from asrd.experiments.results.significance import permutation_p
from asrd.experiments.sweeps import grid, store
from asrd.experiments.sweeps.spec import load_spec
from test_experiments_aggregate import write_synthetic_run

ROOT = Path(__file__).resolve().parents[1]


def test_the_committed_criteria_fit_the_spec_they_judge() -> None:
    criteria = asrd_gap.load_criteria(ROOT / "paper" / asrd_gap.CRITERIA)
    assert criteria.alpha == 0.05
    assert set(criteria.gaps) == {"G1", "G2"} and set(criteria.hypotheses) == {"q-order", "joint", "deterministic-tests",
                                                                    "terminal-penalties"}
    assert criteria.gaps["G1"].baseline is not None and criteria.gaps["G2"].paper == (98.5, 1.8)
    spec = load_spec(ROOT / "paper" / "asrd_gap.yaml")
    for h in criteria.hypotheses.values():
        plan = grid.expand(spec, spec.budget(h.budget))
        for test in h.tests:
            for v in test.variants:
                cell = {**criteria.gaps[test.gap].ours.cell, **v}
                runs = asrd_gap.cell_runs(plan, {}, cell, h.name)
                assert runs.planned == (0, 1, 2, 3, 4), (h.name, v)  # one cell, five seeds


def test_a_cell_in_words_names_fixed_srd_and_leaves_out_the_shared_defaults() -> None:
    cell = {"env": "ur5reacher", "algo": "hac", "quantile": 0.1, "srd_multiplier": 1, "goal_tolerance_scale": 0.1}
    assert asrd_gap.cell_text(cell) == "UR5Reacher HAC, q = 0.1, goal tolerance × 0.1"
    assert asrd_gap.cell_text({**cell, "quantile": None}) == "UR5Reacher HAC, fixed SRD, goal tolerance × 0.1"
    assert asrd_gap.cell_text({"quantile": None, "srd_multiplier": 1}) == "fixed SRD"
    assert asrd_gap.cell_text({"quantile": 0.25, "goal_tolerance_scale": 1}) == "q = 0.25"


@pytest.mark.parametrize("edit, field", [
    (lambda c: c.pop("alpha"), "alpha: expected a level in (0, 1), got <missing>"),
    (lambda c: c.update(alpha=5), "alpha: expected a level in (0, 1), got 5"),
    (lambda c: c["hypotheses"]["joint"]["tests"][0].update(gap="G7"), "hypotheses.joint.tests[0].gap: expected one of G1, G2, got 'G7'"),
    (lambda c: c["gaps"]["G2"].pop("paper"), "gaps.G2: expected a baseline cell or the paper"),
    (lambda c: c["gaps"]["G1"]["ours"].pop("cell"), "gaps.G1.ours.cell: expected a mapping"),
])
def test_a_malformed_criteria_file_names_its_field(edit, field: str, tmp_path: Path) -> None:
    raw = yaml.safe_load((ROOT / "paper" / asrd_gap.CRITERIA).read_text())
    edit(raw)
    path = tmp_path / asrd_gap.CRITERIA
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(asrd_gap.GapCriteriaError, match=re.escape(f"{path}: {field}")):
        asrd_gap.load_criteria(path)


def _gap(paper: tuple[float, float] | None) -> asrd_gap.Gap:
    ref = asrd_gap.CellRef("a", "b", {})
    return asrd_gap.Gap("G", "", ref, "", baseline=None if paper else ref, paper=paper)


def test_the_rules_on_known_numbers() -> None:
    low, high = np.array([40.0, 45, 50, 55, 60]), np.array([61.0, 70, 80, 90, 100])
    # beats the cell it is set against: every split, and this one is the most extreme of 252
    assert asrd_gap.judge(_gap(None), high, low, 0.05) == (pytest.approx(1 / 252), None, "explains")
    assert asrd_gap.judge(_gap(None), low, high, 0.05)[2] == "does not explain"
    p = permutation_p(low + 1, low)
    assert p > 0.05 and asrd_gap.judge(_gap(None), low + 1, low, 0.05) == (pytest.approx(p), None, "does not explain")
    # within the paper's mean ± 1 std explains without beating anything; outside it, beating must do
    near = np.array([97.0, 98, 99, 99, 100])
    assert asrd_gap.judge(_gap((98.5, 1.8)), near, near, 0.05)[1:] == (True, "explains")
    assert asrd_gap.judge(_gap((98.5, 1.8)), high, low, 0.05)[1:] == (False, "explains")
    assert asrd_gap.judge(_gap((98.5, 1.8)), low + 1, low, 0.05)[1:] == (False, "does not explain")


def test_a_hypothesis_explains_a_gap_when_one_variant_does() -> None:
    def result(verdict: str) -> asrd_gap.VariantResult:
        none = asrd_gap.CellRuns("", {}, ())
        return asrd_gap.VariantResult("h", "G", none, none, 0.0, None, verdict)
    assert asrd_gap.hypothesis_verdict([result("not judged yet"), result("explains")]) == "explains"
    assert asrd_gap.hypothesis_verdict([result("does not explain")] * 2) == "does not explain"
    assert asrd_gap.hypothesis_verdict([result("does not explain"), result("not judged yet")]) == "not judged yet"


BASE = """
artefact: base
title: the committed cells
seeds: [0, 1, 2, 3, 4]
blocks:
  - {env: drawbridge, algo: hac, quantile: [null, 0.1], srd_multiplier: 1}
render: {kind: table, rows: [env, algo, quantile], columns: srd_multiplier}
budgets:
  tiny: {steps: 1000, members_per_process: 1}
"""
GAP_SPEC = """
artefact: asrd_gap
title: the hypotheses
seeds: [0, 1, 2, 3, 4]
blocks:
  - {env: drawbridge, algo: hac, quantile: [0.25, 0.5], srd_multiplier: 1}
render: {kind: table, rows: [env, algo, quantile], columns: srd_multiplier}
budgets:
  h1: {steps: 1000, members_per_process: 1}
  h2: {steps: 1000, members_per_process: 1, overrides: {deterministic_subgoal_tests: true}, restrict: {quantile: [0.25]}}
"""
CRITERIA = """
alpha: 0.05
gaps:
  G1:
    text: "ASRD below fixed SRD"
    baseline: {artefact: base, budget: tiny, cell: {env: drawbridge, algo: hac, quantile: null}}
    ours: {artefact: base, budget: tiny, cell: {env: drawbridge, algo: hac, quantile: 0.1}}
    explained_when: "the variant beats fixed SRD"
  G2:
    text: "ASRD below the paper"
    paper: {mean: 98.5, std: 1.8}
    ours: {artefact: base, budget: tiny, cell: {env: drawbridge, algo: hac, quantile: 0.1}}
    explained_when: "within the paper's std, or above ours"
hypotheses:
  h1: {text: "another q", budget: h1, tests: [{gap: G1, variants: [{quantile: 0.25}, {quantile: 0.5}]}]}
  h2: {text: "deterministic tests", budget: h2, tests: [{gap: G1, variants: [{quantile: 0.25}]}, {gap: G2, variants: [{quantile: 0.25}]}]}
"""
# final success per (budget, quantile) and seed, in percent; None: not finished; STOPPED: finished, but
# stopped before its last 10 % (no evaluation there, so no final success)
STOPPED = "stopped"
FINALS = {("tiny", None): [40, 45, 50, 55, 60], ("tiny", 0.1): [0, 0, 0, 10, 10],
          ("h1", 0.25): [61, 70, 80, 90, 100], ("h1", 0.5): [0, 0, 0, STOPPED, None],
          ("h2", 0.25): [41, 46, 51, 56, 61]}


def test_the_section_judges_synthetic_runs_by_the_rules(tmp_path: Path) -> None:
    paper, sweep = tmp_path / "paper", tmp_path / "results" / "x" / "y" / "sweep"
    paper.mkdir()
    (paper / "base.yaml").write_text(BASE)
    (paper / "asrd_gap.yaml").write_text(GAP_SPEC)
    (paper / asrd_gap.CRITERIA).write_text(CRITERIA)

    plan_of = grid.plans_in(paper)

    for artefact, budget in (("base", "tiny"), ("asrd_gap", "h1"), ("asrd_gap", "h2")):
        plan = plan_of(artefact, budget)
        for proc in plan.processes:
            run = proc.runs[0]
            final = FINALS[(budget, run.member["quantile"])][run.seed]
            rec = store.write_manifest(sweep, proc, budget)
            write_synthetic_run(rec, plan, 0 if final == STOPPED else final)
            if final == STOPPED:  # as the trainer records a member stopped at 800 of its 1000 steps
                summary = json.loads((rec.path / "summary.json").read_text())
                summary.update(final_success=[None], env_steps=[800],
                               member_status=[{"status": "stopped", "message": "member 0: non-finite low-level loss"}])
                (rec.path / "summary.json").write_text(json.dumps(summary))
                lines = (rec.path / "metrics.csv").read_text().splitlines()
                steps = lines[0].split(",").index("env_steps")
                kept = [line for line in lines[1:] if float(line.split(",")[steps]) <= 800]
                (rec.path / "metrics.csv").write_text("\n".join([lines[0], *kept]) + "\n")
    criteria = asrd_gap.load_criteria(paper / asrd_gap.CRITERIA)
    results = asrd_gap.evaluate(criteria, asrd_gap.finder(plan_of, [sweep]))
    verdict = {(r.hypothesis, r.gap, r.variant.label): r for r in results}
    assert verdict[("h1", "G1", "q = 0.25")].verdict == "explains"
    assert verdict[("h1", "G1", "q = 0.25")].p == pytest.approx(1 / 252)
    # seed 3 stopped before its last 10 % and seed 4 has not finished: both left out, so not judged
    assert sorted(verdict[("h1", "G1", "q = 0.5")].variant.members) == [0, 1, 2]
    assert verdict[("h1", "G1", "q = 0.5")].verdict == "not judged yet"
    h2_g1 = verdict[("h2", "G1", "q = 0.25")]
    assert h2_g1.verdict == "does not explain"
    assert h2_g1.p == pytest.approx(permutation_p(np.array(FINALS[("h2", 0.25)], float), np.array(FINALS[("tiny", None)], float)))
    assert verdict[("h2", "G2", "q = 0.25")].verdict == "explains"  # above ours (0, 0, 0, 10, 10) with p = 1/252
    assert verdict[("h2", "G2", "q = 0.25")].within_paper is False

    st = asrd_gap.study(paper / asrd_gap.CRITERIA, plan_of, [sweep])
    assert st.results == tuple(results) and st.runs() == (9 + 5, 10 + 5)  # runs finished, a stopped one among them
    assert asrd_gap.sentence(st).endswith("(14 of 15 runs finished): `h1`: G1 explains; `h2`: G1 does not explain, "
                                          "G2 explains. The section \"Why ASRD helps in the paper and not here\" below "
                                          "has them.")
    lines = asrd_gap.section(st, tmp_path / "results", str)
    assert "| `h1`: another q | **explains** | **not tested** |" in lines
    assert "| `h2`: deterministic tests | **does not explain** | **explains** |" in lines
    rows = {line.split(" | ")[0]: line for line in lines if line.startswith("| `h1`: ")}
    # the q = 0.5 cell: three seeds with a final success, at 0 %, each after an evaluation at 100 %: collapsed
    assert "0.0 ± 0.0 [0.0, 0.0] (3 of 5 seeds)" in rows["| `h1`: Drawbridge HAC, q = 0.5"]
    assert "| 3 of 3 (seeds 0, 1, 2) |" in rows["| `h1`: Drawbridge HAC, q = 0.5"]
    assert "| 0 of 5 |" in rows["| `h1`: Drawbridge HAC, q = 0.25"]
    # the figure: one panel per gap the hypothesis tests, its variants beside the cells they are set against
    panels = asrd_gap.figure_panels(st, "h2")
    assert [title for title, _ in panels] == ["G1: Drawbridge HAC, q = 0.1", "G2: Drawbridge HAC, q = 0.1"]
    g1, g2 = ([(label, len(refs), paper) for label, refs, paper in lines] for _, lines in panels)
    assert g1 == [("fixed SRD", 5, None), ("per-dimension ASRD", 5, None), ("h2, q = 0.25", 5, None)]
    assert [(label, n) for label, n, _ in g2] == [("per-dimension ASRD", 5), ("h2, q = 0.25", 5)]
    assert (g2[0][2].mean, g2[0][2].std, g2[1][2]) == (98.5, 1.8, None)  # the paper's number on our cell's line
    assert [(label, len(refs)) for label, refs, _ in asrd_gap.figure_panels(st, "h1")[0][1]][2:] == [
        ("h1, q = 0.25", 5), ("h1, q = 0.5", 3)]  # the stopped and the unfinished seed left out
    fig = plots.labelled_curves_figure(panels, "t", colour_by_label=True)
    colours = [{line.get_label(): line.get_color() for line in ax.get_lines()} for ax in fig.axes[:2]]
    assert colours[0]["per-dimension ASRD (n=5)"] == colours[1]["per-dimension ASRD (n=5)"]  # one colour a role
    assert colours[0]["h2, q = 0.25 (n=5)"] == colours[1]["h2, q = 0.25 (n=5)"] != colours[0]["fixed SRD (n=5)"]
    written = asrd_gap.write_figures(st, tmp_path / "out")
    assert sorted(p.relative_to(tmp_path / "out").as_posix() for p in written) == [
        "report/asrd_gap-h1.pdf", "report/asrd_gap-h1.png", "report/asrd_gap-h2.pdf", "report/asrd_gap-h2.png"]
    assert all(p.stat().st_size > 0 for p in written)
    images = [line for line in lines if line.startswith("![")]
    assert [line.rsplit("(", 1)[1] for line in images] == ["report/asrd_gap-h1.png)", "report/asrd_gap-h2.png)"]

    # with no finished runs of a hypothesis, no figure is drawn or embedded
    empty = asrd_gap.study(paper / asrd_gap.CRITERIA, plan_of, [])
    assert asrd_gap.write_figures(empty, tmp_path / "none") == [] and not (tmp_path / "none").exists()
    assert not [line for line in asrd_gap.section(empty, tmp_path / "results", str) if line.startswith("![")]
