"""Failures a user causes, through the CLI: a bad output path, a corrupt run or sweep folder, a
garbled manifest, and two sweeps started on one folder at once.

Each failure ends in one line ``error: <file>: <what is wrong>`` and exit code 2, and changes
nothing on disk. A real run folder and a real sweep folder are trained once per module (a few
hundred env steps); every case corrupts a copy of one of them.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

import pytest
import typer
from typer.testing import CliRunner

from asrd import runs
from asrd.experiments.sweeps import grid, store
from asrd.experiments.sweeps.spec import load_spec
from asrd_cli.errors import one_line_errors
from asrd_cli.main import app
from lock_waiters import waiting_on

ROOT = Path(__file__).resolve().parents[1]
ASRD = [sys.executable, "-m", "asrd_cli.main"]

SPEC = """
artefact: failures
title: failure cases
seeds: [0, 1]
overrides: {test_frequency: 1, n_test_episodes: 1}
blocks:
  - {env: drawbridge, algo: hac, quantile: [null]}
render: {kind: table, rows: [env, algo, quantile], columns: srd_multiplier}
budgets:
  tiny: {steps: 600, members_per_process: 2}
"""

RACE_SPEC = SPEC.replace("quantile: [null]", "quantile: [null, 0.25]")


def cli(*args: object):
    return CliRunner().invoke(app, [str(a) for a in args])


def assert_one_line_error(result, *needles: str) -> str:
    """Exit code 2, no traceback, one line ``error: ...`` that holds every needle."""
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: "), lines[0]
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


def snapshot(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` with its bytes (but the empty lock files a sweep takes its locks on)."""
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name != store.LOCK}


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished two-member run folder with several checkpoints and subgoal parts."""
    out = tmp_path_factory.mktemp("trained") / "run"
    result = cli("train", "--env", "drawbridge", "--algo", "hac", "--steps", 1200, "--seeds", "0-1",
                 "--quantile", "0.2", "--window", 3, "--set", "test_frequency=1", "--set", "n_test_episodes=1",
                 "--set", "checkpoint_every=1", "--quiet", "--out", out)
    assert result.exit_code == 0, result.output
    assert runs.is_done(out) and len(runs.subgoal_parts(out)) >= 2
    return out


@pytest.fixture(scope="module")
def trained_sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(spec file, finished sweep folder): one process of two runs."""
    root = tmp_path_factory.mktemp("sweep")
    spec = root / "failures.yaml"
    spec.write_text(SPEC)
    sweep = root / "sweep"
    result = subprocess.run(ASRD + ["sweep", str(spec), "--budget", "tiny", "--out", str(sweep)], cwd=ROOT,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    (proc,) = (sweep / "procs").iterdir()
    assert runs.is_done(proc) and runs.subgoal_parts(proc)
    return spec, sweep


# ----------------------------------------------------------------------------- corruptions

def _truncate(path: Path) -> Path:
    """Cut a file in the middle of a line, as a crash while copying it would."""
    data = path.read_bytes()
    cut = len(data) // 2
    while data[cut - 1:cut] == b"\n":
        cut += 1
    path.write_bytes(data[:cut])
    return path


def _replace(path: Path, old: str, new: str) -> Path:
    text = path.read_text()
    assert old in text, (old, path)
    path.write_text(text.replace(old, new, 1))
    return path


def _overwrite_middle(path: Path) -> Path:
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 64] = b"\xaa" * 64
    path.write_bytes(bytes(data))
    return path


def _drop_last_lines(path: Path) -> Path:
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:-2]))
    return path


def _first_part(run_dir: Path) -> Path:
    return runs.subgoal_parts(run_dir)[0][1]


# name: (corrupt the run folder and return the bad file, words the message must hold)
RUN_CORRUPTIONS: dict[str, tuple[Callable[[Path], Path], str]] = {
    "config-truncated": (lambda d: _truncate(d / "config.yaml"), "truncated"),
    "config-garbled-yaml": (lambda d: _replace(d / "config.yaml", "algo: hac", "algo: [hac"), "not valid YAML"),
    "config-garbled-bytes": (lambda d: _overwrite_middle(d / "config.yaml"), "garbled"),
    "config-bad-value": (lambda d: _replace(d / "config.yaml", "algo: hac", "algo: ddpg"), "algo: expected one of"),
    "config-unknown-version": (lambda d: _replace(d / "config.yaml", "run_folder_format: 1", "run_folder_format: 2"),
                               "versions.run_folder_format: expected 1"),
    "metrics-truncated": (lambda d: _truncate(d / "metrics.csv"), "truncated"),
    "metrics-lost-rows": (lambda d: _drop_last_lines(d / "metrics.csv"), "has no evaluation at env step"),
    "metrics-garbled": (lambda d: _replace(d / "metrics.csv", "\n0,1,", "\nzero,1,"), "line 2: member: expected a number"),
    "learner-truncated": (lambda d: _truncate(d / "learner.csv"), "truncated"),
    "learner-garbled": (lambda d: _replace(d / "learner.csv", ",top,", ",middle,"), "level: expected top or low"),
    "summary-truncated": (lambda d: _truncate(d / "summary.json"), "not valid JSON"),
    "summary-garbled": (lambda d: _replace(d / "summary.json", '"final_success"', '"final_succes"'),
                        "final_success: expected a list"),
    "summary-bad-status": (lambda d: _replace(d / "summary.json", '"status": "finished"', '"state": "finished"'),
                           "member_status: expected a mapping with a status per member"),
    "starts-truncated": (lambda d: _truncate(d / "starts.jsonl"), "truncated"),
    "starts-garbled": (lambda d: _replace(d / "starts.jsonl", '"versions": {', '"versions": 7, "was": {'),
                       "line 1: expected an object with a versions object"),
    "part-truncated": (lambda d: _truncate(_first_part(d)), "truncated or garbled"),
    "part-garbled": (lambda d: _overwrite_middle(_first_part(d)), "truncated or garbled"),
    "part-not-npz": (lambda d: _first_part(d).write_text("text\n") and _first_part(d), "not an npz archive"),
}


def _proc(sweep: Path) -> Path:
    (proc,) = (sweep / "procs").iterdir()
    return proc


SWEEP_CORRUPTIONS: dict[str, tuple[Callable[[Path], Path], str]] = {
    **{f"finished-run-{name}": (lambda s, f=fn: f(_proc(s)), words) for name, (fn, words) in RUN_CORRUPTIONS.items()},
    "manifest-truncated": (lambda s: _truncate(_proc(s) / "process.json"), "not valid JSON"),
    "manifest-garbled": (lambda s: _replace(_proc(s) / "process.json", '"runs":', '"rums":'), "runs: expected a list"),
    "manifest-missing": (lambda s: (_proc(s) / "process.json").unlink() or _proc(s) / "process.json",
                         "missing, but the process folder holds files"),
    "sweep-json-truncated": (lambda s: _truncate(s / "sweep.json"), "not valid JSON"),
}


def test_a_json_record_that_is_not_json_names_where_it_breaks(tmp_path: Path) -> None:
    path = tmp_path / "summary.json"
    path.write_text('{"final_success": [0.5],\n "member_status": "stop')
    with pytest.raises(runs.RunFolderError) as info:
        runs.read_json(path)
    assert str(info.value) == (f"{path}: truncated or garbled: not valid JSON "
                               "(Unterminated string starting at: line 2, column 19)")


def test_the_trained_folders_read_back(trained_run: Path, trained_sweep: tuple[Path, Path]) -> None:
    """The folders every case corrupts are sound: each failure below is the corruption's doing."""
    runs.check_run_folder(trained_run)
    runs.check_run_folder(_proc(trained_sweep[1]))


@pytest.mark.parametrize("change", ["rename", "truncate", "new-part"])
def test_a_remembered_folder_is_read_again_once_a_file_changes(trained_run: Path, tmp_path: Path,
                                                               monkeypatch: pytest.MonkeyPatch, change: str) -> None:
    """With SETTLED_S = 0 the fresh copy counts as settled, so its passing check is remembered; a
    file replaced by a rename (as every write of ours is), cut short, or added is read next time."""
    monkeypatch.setattr(runs, "SETTLED_S", 0.0)
    run = Path(shutil.copytree(trained_run, tmp_path / "run"))
    runs.check_run_folder(run)
    runs.check_run_folder(run)  # remembered: passes again
    part = _first_part(run)
    if change == "rename":
        garbled = tmp_path / "garbled.npz"
        shutil.copyfile(part, garbled)
        _overwrite_middle(garbled).replace(part)
    elif change == "truncate":
        _truncate(part)
    else:
        part = run / "subgoals" / "part_99999999.npz"
        part.write_text("text\n")
    with pytest.raises(runs.RunFolderError) as info:
        runs.check_run_folder(run)
    assert str(info.value).startswith(str(part))


RUN_COMMANDS: dict[str, Callable[[Path, Path], list[object]]] = {
    "train --resume": lambda run, tmp: ["train", "--resume", run, "--quiet"],
    "evaluate": lambda run, tmp: ["evaluate", run, "--episodes", 1],
    "summarize": lambda run, tmp: ["summarize", run],
    "plot curves": lambda run, tmp: ["plot", "curves", run, "--out", tmp / "curves.png"],
    "plot histograms": lambda run, tmp: ["plot", "histograms", run, "--out", tmp / "histograms.png"],
}


@pytest.mark.parametrize("command", RUN_COMMANDS)
@pytest.mark.parametrize("corruption", RUN_CORRUPTIONS)
def test_corrupt_run_folder_is_one_line_naming_the_file(trained_run: Path, tmp_path: Path, corruption: str,
                                                        command: str) -> None:
    run = tmp_path / "run"
    shutil.copytree(trained_run, run)
    corrupt, words = RUN_CORRUPTIONS[corruption]
    bad = corrupt(run)
    before = snapshot(run)
    assert_one_line_error(cli(*RUN_COMMANDS[command](run, tmp_path)), f"error: {bad}: ", words)
    assert snapshot(run) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no plot written


def test_resume_checks_an_unfinished_run_before_training(trained_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(trained_run, run)
    (run / "DONE").unlink()
    (run / "summary.json").unlink()
    bad = _overwrite_middle(_first_part(run))
    before = snapshot(run)
    assert_one_line_error(cli("train", "--resume", run, "--quiet"), f"error: {bad}: truncated or garbled")
    assert snapshot(run) == before
    # a sound unfinished run resumes: its last checkpoint is the end of training, so it only finishes
    shutil.copyfile(trained_run / "subgoals" / bad.name, bad)
    result = cli("train", "--resume", run, "--quiet")
    assert result.exit_code == 0, result.output
    assert runs.is_done(run) and runs.read_summary(run) == runs.read_summary(trained_run)


SWEEP_COMMANDS: dict[str, Callable[[Path, Path, Path], list[object]]] = {
    "sweep": lambda spec, sweep, tmp: ["sweep", spec, "--budget", "tiny", "--out", sweep],
    "reproduce": lambda spec, sweep, tmp: ["reproduce", spec, "--budget", "tiny", "--sweep-dir", sweep,
                                           "--results-dir", tmp / "results"],
    "plot table": lambda spec, sweep, tmp: ["plot", "table", sweep],
    "plot curves": lambda spec, sweep, tmp: ["plot", "curves", sweep, "--out", tmp / "curves.png"],
}


@pytest.mark.parametrize("command", SWEEP_COMMANDS)
@pytest.mark.parametrize("corruption", SWEEP_CORRUPTIONS)
def test_corrupt_sweep_folder_is_one_line_naming_the_file(trained_sweep: tuple[Path, Path], tmp_path: Path,
                                                          corruption: str, command: str) -> None:
    if corruption.startswith("sweep-json") and command == "plot curves":
        pytest.skip("plot curves does not read sweep.json")
    spec, trained = trained_sweep
    sweep = tmp_path / "sweep"
    shutil.copytree(trained, sweep)
    corrupt, words = SWEEP_CORRUPTIONS[corruption]
    bad = corrupt(sweep)
    before = snapshot(sweep)
    assert_one_line_error(cli(*SWEEP_COMMANDS[command](spec, sweep, tmp_path)), f"error: {bad}: ", words)
    assert snapshot(sweep) == before  # no second process for the runs of a garbled manifest, nothing rewritten
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep"]


def test_garbled_manifest_of_an_unstarted_process_starts_no_second_process(tmp_path: Path) -> None:
    """The sweep used to skip a manifest it could not read and start new processes for its runs."""
    spec_path = tmp_path / "failures.yaml"
    spec_path.write_text(SPEC)
    spec = load_spec(spec_path)
    rec = store.write_manifest(tmp_path / "sweep", grid.expand(spec, spec.budget("tiny")).processes[0], "tiny")
    bad = _truncate(rec.path / store.MANIFEST)
    before = snapshot(tmp_path / "sweep")
    assert_one_line_error(cli("sweep", spec_path, "--budget", "tiny", "--out", tmp_path / "sweep"),
                          f"error: {bad}: truncated or garbled: not valid JSON")
    assert snapshot(tmp_path / "sweep") == before and [p.name for p in (tmp_path / "sweep" / "procs").iterdir()] == [
        rec.path.name]


def test_sound_sweep_folder_reproduces_and_renders_again(trained_sweep: tuple[Path, Path], tmp_path: Path) -> None:
    spec, trained = trained_sweep
    sweep = tmp_path / "sweep"
    shutil.copytree(trained, sweep)
    for _ in range(2):  # the second time the results folder exists and is replaced
        result = cli("reproduce", spec, "--budget", "tiny", "--sweep-dir", sweep, "--results-dir", tmp_path / "results")
        assert result.exit_code == 0, result.output
        assert "0 missing" in result.output
    assert "| Drawbridge |" in (tmp_path / "results" / "failures" / "tiny" / "table.md").read_text()
    assert cli("plot", "table", sweep).exit_code == 0
    assert (sweep / "results" / "tiny" / "table.md").exists()


# ----------------------------------------------------------------------------- output paths

@pytest.fixture()
def foreign(tmp_path: Path) -> tuple[Path, Path]:
    """(a plain file, a folder of someone else's files)."""
    a_file = tmp_path / "notes.txt"
    a_file.write_text("keep me\n")
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("keep me too\n")
    return a_file, folder


TRAIN = ["train", "--env", "drawbridge", "--algo", "hac", "--steps", 600, "--quiet"]

# name: (arguments from (file, folder, run, spec, sweep, tmp), words the message must hold)
OUTPUT_CASES: dict[str, tuple[Callable[..., list[object]], str]] = {
    "train --out a file": (lambda f, d, run, spec, sweep, tmp: TRAIN + ["--out", f], "--out: {f} is a file"),
    "train --out a foreign folder": (lambda f, d, run, spec, sweep, tmp: TRAIN + ["--out", d],
                                     "--out: {d} holds files but is not a run folder"),
    "train --out below a file": (lambda f, d, run, spec, sweep, tmp: TRAIN + ["--out", f / "run"],
                                 "{f} is a file, not a folder"),
    "train --out a run of another config": (
        lambda f, d, run, spec, sweep, tmp: TRAIN + ["--out", run], "--out: {run} holds a run with another configuration"),
    "sweep --out a file": (lambda f, d, run, spec, sweep, tmp: ["sweep", spec, "-b", "tiny", "--out", f],
                           "--out: {f} is a file"),
    "sweep --out a foreign folder": (lambda f, d, run, spec, sweep, tmp: ["sweep", spec, "-b", "tiny", "--out", d],
                                     "--out: {d} holds files but is not a sweep folder"),
    "sweep --dry-run --out a run folder": (
        lambda f, d, run, spec, sweep, tmp: ["sweep", spec, "-b", "tiny", "--dry-run", "--out", run],
        "--out: {run} holds files but is not a sweep folder"),
    "reproduce --sweep-dir a file": (
        lambda f, d, run, spec, sweep, tmp: ["reproduce", spec, "-b", "tiny", "--sweep-dir", f], "--sweep-dir: {f} is a file"),
    "reproduce --sweep-dir a foreign folder": (
        lambda f, d, run, spec, sweep, tmp: ["reproduce", spec, "-b", "tiny", "--sweep-dir", d],
        "--sweep-dir: {d} holds files but is not a sweep folder"),
    "reproduce --results-dir a file": (
        lambda f, d, run, spec, sweep, tmp: ["reproduce", spec, "-b", "tiny", "--sweep-dir", tmp / "new",
                                             "--results-dir", f], "{f} is a file, not a folder"),
    "reproduce --results-dir holding a foreign folder": (
        lambda f, d, run, spec, sweep, tmp: ["reproduce", spec, "-b", "tiny", "--sweep-dir", tmp / "new",
                                             "--results-dir", _foreign_results(d)],
        "--results-dir: {d}/failures/tiny holds files but is not a results folder"),
    "summarize --out a folder": (lambda f, d, run, spec, sweep, tmp: ["summarize", run, "--out", d],
                                 "--out: {d} is a folder; expected a file name"),
    "plot curves --out a folder": (lambda f, d, run, spec, sweep, tmp: ["plot", "curves", run, "--out", d],
                                   "--out: {d} is a folder"),
    "plot curves --out whose PNG is a folder": (
        lambda f, d, run, spec, sweep, tmp: ["plot", "curves", run, "--out", _folder_named(d / "c.png").with_suffix(".pdf")],
        "--out: {d}/c.png is a folder"),
    "plot histograms --out below a file": (
        lambda f, d, run, spec, sweep, tmp: ["plot", "histograms", run, "--out", f / "h.png"],
        "--out: {f}/h.png: {f} is a file, not a folder"),
    "plot table --out a foreign folder": (lambda f, d, run, spec, sweep, tmp: ["plot", "table", sweep, "--out", d],
                                          "--out: {d} holds files but is not a results folder"),
    "plot table --out a file": (lambda f, d, run, spec, sweep, tmp: ["plot", "table", sweep, "--out", f],
                                "--out: {f} is a file"),
    "evaluate --gif a folder": (lambda f, d, run, spec, sweep, tmp: ["evaluate", run, "--gif", d],
                                "--gif: {d} is a folder"),
    "envs check --out a folder": (lambda f, d, run, spec, sweep, tmp: ["envs", "check", "--out", d],
                                  "--out: {d} is a folder"),
    "envs render --out-dir a file": (lambda f, d, run, spec, sweep, tmp: ["envs", "render", "--out-dir", f],
                                     "--out-dir: {f} is a file"),
}


def _folder_named(path: Path) -> Path:
    path.mkdir()
    return path


def _foreign_results(folder: Path) -> Path:
    """A results folder whose <artefact>/<budget> subfolder holds someone else's files."""
    (folder / "failures" / "tiny").mkdir(parents=True)
    (folder / "failures" / "tiny" / "draft.md").write_text("keep\n")
    return folder


@pytest.mark.parametrize("case", OUTPUT_CASES)
def test_bad_output_path_is_one_line_and_changes_nothing(trained_run: Path, trained_sweep: tuple[Path, Path],
                                                         foreign: tuple[Path, Path], tmp_path: Path, case: str) -> None:
    a_file, folder = foreign
    spec, sweep = trained_sweep
    run = tmp_path / "run"
    shutil.copytree(trained_run, run)
    make_args, words = OUTPUT_CASES[case]
    args = make_args(a_file, folder, run, spec, sweep, tmp_path)
    before = {p: snapshot(p) for p in (folder, run, sweep)} | {a_file: a_file.read_bytes()}
    assert_one_line_error(cli(*args), words.format(f=a_file, d=folder, run=run))
    assert {p: snapshot(p) for p in (folder, run, sweep)} | {a_file: a_file.read_bytes()} == before
    assert not (tmp_path / "new").exists()


def test_good_output_paths_still_work(trained_run: Path, tmp_path: Path) -> None:
    """A finished run folder named again is left alone; an output file is replaced when run again."""
    result = cli("train", "--env", "drawbridge", "--algo", "hac", "--steps", 1200, "--seeds", "0-1", "--quantile", "0.2",
                 "--window", 3, "--set", "test_frequency=1", "--set", "n_test_episodes=1", "--set",
                 "checkpoint_every=1", "--quiet", "--out", trained_run)
    assert result.exit_code == 0 and "already finished" in result.output, result.output
    out = tmp_path / "curves.png"
    out.write_bytes(b"old")
    result = cli("plot", "curves", trained_run, "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli("summarize", trained_run, "--out", empty / "table.md").exit_code == 0


# ----------------------------------------------------------------------------- formats

def test_run_folders_record_their_format_and_old_folders_read_as_format_1(trained_run: Path) -> None:
    assert runs.read_config(trained_run)["versions"]["run_folder_format"] == runs.RUN_FOLDER_FORMAT == 1
    kept = [p.parent for p in (ROOT / "results").rglob("config.yaml")]
    formats = [runs.read_config(d)["versions"].get("run_folder_format") for d in kept]
    assert None in formats and set(formats) <= {None, 1}  # folders from before the field, and of format 1
    for run_dir in kept:  # every run folder this project has kept reads back as format 1
        runs.check_run_folder(run_dir)


# ----------------------------------------------------------------------------- the one-line path

def test_only_project_errors_take_the_one_line_path() -> None:
    @one_line_errors
    def corrupt() -> None:
        raise runs.RunFolderError(Path("run/metrics.csv"), "truncated: its last line is incomplete")

    @one_line_errors
    def bug() -> None:
        raise KeyError("a bug")

    with pytest.raises(typer.Exit) as info:
        corrupt()
    assert info.value.exit_code == 2
    with pytest.raises(KeyError):
        bug()


def test_every_command_has_the_one_line_path() -> None:
    def commands(t: typer.Typer):
        yield from (c.callback for c in t.registered_commands)
        for group in t.registered_groups:
            yield from commands(group.typer_instance)
            if group.typer_instance.registered_callback is not None:
                yield group.typer_instance.registered_callback.callback

    found = [c for c in commands(app) if c is not None]
    assert len(found) >= 10
    unguarded = [c.__name__ for c in found if getattr(c, "__wrapped__", None) is None]
    assert unguarded == []


# ----------------------------------------------------------------------------- two sweeps at once

@pytest.mark.slow
def test_two_sweeps_started_at_once_train_every_run_once(tmp_path: Path) -> None:
    spec_path = tmp_path / "race.yaml"
    spec_path.write_text(RACE_SPEC)
    out = tmp_path / "sweep"
    out.mkdir()
    base = ASRD + ["sweep", str(spec_path), "--budget", "tiny", "--out", str(out)]
    # the two group the runs differently (2 and 1 per process), so without a lock each would
    # write its own processes for the same runs and train every run twice
    commands = [base, base + ["--members-per-process", "1"]]
    with store.locked(out / store.LOCK):  # hold both at the door, then let them in together
        sweeps = [subprocess.Popen(c, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                  for c in commands]
        deadline = time.time() + 120
        while waiting_on(out / store.LOCK) < 2 and time.time() < deadline:
            assert all(s.poll() is None for s in sweeps), [s.communicate() for s in sweeps]
            time.sleep(0.05)
        assert waiting_on(out / store.LOCK) == 2
    outputs = [s.communicate(timeout=600) for s in sweeps]
    assert [s.returncode for s in sweeps] == [0, 0], outputs

    spec = load_spec(spec_path)
    planned = sorted(r.run_id for r in grid.expand(spec, spec.budget("tiny")).runs)
    manifests = [store.read_manifest(p) for p in sorted((out / "procs").iterdir())]
    assert sorted(r["run_id"] for m in manifests for r in m["runs"]) == planned  # each run in one process
    for m in manifests:
        proc = out / "procs" / m["process_id"]
        assert runs.is_done(proc)
        assert (proc / store.LOG).read_text().count(" start ") == 1  # one trainer start per process
    assert len({len(m["runs"]) for m in manifests}) == 1  # one sweep's grouping, not a mix
