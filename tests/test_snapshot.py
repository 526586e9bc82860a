"""paper/snapshot.sh, the progress snapshots of unfinished campaign processes (issue 30), on real
process folders: a snapshot holds no checkpoints, a process trained again from zero keeps its
earlier snapshot beside the new one (a second loss that day too), and a finished process leaves."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SMOKE_PROC = ROOT / "results" / "table1" / "smoke" / "sweep" / "procs" / "drawbridge-hac-1f887e1298"
NAME = "figure-x"


def _snapshot(tree: Path, sweep: Path) -> str:
    """Run the repository's snapshot script from a copy in ``tree`` (it writes under tree/results)."""
    env = {"PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin", "PYTHON": sys.executable,
           "ASRD": str(Path(sys.executable).parent / "asrd"), "MPLBACKEND": "Agg"}
    done = subprocess.run(["bash", str(tree / "paper" / "snapshot.sh"), str(sweep), NAME], env=env,
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def _start_again(proc: Path, when: str) -> None:
    """What a restart from zero leaves: a new first line in starts.jsonl."""
    first = json.loads((proc / "starts.jsonl").read_text().splitlines()[0])
    first["time"] = when
    (proc / "starts.jsonl").write_text(json.dumps(first) + "\n")


def _first_start(snapshot_proc: Path) -> str:
    return json.loads((snapshot_proc / "starts.jsonl").read_text().splitlines()[0])["time"]


def test_snapshots_keep_every_lost_training_and_drop_finished_processes(tmp_path: Path) -> None:
    tree = tmp_path / "tree"
    (tree / "paper").mkdir(parents=True)
    shutil.copy(ROOT / "paper" / "snapshot.sh", tree / "paper" / "snapshot.sh")
    sweep = tmp_path / "sweep"
    proc = sweep / "procs" / SMOKE_PROC.name
    shutil.copytree(SMOKE_PROC, proc)
    (proc / "DONE").unlink()
    (proc / "checkpoints").mkdir()
    (proc / "checkpoints" / "round_0000001.pt").write_bytes(b"state")
    _start_again(proc, "first training")
    progress = tree / "results" / "progress"

    out = _snapshot(tree, sweep)
    snap = progress / NAME / "sweep" / "procs" / proc.name
    assert "1 unfinished processes" in out
    assert (snap / "metrics.csv").read_bytes() == (proc / "metrics.csv").read_bytes()
    assert not (snap / "checkpoints").exists()
    assert proc.name in (progress / NAME / "status.txt").read_text()
    assert (progress / NAME / "curves.png").stat().st_size > 0
    assert [p.name for p in progress.iterdir()] == [NAME]

    _start_again(proc, "second training")
    out = _snapshot(tree, sweep)
    assert "trained again from zero" in out
    lost = sorted(p for p in progress.iterdir() if p.name.startswith(f"{NAME}-lost-"))
    assert len(lost) == 1
    assert _first_start(lost[0] / "sweep" / "procs" / proc.name) == "first training"
    assert "not a result" in (lost[0] / "status.txt").read_text()
    assert _first_start(snap) == "second training"

    _start_again(proc, "third training")
    _snapshot(tree, sweep)
    lost = sorted(p for p in progress.iterdir() if p.name.startswith(f"{NAME}-lost-"))
    assert len(lost) == 2, "a second loss the same day must not replace the first one's snapshot"
    assert sorted(_first_start(d / "sweep" / "procs" / proc.name) for d in lost) == ["first training", "second training"]
    assert _first_start(snap) == "third training"

    (proc / "DONE").write_text("")
    out = _snapshot(tree, sweep)
    assert "0 unfinished processes" in out
    assert not snap.exists()
    assert all((d / "sweep" / "procs" / proc.name).exists() for d in lost), "lost snapshots stay"
