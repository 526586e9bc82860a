"""benchmarks/member_identity.py: the same member trained in two processes is found identical, a changed one is not."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

from asrd_cli.main import app

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"steps": 2000, "test_frequency": 2, "n_test_episodes": 1, "checkpoint_every": 4,
         "low.batch_size": 64, "top.batch_size": 32, "low.learning_starts": 0, "top.learning_starts": 0}


def _train(out: Path, seeds: str, **changes: int) -> None:
    result = CliRunner().invoke(app, ["train", "--env", "drawbridge", "--algo", "hac", "--quantile", "0.25",
                                      "--seeds", seeds, "--quiet", "--out", str(out)]
                                + [f"--set={k}={v}" for k, v in {**SMALL, **changes}.items()])
    assert result.exit_code == 0, result.output


def _check(*paths: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "member_identity.py"), *map(str, paths)],
                          capture_output=True, text=True)


def test_a_member_of_two_processes_is_identical_and_a_changed_record_is_found(tmp_path: Path) -> None:
    pair, alone = tmp_path / "pair", tmp_path / "alone"
    _train(pair, "3,5")
    _train(alone, "5", checkpoint_every=3)  # how often a run checkpoints is not what it computes
    same = _check(pair, alone)
    assert same.returncode == 0, same.stdout + same.stderr
    rows = [line for line in same.stdout.splitlines() if line.startswith("| 0.25 |")]
    assert len(rows) == 1 and rows[0].startswith("| 0.25 | 5 | 1 | alone member 0 |") and rows[0].endswith("| identical | — | none |")
    for record, column in (("metrics.csv", "mean_subgoal_distance"), ("learner.csv", "q")):
        path = alone / record
        original = path.read_text()
        lines = original.splitlines()
        at = lines[0].split(",").index(column)
        n = max(i for i, line in enumerate(lines[1:], start=1) if math.isfinite(float(line.split(",")[at])))
        fields = lines[n].split(",")
        fields[at] = repr(float(fields[at]) + 1e-9)
        path.write_text("\n".join(lines[:n] + [",".join(fields)] + lines[n + 1:]) + "\n")
        changed = _check(pair, alone)
        assert changed.returncode == 1 and "| DIFFERENT |" in changed.stdout, record
        assert f"| {record} {column} at env step " in changed.stdout, changed.stdout  # names where they part
        path.write_text(original)


def test_a_folder_that_is_not_a_run_gets_one_line_naming_the_argument(tmp_path: Path) -> None:
    run = tmp_path / "run"
    _train(run, "5")
    not_a_sweep = tmp_path / "missing"
    for args, named, bad in (((tmp_path, run), "run_dir", tmp_path), ((run, not_a_sweep), "others", not_a_sweep)):
        result = _check(*args)
        assert result.returncode == 2 and result.stdout == "", result.stdout + result.stderr
        assert result.stderr.count("\n") == 1 and result.stderr.startswith(f"{named}: {bad} "), result.stderr
