"""Wall-time estimates of trainer processes from the training speeds measured on this machine.

A speed is the aggregate agent-env-steps per second of one trainer process with K members and
one torch thread, per env and algorithm. Two sources give it:

- finished processes of committed sweeps (``run_speeds``): whole runs, from their recorded CPU
  time, so evaluation episodes, checkpoints and the learning cost of full buffers are in it;
- ``benchmarks/throughput.py``'s table ``results/benchmarks/throughput.md``
  (``measured_speeds``): a short window once learning runs, without evaluations or checkpoints.
  For Drawbridge HAC it is 5.5x faster than whole runs at the paper's budget.

``combined`` takes the committed runs' speeds where an env and algorithm have them and the
benchmark's otherwise. A process of K members and S steps each is estimated at K·S / speed(K),
with speed(K) taken at the measured K nearest on a log scale.
"""

from __future__ import annotations

import heapq
import json
import math
from pathlib import Path
from typing import Iterable, Sequence

from asrd.experiments import grid, store

THROUGHPUT = Path("results") / "benchmarks" / "throughput.md"
Speeds = dict[tuple[str, str], dict[int, float]]


def measured_speeds(path: Path = THROUGHPUT) -> Speeds:
    """(env, algo) -> {K: aggregate steps/s} from the throughput table; empty if the file is missing."""
    try:
        lines = Path(path).read_text().splitlines()
    except OSError:
        return {}
    header: list[str] | None = None
    out: Speeds = {}
    for line in lines:
        if not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            if {"env", "algo", "K", "aggregate steps/s"} <= set(cells):
                header = cells
            continue
        if set(cells[0]) <= set("-: "):
            continue
        row = {name: cells[header.index(name)] for name in ("env", "algo", "K", "aggregate steps/s")}
        try:
            out.setdefault((row["env"], row["algo"]), {})[int(row["K"])] = float(row["aggregate steps/s"])
        except ValueError:
            continue
    return out


def run_speeds(sweep_dirs: Iterable[Path]) -> Speeds:
    """(env, algo) -> {K: agent-env-steps per CPU second} of the finished processes of these sweeps.

    Processes of one env, algorithm and K pool their steps and CPU seconds. A process whose
    summary lacks its CPU time (older runs) is left out: its wall time may include waiting for a
    core.
    """
    pooled: dict[tuple[str, str], dict[int, list[float]]] = {}
    for sweep_dir in sweep_dirs:
        for rec in store.processes(Path(sweep_dir)):
            if not rec.done:
                continue
            try:
                summary = json.loads((rec.path / "summary.json").read_text())
                cpu_s = float(summary.get("cpu_time_s") or 0.0)
                steps = float(sum(summary["env_steps"]))
                k = len(summary["members"])
            except (OSError, ValueError, KeyError, TypeError):
                continue
            if cpu_s <= 0 or k == 0:
                continue
            slot = pooled.setdefault((str(summary["env"]), str(summary["algo"])), {}).setdefault(k, [0.0, 0.0])
            slot[0] += steps
            slot[1] += cpu_s
    return {pair: {k: steps / seconds for k, (steps, seconds) in by_k.items()} for pair, by_k in pooled.items()}


def combined(benchmark: Speeds, runs: Speeds) -> Speeds:
    """The committed runs' speeds for every env and algorithm that has them, the benchmark's for the rest."""
    return {**benchmark, **runs}


def process_seconds(process: grid.Process, speeds: Speeds) -> float | None:
    """Estimated wall time of one trainer process, or None where its env and algorithm were not measured."""
    measured = speeds.get((process.env, process.algo))
    if not measured:
        return None
    k = len(process.runs)
    nearest = min(measured, key=lambda m: (abs(math.log(m / k)), m))
    return k * process.steps / measured[nearest]


def schedule_seconds(durations: Sequence[float], jobs: int) -> float:
    """Makespan of running the processes on ``jobs`` cores, longest first, each on the first free core."""
    cores = [0.0] * max(1, jobs)
    for d in sorted(durations, reverse=True):
        heapq.heapreplace(cores, cores[0] + d)
    return max(cores)


def estimate(processes: Sequence[grid.Process], jobs: int, speeds: Speeds) -> tuple[float | None, float | None]:
    """(hours here on ``jobs`` cores, hours on a cluster with one core per process); None if unmeasured."""
    durations = [process_seconds(p, speeds) for p in processes]
    if not durations:
        return 0.0, 0.0
    if any(d is None for d in durations):
        return None, None
    known = [float(d) for d in durations if d is not None]
    return schedule_seconds(known, jobs) / 3600, max(known) / 3600
