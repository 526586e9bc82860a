"""Expansion of a spec under a budget into runs with stable ids, grouped into trainer processes.

A *run* is one member (one agent, one seed) of one grid cell. Its id is a hash of its resolved
configuration: the preset of (env, algo) with the spec's and the budget's overrides and the run's
steps applied, plus its normalised member fields. Equal configurations get equal ids in every spec
and budget, so a finished run is never trained twice.

A *process* is one call of ``asrd.trainer.train`` with K members: runs that share env, algorithm
and every non-member hyperparameter (they differ only in seed, quantile, window, SRD multiplier or
goal tolerance scale) are packed together, at most ``budget.members_per_process`` at a time, and
no more than fit ``budget.max_mem_per_process`` by the memory estimate.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from asrd import config as asrd_config
from asrd.experiments.sweeps import memory
from asrd.experiments.sweeps.budgets import MEMBER_AXES, Budget
from asrd.experiments.sweeps.spec import AXES, Spec, load_spec

ID_LENGTH = 12


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def digest(obj: Any, length: int = ID_LENGTH) -> str:
    return hashlib.sha256(_canonical(obj).encode()).hexdigest()[:length]


@dataclass(frozen=True)
class Run:
    """One member of one cell: what to train and where it belongs in the artefact."""

    run_id: str
    env: str
    algo: str
    seed: int
    member: dict[str, Any]
    cell: dict[str, Any]
    overrides: dict[str, Any]
    steps: int
    group_key: str

    @property
    def label(self) -> str:
        parts = [self.env, self.algo, f"seed={self.seed}"]
        parts += [f"{a}={self.member[a]}" for a in MEMBER_AXES]
        return " ".join(parts)


@dataclass(frozen=True)
class Process:
    """One trainer call: K runs that differ only in member fields."""

    env: str
    algo: str
    overrides: dict[str, Any]
    runs: tuple[Run, ...]

    @property
    def process_id(self) -> str:
        return f"{self.env}-{self.algo}-" + digest([self.runs[0].group_key, [r.run_id for r in self.runs]], 10)

    @property
    def steps(self) -> int:
        return self.runs[0].steps

    @property
    def members(self) -> list[dict[str, Any]]:
        return [dict(r.member) for r in self.runs]

    def resolve(self) -> asrd_config.RunConfig:
        return asrd_config.resolve(self.env, self.algo, self.overrides, self.members)


@dataclass(frozen=True)
class Plan:
    spec: Spec
    budget: Budget
    runs: tuple[Run, ...]
    processes: tuple[Process, ...]

    @property
    def agent_env_steps(self) -> int:
        """Training env steps summed over every member of every run (what the budget costs)."""
        return sum(r.steps for r in self.runs)

    def seeds(self) -> tuple[int, ...]:
        return budget_seeds(self.spec, self.budget)


def budget_seeds(spec: Spec, budget: Budget) -> tuple[int, ...]:
    """The seeds a budget trains: the spec's, the first n of them, or the budget's own list."""
    if isinstance(budget.seeds, tuple):
        return budget.seeds
    return spec.seeds if budget.seeds is None else spec.seeds[: budget.seeds]


def member_dict(cell: dict[str, Any], seed: int) -> dict[str, Any]:
    """Normalised member fields of one run (``asrd.config.member`` does the normalisation)."""
    data = {"seed": seed, **{a: cell[a] for a in MEMBER_AXES}}
    m = asrd_config.member(data)
    return member_fields(m)


def member_fields(m: asrd_config.MemberConfig) -> dict[str, Any]:
    """The member fields that a run id hashes: every field, but ``srd_epsilon`` only where it is set,
    so that the ids of runs from before the field existed stay as they were."""
    out = dataclasses.asdict(m)
    if out["srd_epsilon"] is None:
        del out["srd_epsilon"]
    for key in ("quantile", "srd_epsilon"):
        if isinstance(out.get(key), tuple):
            out[key] = list(out[key])
    return out


def run_overrides(spec: Spec, budget: Budget, env: str, algo: str) -> dict[str, Any]:
    """Spec overrides, then budget overrides, then the budget's steps for (env, algo)."""
    preset_steps = int(asrd_config.load_preset(env, algo)["steps"])
    merged = {**spec.overrides, **budget.overrides}
    base_steps = int(merged.get("steps", preset_steps))
    merged["steps"] = budget.run_steps(base_steps)
    return merged


_BASE_CACHE: dict[str, str] = {}


def _base_json(env: str, algo: str, overrides: dict[str, Any]) -> str:
    """Canonical JSON of preset + overrides (cached: presets are read-only package data)."""
    key = _canonical([env, algo, overrides])
    if key not in _BASE_CACHE:
        _BASE_CACHE[key] = _canonical(asrd_config.apply_overrides(asrd_config.load_preset(env, algo), overrides))
    return _BASE_CACHE[key]


def resolved_dict(env: str, algo: str, overrides: dict[str, Any], member: dict[str, Any]) -> dict[str, Any]:
    """The resolved configuration of one run as a plain dict (preset + overrides + the member)."""
    data = json.loads(_base_json(env, algo, overrides))
    data["members"] = [member]
    return data


def run_id(env: str, algo: str, overrides: dict[str, Any], member: dict[str, Any]) -> str:
    """Hash of the run's resolved configuration (preset, overrides, steps, member fields)."""
    return digest(resolved_dict(env, algo, overrides, member))


def _keep(cell: dict[str, Any], budget: Budget) -> bool:
    for axis, values in budget.restrict.items():
        if axis in ("env", "algo"):
            allowed: list[Any] = [str(v) for v in values]
        else:
            allowed = [None if v is None else (float(v) if axis != "window" else int(v)) for v in values]
        if cell[axis] not in allowed:
            return False
    return True


def expand(spec: Spec, budget: Budget) -> Plan:
    """All runs of ``spec`` under ``budget`` and their grouping into processes (deterministic)."""
    runs: list[Run] = []
    seeds = budget_seeds(spec, budget)
    cache: dict[tuple[str, str], dict[str, Any]] = {}
    for cell in spec.cells():
        if not _keep(cell, budget):
            continue
        env, algo = cell["env"], cell["algo"]
        if (env, algo) not in cache:
            cache[(env, algo)] = run_overrides(spec, budget, env, algo)
        overrides = cache[(env, algo)]
        group_key = digest([env, algo, overrides])
        for seed in seeds:
            member = member_dict(cell, seed)
            runs.append(Run(run_id=run_id(env, algo, overrides, member), env=env, algo=algo, seed=seed,
                            member=member, cell=dict(cell), overrides=overrides, steps=int(overrides["steps"]),
                            group_key=group_key))
    return Plan(spec=spec, budget=budget, runs=tuple(runs), processes=tuple(group(runs, budget)))


def plans_in(paper_dir: Path) -> Callable[[str, str], Plan]:
    """``(artefact, budget) -> Plan`` for the specs ``paper_dir/<artefact>.yaml``, each spec read once."""
    specs: dict[str, Spec] = {}

    def plan_of(artefact: str, budget: str) -> Plan:
        if artefact not in specs:
            specs[artefact] = load_spec(Path(paper_dir) / f"{artefact}.yaml")
        return expand(specs[artefact], specs[artefact].budget(budget))

    return plan_of


def members_per_process(run: Run, budget: Budget) -> int:
    """The budget's members per process, fewer where its memory limit asks for it."""
    limit = budget.max_mem_per_process
    if limit is None:
        return budget.members_per_process
    one = memory.of_process(run.env, run.algo, run.overrides, 1)
    fit = memory.members_that_fit(one, limit)
    if fit == 0:
        raise memory.MemoryLimitError(
            f"--max-mem-per-process: expected at least {memory.format_size(one.peak_bytes)} (a process with one "
            f"member of {run.env} {run.algo} at {run.steps:,} steps), got {memory.format_size(limit)}")
    return min(budget.members_per_process, fit)


def group(runs: list[Run] | tuple[Run, ...], budget: Budget) -> list[Process]:
    """Pack compatible runs (same env, algo and overrides) into processes of at most K members
    (``members_per_process``).

    Runs keep their order inside a group (cell by cell, seed by seed), so one process holds the
    seeds of neighbouring cells; duplicates (equal ids) are trained once.
    """
    by_group: dict[str, list[Run]] = {}
    seen: set[str] = set()
    for r in runs:
        if r.run_id in seen:
            continue
        seen.add(r.run_id)
        by_group.setdefault(r.group_key, []).append(r)
    out = []
    for members in by_group.values():
        n_chunks = -(-len(members) // members_per_process(members[0], budget))
        size = -(-len(members) // n_chunks)  # balanced chunks
        for i in range(0, len(members), size):
            chunk = tuple(members[i:i + size])
            out.append(Process(env=chunk[0].env, algo=chunk[0].algo, overrides=chunk[0].overrides, runs=chunk))
    return out


__all__ = ["AXES", "Plan", "Process", "Run", "expand", "group", "run_id", "budget_seeds"]
