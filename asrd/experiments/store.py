"""The sweep folder: which trainer process holds which run, and in what state it is.

Layout of ``SWEEP/``::

    spec.yaml                    copy of the spec last swept into this folder
    .sweep.lock                  held (flock) while a driver plans and submits its processes
    procs/<process id>/          one trainer run folder (see ``asrd.runs``) per process, plus
        process.json             the manifest: env, algo, overrides, and the run id of every member
        train.log                stdout and stderr of the trainer
        FAILED                   JSON {error, log, time} when the trainer raised; removed on retry
        slurm_job                the id of the Slurm job last submitted for it (``slurm``)
        .lock                    held (flock) while a trainer works in the folder

The manifest is written atomically *before* training starts, so a sweep killed at any moment
finds every run it had started, resumes those processes as they were, and never creates a second
process for a run that already has one.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from asrd import runs as asrd_runs
from asrd.experiments.grid import Process

MANIFEST = "process.json"
FAILED = "FAILED"
LOG = "train.log"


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


def scan(sweep_dir: Path) -> dict[str, RunLocation]:
    """Index every run id found in the process manifests of a sweep folder.

    Should a run id appear in several processes (two sweeps raced), the done one wins, then the
    first in sorted order; the others are never used for results.
    """
    index: dict[str, RunLocation] = {}
    root = procs_dir(sweep_dir)
    if not root.exists():
        return index
    for path in sorted(root.iterdir()):
        try:
            manifest = json.loads((path / MANIFEST).read_text())
        except (OSError, json.JSONDecodeError):
            continue
        rec = ProcRecord(path, manifest)
        for i, rid in enumerate(rec.run_ids):
            old = index.get(rid)
            if old is None or (rec.done and not old.proc.done):
                index[rid] = RunLocation(rid, rec, i)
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
