"""What a run was trained with, and on what: the records a run folder keeps of its starts.

``config.yaml`` records the ``versions`` of the first start beside the configuration, and every
start, the first and each resume, adds one line to ``starts.jsonl`` (``start_record``): a resumed
run may be continued by other code, on another host or on another device than the first start's.
Results are bit-identical only where the kernels round alike, so the versions name the CPU and
torch's kernel capability beside the commit and the libraries: where two runs of one configuration
differ, they tell whether the host or the code did it. ``peak_rss_mb`` is the memory record of a
training process (``summary.json``'s ``peak_rss_mb``).
"""

from __future__ import annotations

import platform
import resource
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any

import torch

from asrd import device as devices
from asrd.device import Runtime, cpu_model

# the libraries a run computes with, whose versions every record names
RECORDED_PACKAGES = ("asrd", "torch", "numpy", "gymnasium", "gymnasium-robotics", "mujoco", "pymunk")


def git_commit() -> str:
    """The commit of the asrd checkout (``+dirty`` with uncommitted changes), or ``unknown``."""
    root = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+dirty" if dirty else "")




def versions() -> dict[str, str]:
    """What a run was trained with: Python, platform, the asrd commit, the CPU, torch's CPU kernel
    capability and the version of each of ``RECORDED_PACKAGES`` (``not installed`` where it is not)."""
    out = {"python": sys.version.split()[0], "platform": platform.platform(), "asrd_commit": git_commit(),
           "cpu": cpu_model(), "torch_cpu_capability": str(torch.backends.cpu.get_cpu_capability())}
    for pkg in RECORDED_PACKAGES:
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def start_record(round_index: int, trained_with: dict[str, str], runtime: Runtime,
                 checkpoints: tuple[int, float] | None = None) -> dict[str, Any]:
    """One ``starts.jsonl`` line: the round a start trains from, when, the ``versions`` it trains
    with, its runtime (device, the device's name, replay and acting placement, env workers) and, where
    given, how often it checkpoints (every so many rounds, after so many minutes), which a start may
    change (``asrd.config.with_checkpoints``)."""
    record = {"round": round_index, "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
              "versions": trained_with, "runtime": devices.record(runtime)}
    if checkpoints is not None:
        record["checkpoints"] = {"every_rounds": checkpoints[0], "minutes": checkpoints[1]}
    return record


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, in MB.

    Linux's ``VmHWM`` where there is one: ``ru_maxrss`` also counts the parent's resident memory
    at the fork that started this process (a trainer started by a large process, e.g. a test run,
    would report the parent's peak).
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024  # kB
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux
