"""The sweep folder: which trainer process holds which run, and in what state it is.

Layout of ``SWEEP/``::

    spec.yaml                    copy of the spec last swept into this folder
    sweep.json                   the artefact and the budgets swept into this folder
    .lock                        held (flock) while a driver reads the folder, plans, writes manifests and (Slurm) submits
    procs/<process id>/          one trainer run folder (see ``asrd.runs``) per process, plus
        process.json             the manifest: env, algo, overrides, and the run id of every member
        train.log                stdout and stderr of the trainer
        FAILED                   JSON {error, log, time} when the trainer raised; removed on retry
        slurm_job                the id of the Slurm job last submitted for it (``slurm``)
        .lock                    held (flock) while a trainer works in the folder

The manifest is written atomically *before* training starts, so a sweep killed at any moment
finds every run it had started, resumes those processes as they were, and never creates a second
process for a run that already has one. A manifest that cannot be read is an error
(``RunFolderError``), never skipped: skipping it would start a second process for its runs. A
process folder without a manifest is skipped only while it holds nothing but hidden files (the
sweep was killed between creating the folder and writing the manifest).
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator

from asrd import runs as asrd_runs
from asrd.experiments.sweeps.grid import Process
from asrd.runs import RunFolderError, shown

MANIFEST = "process.json"
FAILED = "FAILED"
LOG = "train.log"
LOCK = asrd_runs.RUN_LOCK  # one name for the lock of a sweep folder, a process folder and a run folder
SWEEP_FILES = ("spec.yaml", "sweep.json", "procs", LOCK)


@contextlib.contextmanager
def locked(path: Path) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``path`` (created if missing); the kernel drops it if the process dies."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


def is_sweep_folder(path: Path) -> bool:
    """A folder with a sweep's files; a run folder (its ``config.yaml``) is none, though it has a ``.lock``
    while ``asrd train`` trains it."""
    return not asrd_runs.is_run_folder(path) and any((Path(path) / name).exists() for name in SWEEP_FILES)


@dataclass(frozen=True)
class ProcRecord:
    """One existing process folder as found on disk."""

    path: Path
    manifest: dict[str, Any]

    @property
    def process_id(self) -> str:
        return self.manifest["process_id"]

    @property
    def run_ids(self) -> list[str]:
        return [m["run_id"] for m in self.manifest["runs"]]

    @property
    def done(self) -> bool:
        return asrd_runs.is_done(self.path)

    @functools.cached_property
    def finished(self) -> bool:
        """Done, with every file read back once (``asrd.runs.check_run_folder`` raises if one is bad)."""
        if not self.done:
            return False
        asrd_runs.check_run_folder(self.path)
        return True

    @property
    def failed(self) -> bool:
        return not self.done and (self.path / FAILED).exists()

    @property
    def status(self) -> str:
        return "done" if self.done else "failed" if self.failed else "partial"

    def failure(self) -> dict[str, Any]:
        try:
            return json.loads((self.path / FAILED).read_text())
        except (OSError, json.JSONDecodeError):
            return {"error": "unknown", "log": str(self.path / LOG)}


@dataclass(frozen=True)
class RunLocation:
    """Where one run lives: its process folder and its member index there."""

    run_id: str
    proc: ProcRecord
    index: int


def procs_dir(sweep_dir: Path) -> Path:
    return Path(sweep_dir) / "procs"


def _manifest_problem(data: Any, folder_name: str) -> str | None:
    """What is wrong with a manifest's content, or None."""
    if not isinstance(data, dict):
        return f"garbled: expected a JSON object, got {shown(data)}"
    kinds = {"process_id": (str, "a string"), "env": (str, "a string"), "algo": (str, "a string"),
             "overrides": (dict, "a mapping"), "steps": (int, "an integer"), "runs": (list, "a list")}
    for key, (kind, name) in kinds.items():
        if not isinstance(data.get(key), kind) or isinstance(data.get(key), bool):
            return f"{key}: expected {name}, got {shown(data.get(key))}"
    if data["process_id"] != folder_name:
        return f"process_id: expected {folder_name!r} (the folder's name), got {shown(data['process_id'])}"
    if not data["runs"]:
        return "runs: expected at least one run, got none"
    for i, run in enumerate(data["runs"]):
        if not (isinstance(run, dict) and isinstance(run.get("run_id"), str) and isinstance(run.get("member"), dict)):
            return f"runs[{i}]: expected {{run_id: a string, member: a mapping}}, got {shown(run)}"
    return None


def read_manifest(proc_dir: Path) -> dict[str, Any]:
    """``process.json`` of a process folder, checked; ``RunFolderError`` names it if it is bad."""
    path = Path(proc_dir) / MANIFEST
    data = asrd_runs.read_json(path)
    problem = _manifest_problem(data, Path(proc_dir).name)
    if problem is not None:
        raise RunFolderError(path, problem)
    return data


def processes(sweep_dir: Path) -> list[ProcRecord]:
    """Every process folder of a sweep folder with its manifest, in sorted order."""
    root = procs_dir(sweep_dir)
    if not root.exists():
        return []
    out = []
    for path in sorted(p for p in root.iterdir() if p.is_dir()):
        if not (path / MANIFEST).exists():
            if any(not entry.name.startswith(".") for entry in path.iterdir()):
                raise RunFolderError(path / MANIFEST, "missing, but the process folder holds files")
            continue
        out.append(ProcRecord(path, read_manifest(path)))
    return out


def scan(sweep_dir: Path) -> dict[str, RunLocation]:
    """Index every run id found in the process manifests of a sweep folder.

    Should a run id appear in several processes (two sweeps raced on a folder before sweeps
    locked it), the done one wins, then the first in sorted order; the others are never used.
    """
    index: dict[str, RunLocation] = {}
    for rec in processes(sweep_dir):
        for i, rid in enumerate(rec.run_ids):
            old = index.get(rid)
            if old is None or (rec.done and not old.proc.done):
                index[rid] = RunLocation(rid, rec, i)
    return index


def scan_all(sweep_dirs: Path | Iterable[Path]) -> dict[str, RunLocation]:
    """``scan`` over several sweep folders (e.g. every committed one): a done copy of a run wins."""
    dirs = [Path(sweep_dirs)] if isinstance(sweep_dirs, (str, Path)) else [Path(d) for d in sweep_dirs]
    index: dict[str, RunLocation] = {}
    for d in dirs:
        for rid, loc in scan(d).items():
            old = index.get(rid)
            if old is None or (loc.proc.done and not old.proc.done):
                index[rid] = loc
    return index


def write_manifest(sweep_dir: Path, process: Process, budget_name: str) -> ProcRecord:
    path = procs_dir(sweep_dir) / process.process_id
    manifest = {
        "process_id": process.process_id,
        "env": process.env,
        "algo": process.algo,
        "overrides": process.overrides,
        "steps": process.steps,
        "budget": budget_name,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
        "runs": [{"run_id": r.run_id, "member": r.member} for r in process.runs],
    }
    path.mkdir(parents=True, exist_ok=True)
    asrd_runs.atomic_write_text(path / MANIFEST, json.dumps(manifest, indent=2))
    return ProcRecord(path, manifest)


def record_failure(proc_dir: Path, error: str) -> None:
    payload = {"error": error, "log": str(Path(proc_dir) / LOG), "time": time.strftime("%Y-%m-%dT%H:%M:%S")}
    asrd_runs.atomic_write_text(Path(proc_dir) / FAILED, json.dumps(payload, indent=2))


def clear_failure(proc_dir: Path) -> None:
    (Path(proc_dir) / FAILED).unlink(missing_ok=True)
