"""Final success and training speed per method, over any run folders (``asrd summarize --by-method``).

A method is what a member is trained with apart from its seed: env, algorithm, quantile order,
SRD multiplier, window and goal tolerance. Its members may sit in one run folder (asrd's batched
members) or in several (one folder per seed, as the flat baseline writes them). Per method: the
paper's metric over its seeds (mean ± population std and the 95 % bootstrap CI of the mean) and
how fast its runs trained, as agent-env-steps per second of wall-clock and of CPU time, from the
run folders' ``summary.json``; and how soon it learned: the env steps and the wall-clock seconds of
training at which a member is first evaluated at ``REACH`` success or more, taken over the seeds
as the value by which more than half of them had got there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from asrd import runs
from asrd.experiments.results import aggregate
from asrd.experiments.sweeps.budgets import MEMBER_AXES
from asrd.experiments.results.tables import show

METHOD_FIELDS = MEMBER_AXES  # what tells two methods of one env and algorithm apart
REACH = 0.95  # the eval success whose first arrival the "to 95 %" columns give


@dataclass
class Method:
    env: str
    algo: str
    fields: tuple[Any, ...]
    seeds: list[int] = field(default_factory=list)
    finals: list[float] = field(default_factory=list)  # percent, per seed
    reached: list[tuple[float, float] | None] = field(default_factory=list)  # per seed: first_reach
    run_dirs: set[Path] = field(default_factory=set)

    def label(self) -> str:
        quantile, multiplier, window, tolerance = self.fields
        parts = [show("env", self.env), show("algo", self.algo)]
        if self.algo in ("hac", "hits"):
            if quantile is None:
                parts.append("fixed SRD")
            else:
                orders = ", ".join(f"{q:g}" for q in quantile) if isinstance(quantile, tuple) else f"{quantile:g}"
                parts.append(f"ASRD q = {orders}, N {window}")
            if multiplier not in (None, 1, 1.0):
                parts.append(f"m {multiplier:g}")
        if tolerance not in (None, 1, 1.0):
            parts.append(f"tol ×{tolerance:g}")
        return " ".join(parts)


def fields_of(member: dict[str, Any]) -> tuple[Any, ...]:
    """What tells the member's method apart from others of its env and algorithm (``METHOD_FIELDS``)."""
    return tuple(tuple(v) if isinstance(v, list) else v for v in (member.get(f) for f in METHOD_FIELDS))


def collect(run_dirs: Sequence[Path]) -> list[Method]:
    """The methods of the finished members of these run folders, in the order first met."""
    methods: dict[tuple[Any, ...], Method] = {}
    for run_dir in map(Path, run_dirs):
        if not runs.is_done(run_dir):
            raise runs.RunFolderError(run_dir, "unfinished (no DONE): a method's final success needs its runs ended")
        config = runs.read_config(run_dir)
        summary = runs.read_summary(run_dir)
        rows = runs.read_metrics(run_dir)
        for i, member in enumerate(config["members"]):
            fields = fields_of(member)
            key = (config["env"], config["algo"], fields)
            method = methods.setdefault(key, Method(config["env"], config["algo"], fields))
            value = summary["final_success"][i]
            method.run_dirs.add(run_dir)
            if value is not None:
                method.seeds.append(int(member["seed"]))
                method.finals.append(100.0 * float(value))
                method.reached.append(first_reach(rows, i))
    return list(methods.values())


def first_reach(rows: list[dict[str, float]], member: int, success: float = REACH) -> tuple[float, float] | None:
    """(env steps, wall-clock seconds of its run folder's training) of the member's first evaluation with
    eval success ≥ ``success``; None if it never had one."""
    return next(((r["env_steps"], r["wall_time_s"]) for r in rows
                 if r["member"] == member and r["eval_success"] >= success), None)


def more_than_half(values: Sequence[float | None]) -> float:
    """The smallest value by which more than half of the seeds had got there (None: never; inf if
    half of them or more never did)."""
    ordered = sorted(math.inf if v is None else v for v in values)
    return ordered[len(ordered) // 2] if ordered else math.nan


def speed(run_dirs: set[Path]) -> tuple[float, float]:
    """(agent-env-steps per wall-clock second, per CPU second) of these run folders together."""
    steps = wall = cpu = 0.0
    for run_dir in run_dirs:
        summary = runs.read_summary(run_dir)
        steps += float(sum(summary.get("env_steps") or []))
        wall += float(summary.get("wall_time_s") or 0.0)
        cpu += float(summary.get("cpu_time_s") or 0.0)
    return (steps / wall if wall else math.nan, steps / cpu if cpu else math.nan)


def _rate(x: float) -> str:
    return "—" if math.isnan(x) else f"{x:,.0f}"


def _reach_cells(reached: Sequence[tuple[float, float] | None]) -> tuple[str, str]:
    if not reached:  # no seed of the method finished
        return "—", "—"
    n_reached = sum(r is not None for r in reached)
    steps = more_than_half([None if r is None else r[0] for r in reached])
    wall = more_than_half([None if r is None else r[1] for r in reached])
    count = f" ({n_reached}/{len(reached)} seeds)"
    if not math.isfinite(steps):
        return "not reached" + count, "—"
    return f"{steps / 1000:,.0f} k{count}", f"{wall:,.0f}"


def markdown(methods: Sequence[Method]) -> str:
    reach = f"{100 * REACH:g} %"
    lines = ["Final success: mean eval success over the evaluations in the last 10 % of each member's training "
             "steps, in %, mean ± std over seeds and the 95 % bootstrap CI of the mean. Speed: agent-env-steps "
             "per second of the runs' wall-clock and CPU time (evaluations and checkpoints included). To "
             f"{reach}: the env steps and the wall-clock seconds of its run folder's training at a member's first "
             f"evaluation at {reach} success or more; over the seeds, the value by which more than half of them "
             "had got there (the seeds of one asrd folder train together, so they share its clock).", "",
             f"| method | seeds | final success | 95 % CI | env steps to {reach} | wall s to {reach} | "
             "agent-env-steps/s (wall) | per CPU s | run folders |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in methods:
        stats = aggregate.summarise(m.finals, m.seeds)
        wall, cpu = speed(m.run_dirs)
        ci = "—" if stats.n < 2 else f"[{stats.ci_low:.1f}, {stats.ci_high:.1f}]"
        to_steps, to_wall = _reach_cells(m.reached)
        lines.append(f"| {m.label()} | {', '.join(map(str, m.seeds)) or 'none finished'} | {stats.text()} | {ci} | "
                     f"{to_steps} | {to_wall} | {_rate(wall)} | {_rate(cpu)} | "
                     f"{', '.join(sorted(p.name for p in m.run_dirs))} |")
    return "\n".join(lines) + "\n"
