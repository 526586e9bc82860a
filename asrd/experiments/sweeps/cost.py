"""Wall-time estimates of trainer processes from the training speeds measured on this machine.

A speed is the aggregate agent-env-steps per second of one trainer process with K members and
one torch thread, per env and algorithm. Two sources give it:

- finished processes of committed sweeps (``run_speeds``): whole runs, from their recorded CPU
  time, so evaluation episodes, checkpoints and the learning cost of full buffers are in it;
- ``benchmarks/throughput.py``'s table ``results/benchmarks/throughput.md``
  (``measured_speeds``): a short window once learning runs, without evaluations or checkpoints.
  For Drawbridge HAC it is 5.5x faster than whole runs at the paper's budget.

``combined`` takes the committed runs' speeds where an env and algorithm have them and the
benchmark's otherwise, scaled by ``calibration``: the median ratio of whole-run speed to benchmark
speed over the envs and algorithms that have both. A process of K members and S steps each is
estimated at K·S / speed(K), with speed(K) interpolated linearly in log K between the two measured
member counts around K (the nearest one outside the measured range).
"""

from __future__ import annotations

import heapq
import json
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from asrd import config as asrd_config
from asrd.experiments.sweeps import grid, store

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


@dataclass(frozen=True)
class FinishedProcess:
    """What a finished trainer process cost, from its ``summary.json``."""

    env: str
    algo: str
    members: int
    agent_env_steps: int
    cpu_seconds: float
    peak_rss_mb: float
    processes: int = 1  # the trainer processes of a run folder merged from parts trained side by side (``-j``)


def finished_processes(sweep_dirs: Iterable[Path]) -> list[FinishedProcess]:
    """Every finished process of these sweep folders at the original step count (the preset's steps)
    whose summary records its CPU time.

    Shorter runs are left out (their speed is that of the start of training), and so is a process
    without a recorded CPU time (older runs: their wall time may include waiting for a core). A
    process found in several folders (an archive and the sweep it came from) counts once.
    """
    out: dict[str, FinishedProcess] = {}
    for sweep_dir in sweep_dirs:
        for rec in store.processes(Path(sweep_dir)):
            if not rec.done or rec.process_id in out:
                continue
            found = process_cost(rec.path)
            if found is not None and found[1] == _preset_steps(found[0].env, found[0].algo):
                out[rec.process_id] = found[0]
    return list(out.values())


def process_cost(run_dir: Path) -> tuple[FinishedProcess, int] | None:
    """What a finished trainer run folder cost and its configured steps per member, from its
    ``summary.json``; None where the summary is unreadable or records no CPU time."""
    try:
        summary = json.loads((Path(run_dir) / "summary.json").read_text())
        proc = FinishedProcess(str(summary["env"]), str(summary["algo"]), len(summary["members"]),
                               int(sum(summary["env_steps"])), float(summary.get("cpu_time_s") or 0.0),
                               float(summary.get("peak_rss_mb") or 0.0), int(summary.get("processes") or 1))
        steps = int(summary["steps"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return (proc, steps) if proc.cpu_seconds > 0 and proc.members > 0 else None


def _preset_steps(env: str, algo: str) -> int | None:
    try:
        return int(asrd_config.load_preset(env, algo)["steps"])
    except asrd_config.ConfigError:  # an algorithm this installation does not know
        return None


def run_speeds(sweep_dirs: Iterable[Path]) -> Speeds:
    """(env, algo) -> {K: agent-env-steps per CPU second} of the finished processes of these sweeps.

    Processes of one env, algorithm and K pool their steps and CPU seconds.
    """
    pooled: dict[tuple[str, str], dict[int, list[float]]] = {}
    for proc in finished_processes(sweep_dirs):
        slot = pooled.setdefault((proc.env, proc.algo), {}).setdefault(proc.members, [0.0, 0.0])
        slot[0] += proc.agent_env_steps
        slot[1] += proc.cpu_seconds
    return {pair: {k: steps / seconds for k, (steps, seconds) in by_k.items()} for pair, by_k in pooled.items()}


def speed_at(measured: dict[int, float], k: int) -> float:
    """The aggregate speed at ``k`` members: linear in log K between the measured member counts just
    below and just above ``k``, the nearest measured one where ``k`` lies outside them."""
    below = [m for m in measured if m <= k]
    above = [m for m in measured if m >= k]
    if not below or not above:
        return measured[min(above) if above else max(below)]
    lo, hi = max(below), min(above)
    if lo == hi:
        return measured[lo]
    t = math.log(k / lo) / math.log(hi / lo)
    return measured[lo] + t * (measured[hi] - measured[lo])


def calibration(benchmark: Speeds, runs: Speeds) -> float | None:
    """Whole-run speed over benchmark speed: the median over every (env, algo, K) of the committed runs
    whose env and algorithm the benchmark measured (``speed_at`` their K); None where there is none."""
    ratios = [speed / speed_at(benchmark[pair], k)
              for pair, by_k in runs.items() if benchmark.get(pair) for k, speed in by_k.items()]
    return statistics.median(ratios) if ratios else None


def combined(benchmark: Speeds, runs: Speeds) -> Speeds:
    """The committed runs' speeds for every env and algorithm that has them; for the rest the benchmark's,
    scaled by ``calibration`` where it is known."""
    factor = calibration(benchmark, runs) or 1.0
    scaled = {pair: {k: speed * factor for k, speed in by_k.items()} for pair, by_k in benchmark.items()}
    return {**scaled, **runs}


def process_seconds(process: grid.Process, speeds: Speeds) -> float | None:
    """Estimated wall time of one trainer process, or None where its env and algorithm were not measured."""
    return seconds_for(process.env, process.algo, len(process.runs), process.steps, speeds)


def seconds_for(env: str, algo: str, members: int, steps: int, speeds: Speeds) -> float | None:
    """Estimated wall time of a process of ``members`` members training ``steps`` env steps each:
    K·S / speed(K); None where the env and algorithm were not measured."""
    measured = speeds.get((env, algo))
    if not measured or members <= 0:
        return None
    return members * steps / speed_at(measured, members)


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
