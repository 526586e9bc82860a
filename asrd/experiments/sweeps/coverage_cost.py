"""What the runs a plan misses from the results would cost, per env and algorithm: what
``asrd reproduce`` shows before it trains anything.

Costs use the speeds of whole committed runs where an env and algorithm have them, else the
benchmark's scaled by the ratio of whole-run to benchmark speed where both are known
(``cost.combined``). A cell is complete where every one of its runs is done and none stopped
before its budget.
"""

from __future__ import annotations

from dataclasses import dataclass

from asrd.experiments.sweeps import cost, grid
from asrd.experiments.sweeps.committed import Coverage
from asrd.experiments.sweeps.spec import cell_key


@dataclass(frozen=True)
class PairCost:
    """One env and algorithm of a plan: its complete cells, done and stopped runs, and the
    agent-env-steps and hours (None: unmeasured) its missing runs need, with where their speed is from."""

    env: str
    algo: str
    complete_cells: int
    cells: int
    done_runs: int
    runs: int
    stopped_runs: int
    missing_agent_env_steps: int
    hours_here: float | None
    hours_on_cluster: float | None
    speed_from: str


@dataclass(frozen=True)
class CoverageCost:
    """Per env and algorithm, and in all, what the missing runs cost on ``jobs`` cores here and on a
    cluster with one core per process; ``calibration`` is the factor the benchmark speeds were scaled by."""

    pairs: tuple[PairCost, ...]
    hours_here: float | None
    hours_on_cluster: float | None
    calibration: float | None


def coverage_cost(cov: Coverage, jobs: int, benchmark: cost.Speeds, measured: cost.Speeds) -> CoverageCost:
    """The cost of the runs ``cov`` misses, from the ``benchmark`` speeds and those ``measured`` from whole committed runs."""
    speeds = cost.combined(benchmark, measured)
    factor = cost.calibration(benchmark, measured)
    scaled = "benchmark" if factor is None else f"benchmark × {factor:.2f}"
    plan = cov.plan
    done_ids = {r.run_id for r in cov.done}
    stopped_ids = {r.run_id for r in cov.stopped}
    by_pair: dict[tuple[str, str], list[grid.Run]] = {}
    for r in plan.runs:
        by_pair.setdefault((r.env, r.algo), []).append(r)
    pairs = []
    for (env, algo), pair_runs in by_pair.items():
        cells: dict[tuple, list[bool]] = {}
        for r in pair_runs:
            cells.setdefault(cell_key(plan.spec, r.cell), []).append(r.run_id in done_ids and r.run_id not in stopped_ids)
        missing = [r for r in pair_runs if r.run_id not in done_ids]
        here, cluster = cost.estimate(grid.group(missing, plan.budget), jobs, speeds)
        pairs.append(PairCost(
            env, algo, sum(all(v) for v in cells.values()), len(cells), len(pair_runs) - len(missing), len(pair_runs),
            sum(r.run_id in stopped_ids for r in pair_runs), sum(r.steps for r in missing), here, cluster,
            "committed runs" if (env, algo) in measured else scaled if (env, algo) in benchmark else "—"))
    here, cluster = cost.estimate(cov.missing_processes, jobs, speeds)
    return CoverageCost(tuple(pairs), here, cluster, factor)
