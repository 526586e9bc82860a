"""Slurm job arrays (through submitit) for the processes of a sweep, whose driver may die at any time.

Each submitted process folder records its job id in ``slurm_job``. A driver started later (after
the first was killed, or beside it) finds the jobs that are still queued or running with
``squeue`` and watches them instead of submitting them again; drivers submit one at a time (the
sweep's planning lock, ``sweep.run_sweep``), so they never submit one folder twice. A job that
starts and finds its folder DONE returns at once (``backends.run_process``).

A job is over when its folder shows DONE or FAILED, or when it left the queue without either
(Slurm ended it: time limit, memory, node failure, ``scancel``); that is recorded as a failure
after one more look at the queue, which leaves a shared file system time to show the files.
Each job asks for its process's expected peak memory (``memory.estimate``): one array per request.
"""

from __future__ import annotations

import getpass
import json
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from asrd import runs as asrd_runs
from asrd.experiments.sweeps import memory, store
from asrd.device import Runtime
from asrd.experiments.sweeps.backends import Checkpoints, OnDone, Outcome, process_config, run_process

JOB_FILE = "slurm_job"
DEFAULTS: dict[str, Any] = {"timeout_min": 24 * 60, "cpus_per_task": 1, "name": "asrd-sweep"}
MEMORY_KEYS = ("mem_gb", "slurm_mem", "slurm_mem_per_cpu", "slurm_mem_per_gpu")


class SlurmError(RuntimeError):
    """Slurm cannot be reached; the message is one line."""


def recorded_job(proc_dir: str | Path) -> str | None:
    """The id of the last job submitted for a process folder, if any."""
    try:
        return (Path(proc_dir) / JOB_FILE).read_text().strip() or None
    except OSError:
        return None


def queued_jobs() -> set[str]:
    """Ids of this user's jobs that Slurm still holds (pending, running, completing, requeued),
    one per array task (``<array>_<task>``)."""
    try:
        out = subprocess.run(["squeue", "--noheader", "--array", "--user", getpass.getuser(), "--format=%i"],
                             capture_output=True, text=True, check=True, timeout=120).stdout
    except (OSError, subprocess.SubprocessError) as err:
        detail = getattr(err, "stderr", "") or str(err)
        raise SlurmError(f"squeue: {detail.strip().splitlines()[-1] if detail.strip() else type(err).__name__}") from err
    return set(out.split())


def _on_disk(proc_dir: str) -> Outcome | None:
    """The outcome of a process folder once its trainer finished (DONE) or failed (FAILED)."""
    path = Path(proc_dir)
    if asrd_runs.is_done(path):
        try:
            seconds = asrd_runs.read_summary(path).get("wall_time_s", 0.0)
        except (OSError, ValueError):
            seconds = 0.0
        return {"status": "done", "seconds": seconds}
    if (path / store.FAILED).exists():
        try:
            failure = json.loads((path / store.FAILED).read_text())
        except (OSError, ValueError):
            failure = {"error": "unknown", "log": str(path / store.LOG)}
        return {"status": "failed", **failure}
    return None


@dataclass
class SlurmBackend:
    """One array task per process folder; ``parameters`` go to submitit's ``update_parameters``
    (``slurm_partition``, ``timeout_min``, ``mem_gb``, ...) over the defaults."""

    folder: Path                 # submitit's job scripts and logs
    jobs: int = 1                # tasks of one array running at once
    parameters: dict[str, Any] = field(default_factory=dict)
    say: Callable[[str], None] = print
    poll_seconds: float = 2.0    # between looks at the process folders
    runtime: Runtime | None = None  # each job's (a GPU is asked for with --slurm-param, e.g. slurm_gres=gpu:1)
    queue_seconds: float = 30.0  # between looks at the queue
    checkpoints: Checkpoints = (None, None)  # each job's checkpoint cadence (backends.run_process)

    def submit(self, proc_dirs: list[str]) -> dict[str, str]:
        """The job of each folder: its recorded job where Slurm still holds it, else a new one."""
        if not proc_dirs:
            return {}
        if shutil.which("sbatch") is None:
            raise SlurmError("--backend slurm: sbatch not found; run on a Slurm login node (or use --backend local)")
        queued = queued_jobs()
        jobs = {d: job for d in proc_dirs if (job := recorded_job(d)) in queued}
        if jobs:
            self.say(f"slurm: {len(jobs)} processes are already queued or running as jobs "
                     f"{', '.join(sorted(jobs.values()))}; watching them, not submitting them again")
        for request, (dirs, peak) in self._by_request([d for d in proc_dirs if d not in jobs]).items():
            import submitit

            executor = submitit.AutoExecutor(folder=str(self.folder), cluster="slurm")
            params = {**DEFAULTS, "slurm_array_parallelism": max(1, self.jobs)}
            if request is not None:
                params["mem_gb"] = request / 2**30
            executor.update_parameters(**{**params, **self.parameters})
            for d, job in zip(dirs, executor.map_array(run_process, dirs, [self.runtime] * len(dirs),
                                                           [self.checkpoints] * len(dirs))):
                asrd_runs.atomic_write_text(Path(d) / JOB_FILE, job.job_id)
                jobs[d] = job.job_id
            ask = (f"{request // memory.MB}M each (expected peak up to {memory.format_size(peak)})"
                   if request is not None else "the memory given by --slurm-param")
            self.say(f"slurm: submitted {len(dirs)} processes as array {jobs[dirs[0]].split('_')[0]}, "
                     f"asking {ask}, at most {max(1, self.jobs)} at once")
        return jobs

    def _by_request(self, proc_dirs: list[str]) -> dict[int | None, tuple[list[str], int]]:
        """Folders by the memory their jobs ask for (None: the user's --slurm-param sets it), each
        with the largest expected peak among them."""
        groups: dict[int | None, tuple[list[str], int]] = {}
        for d in proc_dirs:
            if any(k in self.parameters for k in MEMORY_KEYS):
                request, peak = None, 0
            else:
                estimate = memory.estimate(process_config(store.read_manifest(Path(d))))
                request, peak = estimate.request_bytes, estimate.peak_bytes
            dirs, largest = groups.get(request, ([], 0))
            groups[request] = (dirs + [d], max(largest, peak))
        return groups

    def wait(self, jobs: dict[str, str], on_start: Callable[[str], None], on_done: OnDone) -> None:
        """Report each folder's outcome as it comes; returns when every job is over."""
        for d in jobs:
            on_start(d)
        pending = dict(jobs)
        left_queue: set[str] = set()  # folders whose job was gone at the last look at the queue
        last_look = time.monotonic()
        while pending:
            queued = None
            if time.monotonic() - last_look >= self.queue_seconds:
                queued, last_look = queued_jobs(), time.monotonic()
            for d, job in list(pending.items()):
                outcome = _on_disk(d)
                if outcome is None and queued is not None and job not in queued:
                    if d in left_queue:
                        error = f"slurm job {job} ended without finishing (time limit, memory or scancel?)"
                        store.record_failure(Path(d), error)
                        outcome = {"status": "failed", "error": error,
                                   "log": str(self.folder / f"{job}_0_log.err")}
                    left_queue.add(d)
                if outcome is not None:
                    pending.pop(d)
                    on_done(d, outcome)
            if pending:
                time.sleep(self.poll_seconds)
