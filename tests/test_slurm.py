"""``asrd sweep --backend slurm`` against a real single-node Slurm (``tests/slurm/start-slurm.sh``).

A sweep runs to completion; a driver killed with SIGKILL while its jobs are queued and running,
then started again, watches those jobs instead of submitting them again; two drivers started at
once on one folder submit once. In every case each process folder is trained by exactly one
trainer start (one start line in its ``train.log``). Jobs are held (``sbatch --hold``) or
suspended (``scontrol suspend``) where a test needs them queued or running, so no outcome depends
on timing.

Skipped only where Slurm is not installed (no ``sbatch``); under CI (``CI=true``) that fails.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

import pytest

from asrd import runs
from asrd.experiments.sweeps import grid, memory, store
from asrd.experiments.sweeps.backends import process_config
from asrd.experiments.sweeps.store import read_manifest
from asrd.experiments.sweeps.slurm import JOB_FILE, SlurmBackend, queued_jobs, recorded_job
from asrd.experiments.sweeps.spec import load_spec
from lock_waiters import waiting_on

ROOT = Path(__file__).resolve().parents[1]
ASRD = [sys.executable, "-m", "asrd_cli.main"]
START = ROOT / "tests" / "slurm" / "start-slurm.sh"

SPEC = """
artefact: slurmtest
title: sweeps through Slurm
seeds: [0, 1, 2]
overrides: {test_frequency: 1, n_test_episodes: 1, low.learning_starts: 100, top.learning_starts: 100}
blocks:
  - {env: drawbridge, algo: [hac, hits], quantile: [null]}
render: {kind: curves, panels: algo, lines: [quantile]}
budgets:
  tiny: {steps: 400, members_per_process: 3}
  tiny3: {steps: 3000, members_per_process: 1, restrict: {algo: [hac]}}
"""
HOLD = ["--slurm-param", "slurm_additional_parameters={hold: true}"]
pytestmark = pytest.mark.slow  # every test trains through real Slurm jobs


@pytest.fixture(scope="session")
def slurm() -> None:
    """A running Slurm: started (idempotently) by the script, which needs root."""
    if shutil.which("sbatch") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI: sbatch not found; .ci/run must install slurm-wlm and munge")
        pytest.skip("Slurm is not installed (no sbatch): apt-get install slurm-wlm munge, then run "
                    "tests/slurm/start-slurm.sh as root")
    result = subprocess.run(["bash", str(START)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, f"start-slurm.sh failed:\n{result.stdout}{result.stderr}"


def _spec(tmp_path: Path) -> Path:
    path = tmp_path / "slurm.yaml"
    path.write_text(SPEC)
    return path


def _sweep_cmd(spec_path: Path, budget: str, out: Path, *extra: str) -> list[str]:
    return ASRD + ["sweep", str(spec_path), "--budget", budget, "--out", str(out), "--backend", "slurm",
                   "--slurm-param", "timeout_min=20", *extra]


def _until(condition: Callable[[], bool], what: str, seconds: float = 180) -> None:
    """Wait for ``condition`` (a bound on a wait, not a timing assertion)."""
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, f"gave up waiting for {what}"
        time.sleep(0.2)


def _procs(out: Path) -> list[Path]:
    return sorted((out / "procs").iterdir())


def _job_ids(out: Path) -> dict[str, str | None]:
    return {p.name: recorded_job(p) for p in _procs(out)}


def _starts(proc: Path) -> int:
    """Trainer starts in a process folder: ``run_process`` logs one line per start."""
    if not (proc / store.LOG).exists():
        return 0
    return len(re.findall(r"^\[asrd sweep\] \S+ start ", (proc / store.LOG).read_text(), re.MULTILINE))


def _assert_all_trained_once(spec_path: Path, budget: str, out: Path) -> None:
    """Every run of the plan DONE, in the plan's processes only, each trained by one trainer start."""
    spec = load_spec(spec_path)
    plan = grid.expand(spec, spec.budget(budget))
    assert [p.name for p in _procs(out)] == sorted(p.process_id for p in plan.processes)
    for proc in _procs(out):
        assert runs.is_done(proc), f"{proc.name} not finished"
        assert not (proc / store.FAILED).exists()
        starts = _starts(proc)
        assert starts == 1, f"{proc.name} trained {starts} times:\n{(proc / store.LOG).read_text()}"
        assert runs.read_metrics(proc)[-1]["env_steps"] == spec.budget(budget).steps


def _state(job: str) -> str:
    out = subprocess.run(["squeue", "--noheader", "--array", "--jobs", job.split("_")[0], "--format=%i %T"],
                         capture_output=True, text=True).stdout
    return dict(line.split() for line in out.splitlines()).get(job, "GONE")


def test_sweep_runs_to_completion_asking_each_process_its_memory(slurm: None, tmp_path: Path) -> None:
    spec_path, out = _spec(tmp_path), tmp_path / "sweep"
    result = subprocess.run(_sweep_cmd(spec_path, "tiny", out, "-j", "2"), cwd=ROOT, capture_output=True,
                            text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    _assert_all_trained_once(spec_path, "tiny", out)
    arrays = {job.split("_")[0] for job in _job_ids(out).values()}
    assert result.stderr.count("slurm: submitted") == len(arrays)  # one array per memory request
    # each job asked for its process's estimate, rounded up to 256 MB
    for proc in _procs(out):
        array = recorded_job(proc).split("_")[0]
        script = (out / "submitit" / f"{array}_submission.sh").read_text()
        amount, unit = re.search(r"#SBATCH --mem=(\d+)(MB|GB)", script).groups()
        asked = int(amount) * (1024 if unit == "GB" else 1)
        expected = memory.estimate(process_config(read_manifest(proc))).request_bytes // memory.MB
        assert asked == expected and asked % 256 == 0
    # a second run finds everything finished and submits nothing
    again = subprocess.run(_sweep_cmd(spec_path, "tiny", out), cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "submitted" not in again.stderr and "6/6 runs done" in again.stderr


def test_killed_driver_rerun_watches_its_queued_and_running_jobs(slurm: None, tmp_path: Path) -> None:
    spec_path, out = _spec(tmp_path), tmp_path / "sweep"
    driver = subprocess.Popen(_sweep_cmd(spec_path, "tiny3", out, "-j", "2", *HOLD), cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        _until(lambda: (out / "procs").exists() and len(_procs(out)) == 3 and all(_job_ids(out).values()),
               "the first driver to record its three jobs")
        jobs = _job_ids(out)
    except BaseException:
        driver.kill()
        raise
    array = next(iter(jobs.values())).split("_")[0]
    first = f"{array}_0"
    first_proc = out / "procs" / next(name for name, job in jobs.items() if job == first)
    # The first job runs but cannot train: its process folder's lock is held here (a trainer takes it
    # before anything else), so it stays running however slow the machine, till the rerun watches.
    with store.locked(first_proc / store.LOCK):
        try:
            subprocess.run(["scontrol", "release", first], check=True)
            _until(lambda: _state(first) == "RUNNING", f"job {first} to start")
            os.kill(driver.pid, signal.SIGKILL)
            driver.wait()
        finally:
            driver.kill()
        assert sorted(_state(j) for j in jobs.values()) == ["PENDING", "PENDING", "RUNNING"]
        assert _starts(first_proc) == 0

        log = tmp_path / "rerun.log"
        with log.open("w") as err:
            rerun = subprocess.Popen(_sweep_cmd(spec_path, "tiny3", out, "-j", "2"), cwd=ROOT,
                                     stdout=subprocess.DEVNULL, stderr=err)
        _until(lambda: "watching them" in log.read_text() or rerun.poll() is not None, "the rerun to find the jobs")
    subprocess.run(["scontrol", "release", ",".join(j for j in jobs.values() if j != first)], check=True)
    assert rerun.wait(timeout=600) == 0, log.read_text()
    text = log.read_text()
    assert "3 processes are already queued or running" in text and "submitted" not in text, text
    assert _job_ids(out) == jobs  # nothing submitted again
    _assert_all_trained_once(spec_path, "tiny3", out)


def test_two_drivers_at_once_submit_once(slurm: None, tmp_path: Path) -> None:
    """The jobs are submitted held and released only once both drivers have submitted or found them,
    so the second finds every job still queued whatever the machine's speed (a job that had already
    finished would be neither watched nor submitted again, and the counts below would change)."""
    spec_path, out = _spec(tmp_path), tmp_path / "sweep"
    spec = load_spec(spec_path)
    n_procs = len(grid.expand(spec, spec.budget("tiny")).processes)
    out.mkdir()
    logs = [tmp_path / f"driver{i}.log" for i in range(2)]
    drivers = []

    def passed_submission(log: Path) -> bool:
        return "slurm: submitted" in log.read_text() or "watching them" in log.read_text()

    try:
        with store.locked(out / store.LOCK):  # hold both at the sweep lock, then let them in together
            for log in logs:
                with log.open("w") as err:
                    drivers.append(subprocess.Popen(_sweep_cmd(spec_path, "tiny", out, "-j", "2", *HOLD), cwd=ROOT,
                                                    stdout=subprocess.DEVNULL, stderr=err))
            _until(lambda: waiting_on(out / store.LOCK) == 2 or any(d.poll() is not None for d in drivers),
                   "both drivers to wait for the sweep lock")
            assert waiting_on(out / store.LOCK) == 2, [log.read_text() for log in logs]
        _until(lambda: all(passed_submission(log) for log in logs) or any(d.poll() is not None for d in drivers),
               "both drivers to submit the jobs or find them queued")
        texts = [log.read_text() for log in logs]
        jobs = _job_ids(out)
        assert len(jobs) == n_procs and all(jobs.values()), (jobs, texts)
        assert [_state(j) for j in jobs.values()] == ["PENDING"] * n_procs, texts  # held: none can have run
        submitted = [t for t in texts if "slurm: submitted" in t]
        watched = [t for t in texts if "watching them" in t]
        assert len(submitted) == len(watched) == 1 and submitted != watched, texts  # one each
        assert f"slurm: {n_procs} processes are already queued or running" in watched[0], texts
        assert "slurm: submitted" not in watched[0]
        assert submitted[0].count("slurm: submitted") == len({j.split("_")[0] for j in jobs.values()})
        subprocess.run(["scontrol", "release", ",".join(jobs.values())], check=True)
        codes = [d.wait(timeout=600) for d in drivers]
    except BaseException:
        for d in drivers:
            d.kill()
        held = [j for j in _job_ids(out).values() if j] if (out / "procs").exists() else []
        if held:
            subprocess.run(["scancel", *held])
        raise
    texts = [log.read_text() for log in logs]
    assert codes == [0, 0], texts
    assert _job_ids(out) == jobs  # nothing submitted later either
    assert sum(t.count("slurm: submitted") for t in texts) == len({j.split("_")[0] for j in jobs.values()})
    _assert_all_trained_once(spec_path, "tiny", out)


def test_a_job_that_slurm_ends_is_recorded_as_failed(slurm: None, tmp_path: Path) -> None:
    spec = load_spec(_spec(tmp_path))
    plan = grid.expand(spec, spec.budget("tiny3"))
    long_run = grid.Process(plan.processes[0].env, plan.processes[0].algo,
                            {**plan.processes[0].overrides, "steps": 10**7}, plan.processes[0].runs)
    rec = store.write_manifest(tmp_path / "sweep", long_run, "tiny3")
    messages: list[str] = []
    backend = SlurmBackend(tmp_path / "sweep" / "submitit", parameters={"timeout_min": 20}, say=messages.append,
                           poll_seconds=0.2, queue_seconds=1.0)
    jobs = backend.submit([str(rec.path)])
    job = jobs[str(rec.path)]
    assert (rec.path / JOB_FILE).read_text() == job and job in queued_jobs()
    assert re.search(r"asking \d+M each", messages[0])
    _until(lambda: _starts(rec.path) == 1, "the trainer to start")
    subprocess.run(["scancel", job], check=True)
    outcomes: list[dict] = []
    backend.wait(jobs, lambda d: None, lambda d, o: outcomes.append(o))
    assert outcomes[0]["status"] == "failed" and f"slurm job {job} ended without finishing" in outcomes[0]["error"]
    assert json.loads((rec.path / store.FAILED).read_text())["error"] == outcomes[0]["error"]
    assert not runs.is_done(rec.path)
