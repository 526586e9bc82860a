"""Project checks: CI runs exactly the README's test command; the CLI answers bad input in one line."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    return re.findall(r"```bash\n(.+?)\n```", (ROOT / "README.md").read_text())


def test_ci_runs_the_readme_test_command_verbatim() -> None:
    commands = readme_commands()
    assert len(commands) >= 2
    test_command = commands[1]
    assert "pytest" in test_command
    ci_lines = (ROOT / ".ci" / "run").read_text().splitlines()
    assert test_command in ci_lines


def _readme_section(title: str) -> str:
    text = (ROOT / "README.md").read_text()
    start = text.index(f"{title}\n")
    end = text.find("\n#", start + len(title))
    return text[start:end if end >= 0 else len(text)]


def test_the_readme_layout_names_every_module_where_it_is() -> None:
    block = _readme_section("## Layout")
    lines = block.splitlines()
    for module in sorted((ROOT / "asrd").glob("*.py")):
        if module.stem != "__init__":
            assert re.search(rf"\b{module.stem}\.py\b", block), f"README Layout lacks asrd/{module.name}"
    for package in sorted(p for p in (ROOT / "asrd" / "experiments").iterdir() if (p / "__init__.py").exists()):
        # the package's line and its continuation lines (up to the next entry) name each of its modules
        at = next(i for i, line in enumerate(lines) if line.strip().startswith(f"{package.name}/"))
        entry = [lines[at]] + [line for line in lines[at + 1:] if line.startswith(" " * 20)][:3]
        listed = set(re.findall(r"\w+", " ".join(entry).split(":", 1)[-1]))
        modules = {m.stem for m in package.glob("*.py")} - {"__init__"}
        assert modules <= listed, f"README Layout lacks {sorted(modules - listed)} under {package.name}/"


def test_every_place_the_readme_points_to_exists() -> None:
    table = _readme_section("### Where to find it")
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| what")]
    assert len(rows) >= 6
    for row in rows:
        where = row.split("|")[2]
        for path, names in re.findall(r"`([\w/]+\.(?:py|yaml))`(?:,| \(|:)?\s*((?:`[\w.]+`(?:, | / |: | )?)*)", where):
            source = (ROOT / path).read_text()
            for name in re.findall(r"`([\w.]+)`", names):
                defined = name.split(".")[-1]
                assert re.search(rf"(def|class) {defined}\b", source), f"README: {name} is not in {path}"


def test_torch_is_pinned() -> None:
    assert '"torch==2.13.0"' in (ROOT / "pyproject.toml").read_text()


def _asrd(*args: str):
    """Run the CLI in-process, as a user would type it."""
    from typer.testing import CliRunner

    from asrd_cli.main import app

    return CliRunner().invoke(app, list(args))


@pytest.mark.parametrize("args, field", [
    (["train", "--env", "nope"], "env"),
    (["train", "--quantile", "1.5"], "--quantile"),
    (["train", "--quantile", "abc"], "--quantile"),
    (["train", "--set", "low.lrr=3"], "low.lrr"),
    (["train", "--set", "low.lr=-1"], "low.lr"),
    (["train", "--seeds", "x-y"], "--seeds"),
    (["train", "--srd-multiplier", "-2"], "srd_multiplier"),
    (["train", "--goal-tolerance-scale", "0"], "goal_tolerance_scale"),
    (["train", "--algo", "ddpg"], "algo"),
    (["train", "--algo", "hits", "--set", "low.her_strategy=episode"], "low.her_strategy"),
    (["evaluate", "/nonexistent/run"], "run_dir"),
])
def test_cli_bad_input_gives_one_line_error_naming_the_field(args: list[str], field: str) -> None:
    result = _asrd(*args)
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    lines = [ln for ln in result.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, lines
    assert lines[0].startswith("error:") and field in lines[0], lines[0]


SCRIPTS = sorted([*ROOT.glob("paper/*.sh"), *ROOT.glob("benchmarks/*.sh")])


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_campaign_scripts_parse(script: Path) -> None:
    checked = subprocess.run(["bash", "-n", str(script)], capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr


def test_every_campaign_item_and_beyond_sweep_names_a_budget_of_its_spec() -> None:
    from asrd.experiments.sweeps.spec import load_spec

    items = re.findall(r"^item (\S+) (\S+)", (ROOT / "paper" / "campaign.sh").read_text(), re.MULTILINE)
    assert len(items) >= 5
    for artefact, budget in items:
        load_spec(ROOT / "paper" / f"{artefact}.yaml").budget(budget)  # a SpecError names a missing one
    sweeps = re.findall(r"sweep paper/(\S+)\.yaml --budget (\S+)", (ROOT / "paper" / "beyond.sh").read_text())
    assert sweeps
    for artefact, budget in sweeps:
        load_spec(ROOT / "paper" / f"{artefact}.yaml").budget(budget)


def _logging_stand_in(tmp_path: Path) -> tuple[Path, Path]:
    """An executable that appends its arguments to a log, standing in for a command that trains for hours."""
    log = tmp_path / "calls.log"
    stand_in = tmp_path / "stand_in"
    stand_in.write_text(f'#!/usr/bin/env bash\necho "$*" >> {log}\n')
    stand_in.chmod(0o755)
    return stand_in, log


def test_beyond_sh_trains_nothing_already_committed_when_its_out_dir_is_lost(tmp_path: Path) -> None:
    """Run against an empty OUT_DIR, ``paper/beyond.sh`` skips a committed ablation and seeds a committed
    tuning and a sweep's committed finished processes from the results folder, so only what is missing
    trains. ``asrd`` is replaced by a script that logs its arguments (each real item trains for hours);
    the committed tuning is the real Drawbridge one."""
    fake_asrd, log = _logging_stand_in(tmp_path)
    results = tmp_path / "results"
    (results / "ablate" / "ur5reacher-precise").mkdir(parents=True)
    (results / "ablate" / "ur5reacher-precise" / "final_eps.md").write_text("committed")
    shutil.copytree(ROOT / "results" / "tune" / "drawbridge-hac", results / "tune" / "drawbridge-hac")
    procs = results / "table1" / "pendulum-hac-m1" / "sweep" / "procs"
    for proc, done in (("pendulum-hac-aaaa", True), ("pendulum-hac-bbbb", False)):
        (procs / proc).mkdir(parents=True)
        (procs / proc / ("DONE" if done else "train.log")).write_text("")
    out = tmp_path / "out"
    env = {**os.environ, "ASRD": str(fake_asrd), "PYTHON": sys.executable, "RESULTS": str(results)}
    done = subprocess.run(["bash", str(ROOT / "paper" / "beyond.sh"), str(out)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    calls = log.read_text().splitlines()
    assert not [call for call in calls if call.startswith("ablate")]
    seeded = out / "tune-drawbridge-hac"
    assert (seeded / "run" / "DONE").exists()
    assert (seeded / "tune.json").read_text() == (results / "tune" / "drawbridge-hac" / "tune.json").read_text()
    assert sorted(p.name for p in (out / "sweep" / "procs").iterdir()) == ["pendulum-hac-aaaa"]
    tunings = [call for call in calls if call.startswith("tune-q")]
    # the committed tuning chose q = 0.05, outside the grid it is checked against, so it is confirmed
    assert any("--env drawbridge" in call and "--confirm-seeds 3-7" in call for call in tunings)
    assert any("--env ur5reacher" in call for call in tunings)
    assert [call for call in calls if call.startswith("sweep paper/table1.yaml --budget pendulum-hac-m1")]
    (results / "ablate" / "ur5reacher-precise" / "final_eps.md").unlink()  # not committed: trained
    log.unlink()
    subprocess.run(["bash", str(ROOT / "paper" / "beyond.sh"), str(out)], env=env, capture_output=True, timeout=120)
    assert [call for call in log.read_text().splitlines() if call.startswith("ablate final-eps")]


def test_external_campaign_seeds_a_lost_out_dir_from_the_committed_runs(tmp_path: Path) -> None:
    """A run committed (finished) is copied into an OUT_DIR that lacks it before its command runs, so
    the command finds it finished; an unfinished committed folder and a run already in OUT_DIR are
    left alone. ``asrd`` and ``python`` are replaced by scripts that log their arguments."""
    logger, log = _logging_stand_in(tmp_path)
    committed = tmp_path / "committed"
    for name, done in (("pointmaze-hac-fixed", True), ("pointmaze-sac_her-s0", True), ("antmaze-hits-fixed", False)):
        (committed / name).mkdir(parents=True)
        (committed / name / "metrics.csv").write_text(name)
        if done:
            (committed / name / "DONE").write_text("")
    out = tmp_path / "out"
    (out / "runs" / "pointmaze-sac_her-s0").mkdir(parents=True)  # already here: not overwritten
    env = {**os.environ, "ASRD": str(logger), "PYTHON": str(logger), "COMMITTED_RUNS": str(committed)}
    done = subprocess.run(["bash", str(ROOT / "benchmarks" / "external_campaign.sh"), str(out)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (out / "runs" / "pointmaze-hac-fixed" / "metrics.csv").read_text() == "pointmaze-hac-fixed"
    assert not (out / "runs" / "pointmaze-sac_her-s0" / "metrics.csv").exists()
    assert not (out / "runs" / "antmaze-hits-fixed").exists()
    calls = log.read_text().splitlines()
    assert sum(call.startswith("train --env-id") for call in calls) == 6  # each hierarchical run still asked
    assert sum("flat_baseline.py" in call for call in calls) == 8


def test_campaign_sh_starts_from_the_committed_finished_processes(tmp_path: Path) -> None:
    """``paper/campaign.sh`` copies the finished process folders of the artefacts' committed sweeps into
    its sweep folder before its first sweep, and nothing else (an unfinished one, an ablation's, one
    already there). ``asrd`` is replaced by a script that logs its arguments."""
    fake_asrd, log = _logging_stand_in(tmp_path)
    results, sweep = tmp_path / "results", tmp_path / "sweep"
    for folder, done in (("table1/drawbridge-hac/sweep/procs/drawbridge-hac-1", True),
                         ("table1/drawbridge-hac/sweep/procs/drawbridge-hac-2", False),
                         ("figure4/paper/sweep/procs/ur5reacher-hac-3", True),
                         ("figure4/paper/sweep/procs/ur5reacher-hac-4", True),
                         ("ablate/drawbridge-hac-m1/sweep/procs/drawbridge-hac-5", True)):
        (results / folder).mkdir(parents=True)
        (results / folder / ("DONE" if done else "train.log")).write_text("committed")
    (sweep / "procs" / "ur5reacher-hac-4").mkdir(parents=True)  # already here: left as it is
    env = {**os.environ, "ASRD": str(fake_asrd), "RESULTS": str(results)}
    done = subprocess.run(["bash", str(ROOT / "paper" / "campaign.sh"), str(sweep)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (sweep / "procs").iterdir()) == ["drawbridge-hac-1", "ur5reacher-hac-3",
                                                                    "ur5reacher-hac-4"]
    assert (sweep / "procs" / "drawbridge-hac-1" / "DONE").read_text() == "committed"
    assert not (sweep / "procs" / "ur5reacher-hac-4" / "DONE").exists()
    assert log.read_text().splitlines()[0].startswith("sweep paper/table1.yaml --budget drawbridge-hac ")


def test_no_help_text_holds_what_rich_would_swallow_as_markup() -> None:
    """Typer renders help with rich, which drops "[default: ...]" (any "[" then a lowercase letter) as
    an unknown markup tag; a default is shown with ``show_default`` instead."""
    import typer.main

    from asrd_cli.main import app

    def walk(command, path):
        yield path, command
        for name, sub in getattr(command, "commands", {}).items():
            yield from walk(sub, f"{path} {name}")

    markup = re.compile(r"\[[a-z#/@]")
    texts = [(path, "(command)", command.help or "") for path, command in walk(typer.main.get_command(app), "asrd")]
    texts += [(path, param.name, getattr(param, "help", None) or "")
              for path, command in walk(typer.main.get_command(app), "asrd") for param in command.params]
    assert len(texts) > 100
    assert [(path, name) for path, name, text in texts if markup.search(text)] == []
