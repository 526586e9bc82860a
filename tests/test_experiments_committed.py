"""Committed results: finding runs across archived sweep folders, cost estimates, and the
``asrd reproduce`` plan that trains nothing without consent, and reproducing a committed budget, which
rewrites none of its files."""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from asrd import runs
from asrd.experiments.sweeps import committed, cost, grid, store
from asrd.experiments.report import asrd_gap, build as report
from asrd.experiments.report import first_screen as first_screen_mod
from asrd.experiments import reproduce
from asrd.experiments.sweeps.spec import load_spec
from asrd_cli.main import app

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "results" / "table1" / "smoke"
THROUGHPUT = ROOT / "results" / "benchmarks" / "throughput.md"


def smoke_plan() -> grid.Plan:
    spec = load_spec(ROOT / "paper" / "table1.yaml")
    return grid.expand(spec, spec.budget("smoke"))


@pytest.fixture()
def results_dir(tmp_path: Path) -> Path:
    """A results folder holding a copy of the committed smoke sweep of Table 1."""
    out = tmp_path / "results"
    shutil.copytree(SMOKE / "sweep", out / "table1" / "smoke" / "sweep")
    return out


def test_coverage_finds_every_committed_run_and_names_the_missing(results_dir: Path) -> None:
    plan = smoke_plan()
    # a progress snapshot (unfinished runs committed to be seen early) is not a result
    shutil.copytree(SMOKE / "sweep", results_dir / committed.PROGRESS / "snapshot" / "sweep")
    sources = committed.committed_sweeps(results_dir)
    assert sources == [results_dir / "table1" / "smoke" / "sweep"]
    full = committed.coverage(plan, sources)
    assert len(full.done) == len(plan.runs) == 64 and not full.missing
    victim = store.scan(sources[0])[plan.runs[0].run_id].proc.path
    shutil.rmtree(victim)
    part = committed.coverage(plan, sources)
    lost = {r.run_id for r in part.missing}
    assert plan.runs[0].run_id in lost and len(part.done) + len(part.missing) == 64
    assert sum(len(p.runs) for p in part.missing_processes) == len(lost)
    assert part.missing_agent_env_steps == 500 * len(lost)


def test_coverage_counts_the_runs_whose_member_stopped_apart(results_dir: Path) -> None:
    """A finished run whose member stopped before its budget (its summary says so) is done but not
    complete: ``stopped`` names it, and only it."""
    plan = smoke_plan()
    sources = committed.committed_sweeps(results_dir)
    assert committed.coverage(plan, sources).stopped == ()
    loc = store.scan(sources[0])[plan.runs[0].run_id]
    path = loc.proc.path / "summary.json"
    summary = json.loads(path.read_text())
    summary["member_status"][loc.index] = {"status": "stopped", "message": "member 0 (seed 0): non-finite low-level loss"}
    path.write_text(json.dumps(summary))
    cov = committed.coverage(plan, sources)
    assert [r.run_id for r in cov.stopped] == [plan.runs[0].run_id] and len(cov.done) == 64


def test_archive_copies_only_the_processes_of_the_plan(tmp_path: Path) -> None:
    plan = smoke_plan()
    drawbridge_hac = grid.Plan(plan.spec, plan.budget, tuple(r for r in plan.runs if r.env == "drawbridge" and r.algo == "hac"), ())
    copied = reproduce.archive_sweep(drawbridge_hac, SMOKE / "sweep", tmp_path / "archive")
    index = store.scan(tmp_path / "archive")
    assert copied and {r.run_id for r in drawbridge_hac.runs} <= set(index)
    assert all(loc.proc.manifest["env"] == "drawbridge" and loc.proc.manifest["algo"] == "hac" for loc in index.values())
    assert not list((tmp_path / "archive").rglob("checkpoints"))
    # a second budget over the same runs copies none of the processes that the first archive holds
    again = reproduce.archive_sweep(drawbridge_hac, SMOKE / "sweep", tmp_path / "other",
                                    committed_elsewhere=[tmp_path / "archive", tmp_path / "other"])
    assert again == [] and not store.scan(tmp_path / "other")


def test_measured_speeds_and_estimates() -> None:
    speeds = cost.measured_speeds(THROUGHPUT)
    assert speeds[("drawbridge", "hac")][25] > speeds[("drawbridge", "hac")][1] > 0
    assert cost.measured_speeds(THROUGHPUT.with_name("missing.md")) == {}
    plan = smoke_plan()
    from asrd.experiments.sweeps.budgets import replace

    proc = grid.group([r for r in plan.runs if r.env == "drawbridge" and r.algo == "hac"],
                      replace(plan.budget, members_per_process=8))[0]
    k = len(proc.runs)
    assert cost.process_seconds(proc, speeds) == pytest.approx(k * 500 / cost.speed_at(speeds[("drawbridge", "hac")], k))
    assert cost.process_seconds(proc, {}) is None
    assert cost.schedule_seconds([5, 4, 3, 3, 3], 2) == 10  # longest first: {5, 3}, {4, 3, 3}
    assert cost.schedule_seconds([5, 4, 3, 3, 3], 1) == 18


def test_the_compute_section_estimates_the_cpu_hours_each_item_has_left(results_dir: Path) -> None:
    from types import SimpleNamespace

    from asrd.experiments.report.claims import Item

    plan = smoke_plan()
    items = SimpleNamespace(items=(Item("smoke", "table1", "smoke"),))

    def row(sources: list[Path], results: Path) -> str:
        lines = report.compute_section(items, lambda artefact, budget: plan, sources, results)
        return next(line for line in lines if line.startswith("| smoke (`table1 --budget smoke`) |"))

    # the smoke runs (500 steps) are shorter than the presets, so no committed speed: the benchmark's,
    # 1 agent-env-step per second for every env and algorithm at every K, unscaled
    table = results_dir / "benchmarks" / "throughput.md"
    table.parent.mkdir(parents=True)
    table.write_text("| env | algo | K | aggregate steps/s |\n|---|---|---|---|\n" + "".join(
        f"| {env} | {algo} | 1 | 1 |\n" for env in ("drawbridge", "pendulum", "platforms", "ur5reacher")
        for algo in ("hac", "hits")))
    sources = committed.committed_sweeps(results_dir)  # the smoke sweep: all 64 runs done
    assert row(sources, results_dir).startswith("| smoke (`table1 --budget smoke`) | 64/64 |")
    assert row(sources, results_dir).endswith("| — |")  # nothing left
    victim = store.scan(sources[0])[plan.runs[0].run_id].proc
    lost = len(victim.run_ids)  # the runs of one process, which a lost folder takes with it
    shutil.rmtree(victim.path)
    assert row(sources, results_dir).startswith(f"| smoke (`table1 --budget smoke`) | {64 - lost}/64 |")
    assert row(sources, results_dir).endswith(f"| {lost * 500 / 3600:.1f} |")
    assert row([], results_dir).endswith(f"| {64 * 500 / 3600:.1f} |")
    assert row([], results_dir / "none").endswith("| unknown |")  # no speed for any env and algorithm


def test_speeds_of_committed_runs_pool_steps_and_cpu_time_and_replace_the_benchmark(tmp_path: Path) -> None:
    plan = smoke_plan()
    from asrd.experiments.sweeps.budgets import replace

    runs = [r for r in plan.runs if r.env == "drawbridge" and r.algo == "hac"]
    procs = grid.group(runs, replace(plan.budget, members_per_process=2))[:4]
    written = []
    # (CPU seconds, finished, steps per run): the preset's 500 k steps, or a short run
    for proc, (cpu_s, done, steps) in zip(procs, [(100.0, True, 500_000), (300.0, True, 500_000),
                                                 (50.0, False, 500_000), (1.0, True, 500)]):
        rec = store.write_manifest(tmp_path, proc, "smoke")
        summary = {"env": "drawbridge", "algo": "hac", "members": [r.member for r in proc.runs], "steps": steps,
                   "env_steps": [1000] * len(proc.runs), "cpu_time_s": cpu_s}
        (rec.path / "summary.json").write_text(json.dumps(summary))
        if done:
            (rec.path / "DONE").write_text("")
        written.append(rec)
    assert all(len(p.runs) == 2 for p in procs)
    speeds = cost.run_speeds([tmp_path])
    # the two finished processes pool 4000 steps over 400 CPU seconds; the unfinished one and the
    # short run (the speed of the start of training) are left out
    assert speeds == {("drawbridge", "hac"): {2: pytest.approx(4000 / 400)}}
    benchmark = cost.measured_speeds(THROUGHPUT)
    both = cost.combined(benchmark, speeds)
    assert both[("drawbridge", "hac")] == speeds[("drawbridge", "hac")]
    # the benchmark measured K = 1, 5, 25: its speed at K = 2 lies between those at 1 and 5, at log 2 / log 5
    # of the way; every other env and algorithm gets the benchmark's speeds times the whole-run /
    # benchmark ratio of Drawbridge HAC
    at_1, at_5 = benchmark[("drawbridge", "hac")][1], benchmark[("drawbridge", "hac")][5]
    ratio = 10.0 / (at_1 + math.log(2) / math.log(5) * (at_5 - at_1))
    assert cost.calibration(benchmark, speeds) == pytest.approx(ratio)
    assert both[("drawbridge", "hits")] == pytest.approx({k: v * ratio for k, v in benchmark[("drawbridge", "hits")].items()})
    assert cost.combined(benchmark, {}) == benchmark and cost.calibration(benchmark, {}) is None
    assert cost.process_seconds(procs[0], both) == pytest.approx(2 * 500 / 10.0)


def test_the_speed_at_k_members_is_linear_in_log_k_between_the_measured_counts() -> None:
    measured = {1: 100.0, 5: 500.0, 25: 700.0}
    assert cost.speed_at(measured, 5) == 500.0
    assert cost.speed_at(measured, 2) == pytest.approx(100.0 + 400.0 * math.log(2) / math.log(5))
    assert cost.speed_at({1: 100.0, 4: 300.0}, 2) == pytest.approx(200.0)  # halfway on a log scale
    assert cost.speed_at(measured, 10) == pytest.approx(500.0 + 200.0 * math.log(2) / math.log(5))
    assert cost.speed_at(measured, 50) == 700.0 and cost.speed_at({5: 500.0}, 1) == 500.0  # outside: the nearest
    # so the aggregate speed an estimate uses grows with K as the measured ones do (nearest K gave K = 2
    # the speed of K = 1 and K = 3 that of K = 5: a 2-member process as slow as a 3-member one)
    aggregate = [k * 1000 / cost.seconds_for("e", "a", k, 1000, {("e", "a"): measured}) for k in (1, 2, 3, 5)]
    assert aggregate == sorted(aggregate) and len(set(aggregate)) == 4


def test_reproduce_shows_the_plan_trains_nothing_without_consent_and_renders(results_dir: Path, tmp_path: Path) -> None:
    plan = smoke_plan()
    sweep = results_dir / "table1" / "smoke" / "sweep"
    shutil.rmtree(store.scan(sweep)[plan.runs[0].run_id].proc.path)
    result = CliRunner().invoke(app, ["reproduce", "table1", "--budget", "smoke", "--results-dir", str(results_dir),
                                      "--sweep-dir", str(tmp_path / "local")])
    assert result.exit_code == 0, result.output
    assert "missing" in result.output and "not training" in result.output and "--yes" in result.output
    assert not (tmp_path / "local").exists()  # nothing trained
    table = (results_dir / "table1" / "smoke" / "table.md").read_text()
    assert "[n=0/2]" in table  # the cells whose process was removed say so
    assert "asrd reproduce table1 --budget smoke" in (results_dir / "table1" / "smoke" / "budget.txt").read_text()


def test_plot_histograms_without_paths_renders_the_most_complete_committed_budget(tmp_path: Path) -> None:
    results_dir = tmp_path / "results"
    # Figure 5's smoke runs are Table 1's Platforms smoke cells: committed once, in Table 1's sweep
    shutil.copytree(SMOKE / "sweep", results_dir / "table1" / "smoke" / "sweep")
    spec = load_spec(ROOT / "paper" / "figure5.yaml")
    assert committed.most_complete_budget(spec, committed.committed_sweeps(results_dir)) == "smoke"
    import os

    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        result = CliRunner().invoke(app, ["plot", "histograms"])
    finally:
        os.chdir(cwd)
    assert result.exit_code == 0, result.output
    for name in ("histograms.png", "histograms_stats.md", "histograms_stats.csv"):
        assert (results_dir / "figure5" / "smoke" / name).stat().st_size > 0
        assert name in result.output


def test_the_committed_report_is_rebuilt_from_the_committed_results(monkeypatch: pytest.MonkeyPatch) -> None:
    """REPORT.md is what ``asrd report`` writes from the run folders beside it, and every folder of
    tables it points to is committed."""
    monkeypatch.chdir(ROOT)
    built = report.build_report(ROOT / "paper" / "claims.yaml", reproduce.paper_dir(), Path("results"))
    assert built == (ROOT / "results" / "REPORT.md").read_text(), "REPORT.md is stale: run `asrd report`"
    folders = re.findall(r"Tables and figures: `([^`]+)/`", built)
    assert folders and all((ROOT / f).is_dir() for f in folders), [f for f in folders if not (ROOT / f).is_dir()]
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", built)
    first_screen = [str(first_screen_mod.HEATMAP), "figure4/paper/curves.png", "table1/drawbridge-hac-m1-10seeds/curves.png"]
    gap_figures = [asrd_gap.FIGURE.format(name) for name, h in committed_gap_criteria().hypotheses.items()
                   if (ROOT / "results" / asrd_gap.ARTEFACT / h.budget).is_dir()]
    assert images == first_screen + gap_figures and all((ROOT / "results" / i).is_file() for i in images), images


def committed_gap_criteria() -> asrd_gap.Criteria:
    return asrd_gap.load_criteria(ROOT / "paper" / asrd_gap.CRITERIA)


def test_the_committed_asrd_gap_figures_are_redrawn_byte_for_byte(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each figure of the section "Why ASRD helps in the paper and not here" is what ``asrd report``
    draws from the committed runs, and a hypothesis without committed runs has none."""
    monkeypatch.chdir(ROOT)

    st = asrd_gap.study(ROOT / "paper" / asrd_gap.CRITERIA, grid.plans_in(ROOT / "paper"),
                        committed.committed_sweeps(Path("results")))
    drawn = asrd_gap.write_figures(st, tmp_path)
    for name in committed_gap_criteria().hypotheses:
        committed_png = ROOT / "results" / asrd_gap.FIGURE.format(name)
        assert committed_png.is_file() == asrd_gap.has_runs(st, name), name
    for path in drawn:
        assert path.read_bytes() == (ROOT / "results" / path.relative_to(tmp_path)).read_bytes(), "run `asrd report`"


def test_the_committed_heat_map_is_redrawn_byte_for_byte(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """REPORT.md's Table 1 heat map is what ``asrd report`` draws from the committed runs."""
    from asrd.experiments.results import aggregate
    from asrd.experiments.report import claims, first_screen, heatmap

    monkeypatch.chdir(ROOT)
    spec = load_spec(ROOT / "paper" / "table1.yaml")
    results = aggregate.aggregate(grid.expand(spec, spec.budget("paper")), committed.committed_sweeps(Path("results")))
    slack = claims.load_claims(ROOT / "paper" / "claims.yaml").cell_slack
    drawn = heatmap.write_table1_minus_paper(results, spec, tmp_path / "heat.png", slack)
    assert drawn.read_bytes() == (ROOT / "results" / first_screen.HEATMAP).read_bytes(), "run `asrd report`"


# rendered in every test run (2-10 s each); the other committed budgets (10-15 s each, about a minute
# together) are marked slow
QUICK_BUDGETS = {("figure4", "paper"), ("figure4", "short"), ("table1", "drawbridge-hac"), ("table2", "drawbridge-hac"),
                 ("figure5", "smoke")}


def committed_budgets() -> list[Any]:
    """(artefact, budget) of every folder ``asrd reproduce`` rendered into the committed results, as test parameters."""
    return [pytest.param(artefact, folder.name, id=f"{artefact}-{folder.name}",
                         marks=() if (artefact, folder.name) in QUICK_BUDGETS else pytest.mark.slow)
            for artefact in reproduce.ARTEFACTS
            for folder in sorted((ROOT / "results" / artefact).glob("*/")) if (folder / "budget.txt").exists()]


@pytest.mark.parametrize("artefact, budget", committed_budgets())
def test_reproducing_a_committed_budget_rewrites_none_of_its_files(artefact: str, budget: str, tmp_path: Path,
                                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """``asrd reproduce <artefact> --budget <budget>`` from the committed results writes the bytes
    committed in ``results/<artefact>/<budget>/`` (rendered here beside them, to leave them as they
    are): no dates in the figures, the same sweep folders in ``budget.txt``, every file rewritten."""
    monkeypatch.chdir(ROOT)  # the committed folders are named as the command names them, from the root
    spec = reproduce.load_artefact(artefact)
    plan = grid.expand(spec, spec.budget(budget))
    committed_dir = Path("results") / artefact / budget
    rendered = reproduce.render_artefact(plan, reproduce.result_sources(Path("results"), None), Path("results"),
                                         out_dir=tmp_path / budget)
    changed = [f.name for f in rendered.files if f.read_bytes() != (committed_dir / f.name).read_bytes()]
    assert not changed, f"{changed} are stale: run `asrd reproduce {artefact} --budget {budget}`"
    stale = {f.name for f in committed_dir.iterdir()} - {f.name for f in rendered.files} - {"sweep"}
    assert not stale, f"{committed_dir} holds files reproduce no longer writes: {sorted(stale)}"


def test_a_member_stopped_before_its_last_tenth_is_left_out_of_its_cell(tmp_path: Path) -> None:
    """Pendulum HiTS at m 1, fixed SRD, as first trained: seeds 1 and 2 stopped (non-finite low-level
    networks) at 146 k and 255 k of 300 k steps, seed 4 at 275 k, inside its last 10 %. The committed
    process was trained again since (the σ fix); its stops are restored here as the first run had
    them: each stopped member's evaluation rows after its stop removed, its status set to stopped."""
    from asrd.experiments.results import aggregate

    spec = load_spec(ROOT / "paper" / "table1.yaml")
    plan = grid.expand(spec, spec.budget("pendulum-m1"))
    sweep = tmp_path / "sweep"
    shutil.copytree(ROOT / "results" / "table1" / "pendulum-m1" / "sweep", sweep)
    proc = sweep / "procs" / "pendulum-hits-834fc7e406"
    stops = {1: 145_549, 2: 254_839, 4: 275_323}  # env steps of the first run's stops
    summary = json.loads((proc / "summary.json").read_text())
    for member, step in stops.items():
        summary["member_status"][member] = {"status": "stopped", "message": f"member {member}: non-finite low-level loss"}
        summary["final_success"][member] = None
        summary["env_steps"][member] = step
    (proc / "summary.json").write_text(json.dumps(summary))
    lines = (proc / "metrics.csv").read_text().splitlines()
    header = lines[0].split(",")
    member_col, steps_col = header.index("member"), header.index("env_steps")

    def kept(line: str) -> bool:
        fields = line.split(",")
        member = int(fields[member_col])
        return member not in stops or float(fields[steps_col]) <= stops[member]

    (proc / "metrics.csv").write_text("\n".join([lines[0], *filter(kept, lines[1:])]) + "\n")
    fixed = next(r for r in aggregate.aggregate(plan, [sweep])
                 if r.cell["algo"] == "hits" and r.cell["quantile"] is None)
    assert fixed.stats.seeds == (0, 3, 4) and fixed.missing_seeds == (1, 2)
    assert [int(m.member["seed"]) for m in fixed.members] == [0, 3, 4]
    # every member it reads has evaluations in its last 10 %, so no count of the metric section is empty
    assert all(report.window_counts(m)[0] > 0 for m in fixed.members)
    rows = runs.read_metrics(proc)  # seed 4's final success is that of its last 10 % up to its stop
    assert fixed.stats.mean == pytest.approx(100 * sum(runs.final_success(rows, i, 300_000) for i in (0, 3, 4)) / 3)
