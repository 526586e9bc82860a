"""Spec schema: the paper specs validate and expand as the paper says; malformed specs give one-line errors."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Callable

import pytest
import yaml
from typer.testing import CliRunner

from asrd.experiments.sweeps import grid
from asrd.experiments.reproduce import ARTEFACTS, paper_dir
from asrd.experiments.sweeps.spec import SpecError, load_spec
from asrd_cli.main import app

PAPER = paper_dir()


@pytest.mark.parametrize("name", ARTEFACTS)
def test_every_paper_spec_validates(name: str) -> None:
    spec = load_spec(PAPER / f"{name}.yaml")
    for budget in spec.budget_names:
        plan = grid.expand(spec, spec.budget(budget))
        assert plan.runs and plan.processes
        assert len({r.run_id for r in plan.runs}) == len(plan.runs)


def test_table1_expands_to_800_runs_with_the_right_cells() -> None:
    spec = load_spec(PAPER / "table1.yaml")
    plan = grid.expand(spec, spec.budget("paper"))
    assert len(plan.runs) == 800
    cells = {(r.env, r.algo, r.member["quantile"], r.member["srd_multiplier"]) for r in plan.runs}
    expected = {(e, a, q, m) for e in ("drawbridge", "pendulum", "platforms", "ur5reacher") for a in ("hac", "hits")
                for q in (None, 0.1, 0.25, 0.5) for m in (0.25, 0.5, 1.0, 2.0, 4.0)}
    assert cells == expected
    assert {r.member["window"] for r in plan.runs} == {1000}
    assert {r.member["goal_tolerance_scale"] for r in plan.runs} == {1.0}
    for cell in expected:
        assert sorted(r.seed for r in plan.runs if (r.env, r.algo, r.member["quantile"], r.member["srd_multiplier"]) == cell) == [0, 1, 2, 3, 4]
    # paper budget: the presets' original steps
    steps = {(r.env, r.algo): r.steps for r in plan.runs}
    assert steps[("platforms", "hac")] == 5_000_000 and steps[("pendulum", "hits")] == 300_000
    # every process packs runs that differ only in member fields
    for p in plan.processes:
        assert len({(r.env, r.algo, repr(r.overrides)) for r in p.runs}) == 1
        assert len(p.runs) <= plan.budget.members_per_process
    assert sum(len(p.runs) for p in plan.processes) == 800
    # all 160 cells carry the paper's number; spot checks against the paper text
    assert len(spec.reported) == 160
    assert spec.reported[("drawbridge", "hac", 0.1, 1.0)].text() == "98.5 ± 1.8"
    assert spec.reported[("platforms", "hits", None, 4.0)].text() == "14.3 ± 35.0"
    assert spec.reported[("ur5reacher", "hac", None, 4.0)].text() == "90.1 ± 23.8"
    assert spec.reported[("pendulum", "hits", 0.25, 0.5)].text() == "75.2 ± 18.5"


def test_table2_window_1000_equals_table1_multiplier_1() -> None:
    t1, t2 = load_spec(PAPER / "table1.yaml"), load_spec(PAPER / "table2.yaml")
    quantile = {(c["env"], c["algo"]): c["quantile"] for c in t2.cells()}
    assert len(quantile) == 8 and all(c["srd_multiplier"] == 1.0 for c in t2.cells())
    for (env, algo), q in quantile.items():
        assert t2.reported[(env, algo, 1000)] == t1.reported[(env, algo, q, 1.0)]
    assert quantile[("drawbridge", "hac")] == 0.1
    assert len(grid.expand(t2, t2.budget("paper")).runs) == 8 * 3 * 5


def test_run_ids_are_stable_and_config_sensitive() -> None:
    spec = load_spec(PAPER / "table1.yaml")
    a = grid.expand(spec, spec.budget("paper"))
    b = grid.expand(load_spec(PAPER / "table1.yaml"), spec.budget("paper"))
    assert [r.run_id for r in a.runs] == [r.run_id for r in b.runs]
    short = grid.expand(spec, spec.budget("short"))
    assert not {r.run_id for r in a.runs} & {r.run_id for r in short.runs}
    # smoke is a subset of the grid at other steps; its ids are its own, and it says what it restricts
    smoke = spec.budget("smoke")
    assert "seed" in smoke.describe() and "srd_multiplier restricted to 1" in smoke.describe()


BASE: dict[str, Any] = {
    "artefact": "bad",
    "title": "a spec",
    "seeds": [0, 1],
    "blocks": [{"env": "drawbridge", "algo": "hac", "quantile": [None, 0.1], "srd_multiplier": [1, 2]}],
    "render": {"kind": "table", "rows": ["env", "algo", "quantile"], "columns": "srd_multiplier"},
    "reported": [{"env": "drawbridge", "algo": "hac", "quantile": None, "values": ["1.0 ± 0.5", "2.0 ± 0.1"]}],
}


def _set(path: str, value: Any) -> Callable[[dict[str, Any]], None]:
    def apply(d: dict[str, Any]) -> None:
        node: Any = d
        parts = path.split("/")
        for p in parts[:-1]:
            node = node[int(p)] if p.isdigit() else node[p]
        last = parts[-1]
        if value is _DELETE:
            del node[last]
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return apply


_DELETE = object()

MALFORMED: list[tuple[str, Callable[[dict[str, Any]], None], str, str]] = [
    ("unknown env", _set("blocks/0/env", "drawbrige"), "blocks[0].env", "did you mean 'drawbridge'"),
    ("unknown algo", _set("blocks/0/algo", "hiro"), "blocks[0].algo", "one of hac, hits"),
    ("q above 1", _set("blocks/0/quantile", [None, 1.5]), "blocks[0].quantile[1]", "strictly between 0 and 1"),
    ("q zero", _set("blocks/0/quantile", 0), "blocks[0].quantile", "strictly between 0 and 1"),
    ("negative multiplier", _set("blocks/0/srd_multiplier", [1, -2]), "blocks[0].srd_multiplier[1]", "a positive number"),
    ("missing key", _set("seeds", _DELETE), "seeds", "missing key"),
    ("typo in top key", lambda d: d.update({"blcoks": d.pop("blocks")}), "blcoks", "did you mean 'blocks'"),
    ("typo in block key", _set("blocks/0/windwo", 50), "blocks[0].windwo", "did you mean 'window'"),
    ("window wrong type", _set("blocks/0/window", "long"), "blocks[0].window", "a positive integer"),
    ("window float", _set("blocks/0/window", 50.5), "blocks[0].window", "a positive integer"),
    ("tolerance scale string", _set("blocks/0/goal_tolerance_scale", "x"), "blocks[0].goal_tolerance_scale", "a positive number"),
    ("seeds not a list", _set("seeds", 5), "seeds", "a non-empty list"),
    ("negative seed", _set("seeds", [0, -1]), "seeds[1]", "a non-negative integer"),
    ("duplicate seeds", _set("seeds", [1, 1]), "seeds", "distinct seeds"),
    ("title wrong type", _set("title", ["x"]), "title", "a non-empty string"),
    ("empty blocks", _set("blocks", []), "blocks", "a non-empty list"),
    ("block missing env", _set("blocks/0/env", _DELETE), "blocks[0].env", "missing key"),
    ("bad render kind", _set("render/kind", "heatmap"), "render.kind", "table, curves, histograms"),
    ("render axis typo", _set("render/columns", "srd_mult"), "render.columns", "did you mean 'srd_multiplier'"),
    ("render key for other kind", _set("render/panels", "algo"), "render.panels", "one of kind, rows, columns"),
    ("cell underspecified", _set("render/rows", ["env", "algo"]), "render", "add quantile"),
    ("reported wrong length", _set("reported/0/values", ["1.0 ± 0.5"]), "reported[0].values", "a list of 2 values"),
    ("reported not mean ± std", _set("reported/0/values", ["high", "2 ± 1"]), "reported[0].values[0]", "'mean ± std'"),
    ("reported row not in grid", _set("reported/0/quantile", 0.25), "reported[0]", "a row that exists in the grid"),
    ("override unknown key", _set("overrides", {"low.lrr": 0.1}), "overrides.low.lrr", "did you mean 'low.lr'"),
    ("override grid key", _set("overrides", {"env": "pendulum"}), "overrides.env", "a training hyperparameter"),
    ("budget field typo", _set("budgets", {"smoke": {"stpes": 10}}), "budgets.smoke.stpes", "did you mean 'steps'"),
    ("budget negative steps", _set("budgets", {"mine": {"steps": -5}}), "budgets.mine.steps", "a positive integer"),
    ("budget seeds list with a duplicate", _set("budgets", {"mine": {"seeds": [5, 5]}}), "budgets.mine.seeds",
     "a list of distinct non-negative integers"),
    ("budget seeds zero", _set("budgets", {"mine": {"seeds": 0}}), "budgets.mine.seeds", "or a list of seeds"),
    ("budget restricts to unknown value", _set("budgets", {"smoke": {"restrict": {"srd_multiplier": [3]}}}),
     "budgets.smoke.restrict.srd_multiplier[0]", "one of the spec's values"),
    ("not a mapping", lambda d: (d.clear(), d.update({"__list__": True})), "spec", "a mapping"),
]


def _write(tmp_path: Path, data: dict[str, Any]) -> Path:
    path = tmp_path / "bad.yaml"
    if data.get("__list__"):
        path.write_text("- just\n- a list\n")
    else:
        path.write_text(yaml.safe_dump(data, allow_unicode=True))
    return path


def test_base_spec_is_valid(tmp_path: Path) -> None:
    assert load_spec(_write(tmp_path, copy.deepcopy(BASE))).artefact == "bad"


@pytest.mark.parametrize("case", MALFORMED, ids=[c[0] for c in MALFORMED])
def test_malformed_spec_gives_one_line_error(tmp_path: Path, case: tuple[str, Any, str, str]) -> None:
    _, mutate, fieldname, expected = case
    data = copy.deepcopy(BASE)
    mutate(data)
    path = _write(tmp_path, data)
    with pytest.raises(SpecError) as info:
        load_spec(path)
    assert info.value.field == fieldname
    assert expected in str(info.value)
    result = CliRunner().invoke(app, ["sweep", str(path), "--dry-run"])
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert lines == [f"error: {path}: {fieldname}: expected " + lines[0].split(": expected ", 1)[1]]
    assert "Traceback" not in result.output


def test_yaml_syntax_error_and_missing_file(tmp_path: Path) -> None:
    bad = tmp_path / "broken.yaml"
    bad.write_text("artefact: [unclosed\n")
    for path in (bad, tmp_path / "nope.yaml"):
        result = CliRunner().invoke(app, ["sweep", str(path), "--dry-run"])
        assert result.exit_code == 2
        assert len(result.output.strip().splitlines()) == 1 and result.output.startswith(f"error: {path}: ")


def test_unknown_budget_is_one_line(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["sweep", str(PAPER / "table1.yaml"), "--budget", "smok", "--dry-run"])
    assert result.exit_code == 2
    line = result.output.strip()
    assert "\n" not in line and line.startswith("error: ") and line.endswith("got 'smok'")
    assert "budget: expected one of paper, short, smoke, drawbridge-hac-m1, " in line
    assert "(did you mean 'smoke'?)" in line


def test_dry_run_prints_grid_and_costs(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["sweep", str(PAPER / "table1.yaml"), "--dry-run", "--out", str(tmp_path / "s")])
    assert result.exit_code == 0, result.output
    assert "800 runs in 80 processes" in result.output
    assert "1,290,000,000" in result.output  # paper agent-env-steps
    for budget in ("paper", "short", "smoke"):
        assert budget in result.output



PROGRESS_SPEC = """
artefact: progress
title: progress of a sweep
seeds: [0, 1]
overrides: {test_frequency: 1, n_test_episodes: 1, low.learning_starts: 100, top.learning_starts: 100}
blocks:
  - {env: drawbridge, algo: hac, quantile: [null, 0.25]}
render: {kind: curves, panels: algo, lines: [quantile]}
budgets:
  tiny: {steps: 3000, members_per_process: 2}
"""


def test_dry_run_shows_how_far_each_unfinished_process_has_trained(tmp_path: Path) -> None:
    from asrd import runs
    from asrd.experiments.sweeps import store
    from asrd.trainer import open_run
    from asrd.experiments.sweeps.progress import hours_text, steps_text as _fmt_steps

    spec_path = tmp_path / "progress.yaml"
    spec_path.write_text(PROGRESS_SPEC)
    spec = load_spec(spec_path)
    plan = grid.expand(spec, spec.budget("tiny"))
    out = tmp_path / "sweep"
    started, waiting = (store.write_manifest(out, p, "tiny") for p in plan.processes)
    trainer = open_run(plan.processes[0].resolve(), started.path)  # a process stopped part-way
    trainer.run(stop_after_rounds=2)
    trainer.save_checkpoint()
    trained = sorted(m.total_step for m in trainer.members)
    assert 0 < trained[0] < 3000
    result = CliRunner(env={"COLUMNS": "250"}).invoke(app, ["sweep", str(spec_path), "-b", "tiny", "--dry-run",
                                                            "--out", str(out)])
    assert result.exit_code == 0, result.output
    rows = {cells[0]: cells[1:] for line in result.output.splitlines() if line.startswith("│")
            for cells in [[c.strip() for c in line.strip("│").split("│")]] if len(cells) == 6}
    last = {r["member"]: r["env_steps"] for r in runs.read_metrics(started.path)}
    assert sorted(last.values()) == trained  # metrics.csv written at the checkpoint, evaluated each round
    share = f"{100 * trained[0] / 3000:.0f} %"
    assert rows[started.process_id][:3] == ["2", f"{_fmt_steps(trained[0])}–{_fmt_steps(trained[1])}", share]
    assert rows[started.process_id][3].endswith(" h")
    wall = max(r["wall_time_s"] for r in runs.read_metrics(started.path))
    assert rows[started.process_id][4] == hours_text((3000 - trained[0]) * wall / trained[0])
    assert rows[waiting.process_id][:4] == ["2", "not started", "0 %", "—"]
    assert rows[waiting.process_id][4].endswith(" (est.)")  # from the committed Drawbridge HAC runs' speed
    assert "2 runs in 2 unfinished processes" not in result.output and "4 runs in 2 unfinished processes" in result.output
    assert "to finish: 2 processes (1 of them not trained yet, so estimated): about " in " ".join(result.output.split())


def test_progress_row_gives_the_pace_of_the_slowest_member_else_the_estimate() -> None:
    from asrd.experiments.sweeps.progress import Progress, progress_row

    half = Progress((1000, 4000), 1800.0)  # the slowest member trained 1000 steps in half an hour
    assert half.seconds_left(5000) == 4 * 1800.0
    assert progress_row(half, 5000, estimate_s=60.0) == ("1k–4k", "20 %", "0.5 h", "2.0 h")  # the pace wins
    assert Progress((5000, 5000), 10.0).seconds_left(5000) == 0.0
    assert Progress((0, 100), 10.0).seconds_left(5000) is None  # a member with no evaluation yet: no pace
    waiting = Progress((), 0.0, "not started")
    assert progress_row(waiting, 5000) == ("not started", "0 %", "—", "—")
    assert progress_row(waiting, 5000, estimate_s=300.0) == ("not started", "0 %", "—", "5 min (est.)")
    assert progress_row(waiting, 5000, estimate_s=9000.0)[3] == "2.5 h (est.)"
    assert progress_row(Progress((), 0.0, "unreadable: bad row"), 5000, 60.0) == ("unreadable: bad row", "", "", "")


def _benchmark_table(folder: Path, rows: str) -> Path:
    """A results folder whose only content is a throughput table with these rows (env, algo, K, aggregate steps/s)."""
    table = folder / "benchmarks" / "throughput.md"
    table.parent.mkdir(parents=True)
    table.write_text("| env | algo | K | aggregate steps/s |\n|---|---|---|---|\n" + rows)
    return folder


def test_dry_run_adds_the_time_to_finish_from_pace_and_measured_speed(tmp_path: Path) -> None:
    from asrd.experiments.sweeps import store
    from asrd.experiments.sweeps.dry_run import dry_run
    from asrd.experiments.sweeps.progress import hours_text, read_progress
    from asrd.trainer import open_run

    spec_path = tmp_path / "progress.yaml"
    spec_path.write_text(PROGRESS_SPEC.replace("seeds: [0, 1]", "seeds: [0, 1, 2]"))
    spec = load_spec(spec_path)
    plan = grid.expand(spec, spec.budget("tiny"))  # 6 runs: 3 processes of 2 members
    out = tmp_path / "sweep"
    started, waiting = (store.write_manifest(out, p, "tiny") for p in plan.processes[:2])  # the third is new
    trainer = open_run(plan.processes[0].resolve(), started.path)
    trainer.run(stop_after_rounds=2)
    trainer.save_checkpoint()
    pace = read_progress(started.path, 2).seconds_left(3000)
    assert pace is not None and pace > 0
    # 2 members x 3000 steps at 50 agent-env-steps/s (K = 2 lies halfway between the rows K = 1 and K = 4
    # on a log scale): 120 s each
    results = _benchmark_table(tmp_path / "results", "| drawbridge | hac | 1 | 20 |\n| drawbridge | hac | 4 | 80 |\n")
    dry = dry_run(plan, out, jobs=2, results_dir=results)
    rows = {row[0]: row[1:] for row in dry.unfinished}
    assert rows[waiting.process_id] == ("2", "not started", "0 %", "—", "2 min (est.)")
    assert rows[started.process_id][4] == hours_text(pace)
    left = dry.to_finish
    assert (left.processes, left.estimated, left.jobs, left.calibration) == (3, 2, 2, None)
    assert left.core_seconds == pytest.approx(pace + 240)
    # longest first, each on the first free core of two
    assert left.seconds_on_jobs == pytest.approx(max(pace, 240) if pace >= 120 else 120 + pace)
    unmeasured = dry_run(plan, out, results_dir=_benchmark_table(tmp_path / "other", "| pendulum | hac | 2 | 40 |\n"))
    assert unmeasured.to_finish.core_seconds is None and unmeasured.to_finish.seconds_on_jobs is None
    assert {row[0]: row[5] for row in unmeasured.unfinished}[waiting.process_id] == "—"


def test_dry_run_lists_each_run_with_its_member_axes(tmp_path: Path) -> None:
    result = CliRunner(env={"COLUMNS": "250"}).invoke(
        app, ["sweep", str(PAPER / "table1.yaml"), "-b", "drawbridge-hac-m1", "--dry-run", "--list-runs",
              "--out", str(tmp_path / "s")])
    assert result.exit_code == 0, result.output
    spec = load_spec(paper_dir() / "table1.yaml")
    plan = grid.expand(spec, spec.budget("drawbridge-hac-m1"))
    header = next(line for line in result.output.splitlines() if "run id" in line)
    for axis in ("seed", "quantile", "srd_multiplier", "window", "goal_tolerance_scale", "steps"):
        assert axis in header
    for r in plan.runs:
        row = next(line for line in result.output.splitlines() if r.run_id in line and "│" in line)
        cells = [c.strip() for c in row.split("│")[1:-1]]
        q = r.member["quantile"]
        assert cells[3:8] == [str(r.seed), "None" if q is None else f"{q:g}", "1", "1000", "1"], row


def test_budget_can_restrict_env_and_algo() -> None:
    spec = load_spec(paper_dir() / "table1.yaml")
    plan = grid.expand(spec, spec.budget("drawbridge-hac-m1"))
    cells = {(r.env, r.algo, r.member["quantile"], r.member["srd_multiplier"]) for r in plan.runs}
    assert len(plan.runs) == 12 and len(plan.processes) == 1
    assert cells == {("drawbridge", "hac", q, 1.0) for q in (None, 0.1, 0.25, 0.5)}
    assert sorted({r.member["seed"] for r in plan.runs}) == [0, 1, 2]
    assert all(r.steps == 500_000 for r in plan.runs)


def test_a_budget_can_name_its_own_seeds_and_shares_run_ids_with_the_spec_s() -> None:
    spec = load_spec(paper_dir() / "table1.yaml")
    more = grid.expand(spec, spec.budget("drawbridge-hac-m1-10seeds"))
    assert sorted({r.member["seed"] for r in more.runs}) == list(range(10))
    assert {r.member["quantile"] for r in more.runs} == {None, 0.1, 0.25} and len(more.runs) == 30
    assert "seeds 0-9" in spec.budget("drawbridge-hac-m1-10seeds").describe()
    block = {r.run_id for r in grid.expand(spec, spec.budget("drawbridge-hac")).runs}
    shared = {r.run_id for r in more.runs if r.member["seed"] < 5}
    assert len(shared) == 15 and shared <= block  # seeds 0-4 are the whole block's runs, not new ones
    assert not ({r.run_id for r in more.runs} - shared) & block
