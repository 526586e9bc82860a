"""Named compute budgets.

A budget decides how long every run trains and may shrink the grid (fewer seeds, a subset of an
axis). Whatever it restricts is stated by ``Budget.describe()``, which every output prints.

- ``paper``: the original step counts per env and algorithm (the presets' ``steps``), all seeds,
  the full grid;
- ``short``: a tenth of the original steps, all seeds, the full grid;
- ``smoke``: a pipeline check that CI can afford: 500 env steps per run, two seeds, SRD multiplier 1
  only, evaluation after every round. Its numbers mean nothing about learning.

A spec may override fields of these budgets or add new ones in its ``budgets:`` section.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from asrd.validation import is_int, is_num, suggest

MEMBER_AXES = ("quantile", "srd_multiplier", "window", "goal_tolerance_scale")
AXES = ("env", "algo") + MEMBER_AXES  # the grid axes of every spec
BUDGET_FIELDS = ("description", "steps", "steps_scale", "seeds", "restrict", "overrides", "members_per_process")


@dataclass(frozen=True)
class Budget:
    """How much compute one sweep spends.

    ``steps`` (absolute env steps per run) wins over ``steps_scale`` (fraction of the preset's
    steps); ``seeds`` None keeps the spec's seeds, an int keeps the first n of them, a list names
    the seeds (more than the paper ran, to narrow a wide CI: a run's id does not depend on its
    budget, so the spec's seeds that other budgets trained are found, not trained again);
    ``restrict`` maps a grid axis (env, algo or a member axis) to the values kept; ``overrides`` are dotted config keys
    applied to every run; ``members_per_process`` bounds the members of one trainer process, and
    ``max_mem_per_process`` (bytes, from ``asrd sweep --max-mem-per-process``) bounds them further
    so that each process's expected peak memory fits (``asrd.experiments.sweeps.memory``).
    """

    name: str
    description: str = ""
    steps: int | None = None
    steps_scale: float = 1.0
    seeds: int | tuple[int, ...] | None = None
    restrict: dict[str, tuple[Any, ...]] = field(default_factory=dict)
    overrides: dict[str, Any] = field(default_factory=dict)
    members_per_process: int = 10
    max_mem_per_process: int | None = None

    def run_steps(self, preset_steps: int) -> int:
        """Env steps of one run under this budget."""
        if self.steps is not None:
            return self.steps
        return max(1, int(math.ceil(preset_steps * self.steps_scale)))

    def describe(self) -> str:
        """One line saying what this budget changes relative to the paper."""
        parts = [f"budget '{self.name}'"]
        if self.steps is not None:
            parts.append(f"{self.steps} env steps per run")
        elif self.steps_scale != 1.0:
            parts.append(f"{self.steps_scale:g} x the original env steps per run")
        else:
            parts.append("the original env steps per run")
        if isinstance(self.seeds, tuple):
            parts.append(f"seeds {_seed_range(self.seeds)}")
        elif self.seeds is not None:
            parts.append(f"only the first {self.seeds} seed(s)")
        for axis, values in self.restrict.items():
            parts.append(f"{axis} restricted to {', '.join(_fmt(v) for v in values)}")
        if self.overrides:
            parts.append("overrides " + ", ".join(f"{k}={v}" for k, v in self.overrides.items()))
        return "; ".join(parts)

    @property
    def is_restricted(self) -> bool:
        return self.seeds is not None or bool(self.restrict)


def _seed_range(seeds: tuple[int, ...]) -> str:
    """"0-9" for consecutive seeds, else the list."""
    if len(seeds) > 2 and list(seeds) == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def _fmt(v: Any) -> str:
    return "fixed SRD" if v is None else f"{v:g}" if isinstance(v, float) else str(v)


DEFAULT_BUDGETS: dict[str, dict[str, Any]] = {
    "paper": {"description": "the paper's step counts (the presets' steps), all seeds, full grid",
              "members_per_process": 10},
    "short": {"description": "a tenth of the paper's steps, all seeds, full grid",
              "steps_scale": 0.1, "members_per_process": 10},
    "smoke": {"description": "pipeline check: tiny runs, 2 seeds, SRD multiplier 1 only; not a result",
              "steps": 500, "seeds": 2, "restrict": {"srd_multiplier": [1.0]},
              "overrides": {"test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 1,
                            "low.learning_starts": 100, "top.learning_starts": 100},
              "members_per_process": 40},
}


class BudgetError(ValueError):
    """A bad budget field: ``field`` names it, ``expected`` says what was expected."""

    def __init__(self, fieldname: str, expected: str, got: Any) -> None:
        self.field, self.expected, self.got = fieldname, expected, got
        super().__init__(f"{fieldname}: expected {expected}, got {got!r}")


def parse_budget(name: str, data: Any, prefix: str) -> Budget:
    """Validate one budget mapping; errors name ``prefix.<field>``."""
    if not isinstance(data, dict):
        raise BudgetError(prefix, "a mapping of budget fields", data)
    for key in data:
        if key not in BUDGET_FIELDS:
            raise BudgetError(f"{prefix}.{key}", f"one of {', '.join(BUDGET_FIELDS)}{suggest(str(key), list(BUDGET_FIELDS))}", key)
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise BudgetError(f"{prefix}.description", "a string", desc)
    steps = data.get("steps")
    if steps is not None and not (is_int(steps) and steps > 0):
        raise BudgetError(f"{prefix}.steps", "null or a positive integer", steps)
    scale = data.get("steps_scale", 1.0)
    if not (is_num(scale) and scale > 0):
        raise BudgetError(f"{prefix}.steps_scale", "a positive number", scale)
    seeds = data.get("seeds")
    if isinstance(seeds, list):
        if not seeds or not all(is_int(x) and x >= 0 for x in seeds) or len(set(seeds)) != len(seeds):
            raise BudgetError(f"{prefix}.seeds", "a list of distinct non-negative integers", seeds)
        seeds = tuple(seeds)
    elif seeds is not None and not (is_int(seeds) and seeds > 0):
        raise BudgetError(f"{prefix}.seeds", "null, a positive integer (keep the first n seeds) or a list of seeds",
                          seeds)
    restrict = data.get("restrict") or {}
    if not isinstance(restrict, dict):
        raise BudgetError(f"{prefix}.restrict", "a mapping of grid axis to a list of values", restrict)
    parsed: dict[str, tuple[Any, ...]] = {}
    for axis, values in restrict.items():
        if axis not in AXES:
            raise BudgetError(f"{prefix}.restrict.{axis}", f"one of {', '.join(AXES)}{suggest(str(axis), list(AXES))}", axis)
        if not isinstance(values, list) or not values:
            raise BudgetError(f"{prefix}.restrict.{axis}", "a non-empty list of values", values)
        parsed[axis] = tuple(values)
    overrides = data.get("overrides") or {}
    if not isinstance(overrides, dict) or not all(isinstance(k, str) for k in overrides):
        raise BudgetError(f"{prefix}.overrides", "a mapping of dotted config keys to values", overrides)
    mpp = data.get("members_per_process", 10)
    if not (is_int(mpp) and mpp > 0):
        raise BudgetError(f"{prefix}.members_per_process", "a positive integer", mpp)
    return Budget(name=name, description=desc, steps=steps, steps_scale=float(scale), seeds=seeds,
                  restrict=parsed, overrides=dict(overrides), members_per_process=mpp)


def merged(spec_budgets: dict[str, Any] | None) -> dict[str, dict[str, Any]]:
    """Default budgets with a spec's ``budgets:`` section merged in field by field."""
    out = {k: dict(v) for k, v in DEFAULT_BUDGETS.items()}
    for name, data in (spec_budgets or {}).items():
        base = out.get(name, {})
        out[name] = {**base, **data} if isinstance(data, dict) else data
    return out


def replace(budget: Budget, **changes: Any) -> Budget:
    return dataclasses.replace(budget, **changes)
