"""Wall-time estimates of trainer processes from the training speeds measured on this machine.

The speeds are the aggregate agent-env-steps per second of one trainer process with K members
and one torch thread, per env and algorithm, as ``benchmarks/throughput.py`` measures them into
``results/benchmarks/throughput.md``. A process of K members and S steps each is estimated at
K·S / speed(K), with speed(K) taken at the measured K nearest on a log scale. The benchmark
window starts once learning runs, so the estimates hold for a whole run only as far as speed is
steady over training; they leave out evaluation episodes.
"""

from __future__ import annotations

import heapq
import math
from pathlib import Path
from typing import Sequence

from asrd.experiments import grid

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
