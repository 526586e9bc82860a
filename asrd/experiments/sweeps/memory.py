"""Expected peak memory of one trainer process, so that a cluster job asks for what it will use.

One member's replay (``asrd.replay``) after s training env steps, with the capacities C_low and
C_top of ``RunConfig.derived.buffer_sizes`` (sized for S = ``derived.capacity_steps`` env steps, k_top
HER goals on the top level):

    low transitions        r_low = min(C_low, ⌈1.1 · C_low · s / S⌉)
    top transitions        r_top = min(C_top, ⌈3 · C_top · s / S⌉)
    low observation table  r_tab = s + ⌈3 · C_top / (k_top + 1) · s / S⌉

The capacities hold the rows that S steps produce, so rows arrive in proportion to the steps; the
factor 1.1 covers the few per cent more low transitions that real runs store (2 % for Platforms
HiTS). The capacity formula counts S / L · top_budget subgoals, each giving k_top + 1 top rows;
the factor 3 allows for subgoals that end before their budget (a short run of Platforms HiTS
under its first policies stores up to 2.0 times the formula's share of top rows). The table holds each step's partial
observation once and the closing one of every subgoal episode. Each array grows by doubling from ``replay.MIN_CHUNK`` rows up to
its capacity, so it holds a(r) = min(C, MIN_CHUNK · 2^⌈log2(r / MIN_CHUNK)⌉) rows of b bytes, b the
summed size of that array's fields (``replay.transition_fields``, ``replay.LowLevelReplay``).
A checkpoint is streamed from the arrays to its file and costs no copy; a resume copies the loaded
arrays in one field at a time, so it holds at most the largest field (f bytes per row) twice.

A process of K members then peaks at

    peak = BASE + RETAINED + K · (PER_MEMBER + Σ_arrays b · a(r) + max_fields f · r)

RETAINED is the freed heap a trainer process may keep for reuse (``asrd.allocator`` sets glibc's
trim threshold to 512 MiB): whether the peak RSS includes it depends on the order of allocations,
so two runs of one configuration peaked at 0.33 and 0.89 GB. BASE (the interpreter, torch, the
envs' modules: 300 MB) and PER_MEMBER (networks, optimiser
moments, batches, envs: 20 MB) are the largest values measured over the four envs and both
algorithms by ``benchmarks/memory.py`` (289 MB and 16.8 MB since a trainer process no longer
imports scipy and matplotlib; ``results/benchmarks/memory.md``), rounded up; the same script checks
the estimate against the peak RSS of a run whose buffers grow.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

import envs
from asrd import config as asrd_config
from asrd.allocator import TRIM_THRESHOLD_BYTES
from asrd.levels import two_levels
from asrd.replay import MIN_CHUNK, LowLevelReplay, transition_fields

MB = 2**20
BASE_BYTES = 300 * MB
RETAINED_BYTES = TRIM_THRESHOLD_BYTES
PER_MEMBER_BYTES = 20 * MB
ROW_MARGIN = 1.1  # low transitions stored beyond the capacity formula's share of the steps
SUBGOAL_MARGIN = 3  # subgoals (top rows) beyond it
REQUEST_STEP_BYTES = 256 * MB  # Slurm requests are rounded up to a multiple of this


class MemoryLimitError(ValueError):
    """Not even one member fits the memory limit; the message is one line naming the option."""


@dataclass(frozen=True)
class ProcessMemory:
    """The expected peak memory of one trainer process and its parts, in bytes."""

    members: int
    replay_bytes: int  # one member's replay arrays as allocated at the end of its run
    resume_bytes: int  # its largest field, held twice while a resume copies it in

    @property
    def member_bytes(self) -> int:
        return PER_MEMBER_BYTES + self.replay_bytes + self.resume_bytes

    @property
    def peak_bytes(self) -> int:
        return BASE_BYTES + RETAINED_BYTES + self.members * self.member_bytes

    @property
    def request_bytes(self) -> int:
        """The peak rounded up to a multiple of ``REQUEST_STEP_BYTES`` (what a cluster job asks for)."""
        return -(-self.peak_bytes // REQUEST_STEP_BYTES) * REQUEST_STEP_BYTES


def _field_bytes(fields: dict[str, tuple[tuple[int, ...], np.dtype]]) -> list[int]:
    return [int(np.prod(shape)) * np.dtype(dtype).itemsize for shape, dtype in fields.values()]


_LAYOUTS: dict[tuple[str, str], dict[str, list[int]]] = {}


def field_bytes(cfg: asrd_config.RunConfig) -> dict[str, list[int]]:
    """Bytes per row of each field of the low transitions, the low observation table and the top
    transitions (the layouts the trainer builds)."""
    key = (cfg.env, cfg.algo)
    if key not in _LAYOUTS:
        view = envs.hierarchy_view(cfg.env, cfg.env_settings)
        probe = envs.env_class(cfg.env, cfg.env_settings)()
        levels = two_levels(cfg, view, probe)
        probe.close()
        low = LowLevelReplay(1, len(view.low_obs_indices), levels.subgoal_dim, levels.low_act_dim,
                             levels.delta_t_max if levels.timed else None)
        _LAYOUTS[key] = {"low": _field_bytes(low.transitions.fields), "table": _field_bytes(low.table.fields),
                         "top": _field_bytes(transition_fields(levels.top_obs_dim, levels.top_act_dim))}
    return _LAYOUTS[key]


def allocated_rows(rows: int, capacity: int) -> int:
    """Rows an array holds once ``rows`` arrived: doubling from ``MIN_CHUNK``, at most ``capacity``."""
    if rows <= 0:
        return 0
    return min(capacity, MIN_CHUNK * 2 ** max(0, math.ceil(math.log2(rows / MIN_CHUNK))))


def replay_rows(cfg: asrd_config.RunConfig, steps: int) -> dict[str, tuple[int, int]]:
    """(rows holding data, capacity) of each replay array of one member after ``steps`` env steps."""
    cap_low, cap_top = cfg.derived.buffer_sizes
    fraction = steps / cfg.derived.capacity_steps
    subgoals = math.ceil(SUBGOAL_MARGIN * cap_top / (cfg.top.n_hindsight_goals + 1) * fraction)
    return {"low": (min(cap_low, math.ceil(ROW_MARGIN * cap_low * fraction)), cap_low),
            "table": (steps + subgoals, 2**31 - 1),
            "top": (min(cap_top, math.ceil(SUBGOAL_MARGIN * cap_top * fraction)), cap_top)}


def estimate(cfg: asrd_config.RunConfig) -> ProcessMemory:
    """Expected peak memory of one process training the members of ``cfg`` for ``cfg.steps`` steps."""
    rows = replay_rows(cfg, cfg.steps)
    fields = field_bytes(cfg)
    replay = sum(sum(fields[k]) * allocated_rows(r, cap) for k, (r, cap) in rows.items())
    resume = max(f * rows[k][0] for k in rows for f in fields[k])
    return ProcessMemory(members=cfg.n_members, replay_bytes=replay, resume_bytes=resume)


@functools.lru_cache(maxsize=None)
def _one_member(env: str, algo: str, overrides_json: str) -> ProcessMemory:
    return estimate(asrd_config.resolve(env, algo, json.loads(overrides_json), [{"seed": 0}]))


def of_process(env: str, algo: str, overrides: dict[str, Any], members: int) -> ProcessMemory:
    """``estimate`` for ``members`` members of (env, algo) with ``overrides`` (member fields do not
    change the replay)."""
    one = _one_member(env, algo, json.dumps(overrides, sort_keys=True))
    return dataclasses.replace(one, members=members)


def available_bytes() -> int:
    """Memory available to a new process now: ``MemAvailable`` of /proc/meminfo, else the physical memory."""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_run_fits(env: str, algo: str, overrides: dict[str, Any], members: int, window: int) -> None:
    """``MemoryLimitError`` where a run of ``members`` members would need more than the memory available
    now at its peak: the replay estimate above, plus each member's ASRD window (``window`` samples of one
    float64 per ε, allocated when the run starts). Checked before anything is allocated or written."""
    one = of_process(env, algo, overrides, 1)
    probe = asrd_config.resolve(env, algo, overrides, [{"seed": 0}])
    n_eps = envs.hierarchy_view(probe.env, probe.env_settings).subgoal_dim  # the box criterion's count, the most
    windows = members * window * n_eps * 8
    need = dataclasses.replace(one, members=members).peak_bytes + windows
    free = available_bytes()
    if need > free:
        parts = f"{members} member(s) × {format_size(one.member_bytes)}"
        if windows > 64 * MB:
            parts += f", ASRD windows {format_size(windows)}"
        raise MemoryLimitError(f"--seeds/--window/--steps: the run needs about {format_size(need)} at its peak "
                               f"({parts}), and {format_size(free)} is available")


def members_that_fit(one: ProcessMemory, limit_bytes: int) -> int:
    """The most members of this kind whose process stays within ``limit_bytes`` (0 if none fits)."""
    return max(0, (limit_bytes - BASE_BYTES - RETAINED_BYTES) // one.member_bytes)


_SIZE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*([KMGT])i?B?\s*$", re.IGNORECASE)
_UNITS = {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def parse_size(text: str) -> int:
    """``4G``, ``4GB``, ``4GiB``, ``512M``, ``1.5G`` -> bytes (powers of 1024, as Slurm reads them)."""
    match = _SIZE.match(text)
    if not match or float(match.group(1)) <= 0:
        raise ValueError(f"expected a size such as 4G or 512M, got '{text}'")
    return int(float(match.group(1)) * _UNITS[match.group(2).upper()])


def format_size(n_bytes: int) -> str:
    """Bytes as ``1.2 GB`` or ``380 MB`` (powers of 1024)."""
    return f"{n_bytes / 2**30:.1f} GB" if n_bytes >= 2**30 else f"{n_bytes / MB:.0f} MB"
