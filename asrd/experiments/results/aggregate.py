"""The paper's metric per run and its aggregation over seeds per cell.

Per run (one member): *final success* = mean evaluation success over the evaluations in the last
10 % of training steps (paper §5.3, "last 10% of time steps"; ``asrd.runs.final_success``).

Per cell, over its seeds, in percent:
- mean ± std with ``ddof=0`` (numpy's default). This is the paper's convention: Table 1 reports
  Platforms/HiTS/fixed SRD/multiplier 4 as 14.3 ± 35.0, which is exactly one success out of seven
  seeds with the population std (100·√(1/7·6/7) = 35.0; ``ddof=1`` would give 37.8);
- a 95 % percentile-bootstrap confidence interval of the mean (``scipy.stats.bootstrap``,
  10 000 resamples, fixed random state);
- the interquartile mean (IQM), ``scipy.stats.trim_mean(x, 0.25)``: the mean after dropping the
  lowest and highest quarter of seeds.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
from scipy import stats

from asrd import runs as asrd_runs
from asrd.experiments.sweeps import grid, store
from asrd.experiments.sweeps.spec import Reported, cell_key

CONFIDENCE = 0.95
N_RESAMPLES = 10_000
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class Stats:
    """Aggregate of per-seed values (all in percent)."""

    values: tuple[float, ...]
    seeds: tuple[int, ...]
    mean: float
    std: float
    ci_low: float
    ci_high: float
    iqm: float

    @property
    def n(self) -> int:
        return len(self.values)

    def text(self) -> str:
        return "n/a" if self.n == 0 else f"{self.mean:.1f} ± {self.std:.1f}"


def bootstrap_ci(values: np.ndarray, confidence: float = CONFIDENCE, n_resamples: int = N_RESAMPLES,
                 seed: int = BOOTSTRAP_SEED) -> tuple[float, float]:
    """Percentile-bootstrap CI of the mean; (nan, nan) below two values, (x, x) if all equal."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return (math.nan, math.nan)
    if np.ptp(values) == 0:
        return (float(values[0]), float(values[0]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = stats.bootstrap((values,), np.mean, confidence_level=confidence, n_resamples=n_resamples,
                              method="percentile", random_state=np.random.default_rng(seed), vectorized=True)
    return (float(res.confidence_interval.low), float(res.confidence_interval.high))


def summarise(values: list[float], seeds: list[int]) -> Stats:
    """Mean, population std, bootstrap CI and IQM of per-seed values (NaNs dropped)."""
    pairs = [(v, s) for v, s in zip(values, seeds) if not math.isnan(v)]
    arr = np.array([v for v, _ in pairs], dtype=float)
    if len(arr) == 0:
        nan = math.nan
        return Stats((), (), nan, nan, nan, nan, nan)
    low, high = bootstrap_ci(arr)
    return Stats(values=tuple(float(v) for v in arr), seeds=tuple(s for _, s in pairs), mean=float(arr.mean()),
                 std=float(arr.std(ddof=0)), ci_low=low, ci_high=high, iqm=float(stats.trim_mean(arr, 0.25)))


# ----------------------------------------------------------------------------- members on disk

@dataclass(frozen=True)
class MemberRef:
    """One member of one trainer run folder."""

    run_dir: Path
    index: int
    env: str
    algo: str
    steps: int
    member: dict[str, Any]
    run_id: str | None = None

    @property
    def done(self) -> bool:
        return asrd_runs.is_done(self.run_dir)

    def metrics(self) -> list[dict[str, float]]:
        return [r for r in _metrics(self.run_dir) if r["member"] == self.index]

    def final_success(self) -> float:
        """The paper's metric for this member, as a fraction in [0, 1] (NaN before its first evaluation)."""
        return asrd_runs.final_success(_metrics(self.run_dir), self.index, self.steps)

    def learner(self) -> list[dict[str, Any]]:
        """This member's ``learner.csv`` rows (none for a run written before the file existed)."""
        return [r for r in _cached_rows(self.run_dir, "learner.csv", asrd_runs.read_learner) if r["member"] == self.index]

    def subgoals(self) -> dict[str, np.ndarray]:
        data = _subgoals(self.run_dir)
        mask = data["member"] == self.index
        return {k: v[mask] for k, v in data.items()}


_ROWS_CACHE: dict[tuple[Path, float], list[dict[str, Any]]] = {}
_SUBGOAL_CACHE: dict[Path, dict[str, np.ndarray]] = {}


def _cached_rows(run_dir: Path, name: str, read: Callable[[Path], list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """The rows of ``run_dir/name`` as ``read`` gives them, read once per version of the file (its
    mtime); none where the file does not exist."""
    path = Path(run_dir) / name
    try:
        key = (path, path.stat().st_mtime)
    except OSError:
        return []
    if key not in _ROWS_CACHE:
        _ROWS_CACHE[key] = read(run_dir)
    return _ROWS_CACHE[key]


def _metrics(run_dir: Path) -> list[dict[str, float]]:
    return _cached_rows(run_dir, "metrics.csv", asrd_runs.read_metrics)


def _subgoals(run_dir: Path) -> dict[str, np.ndarray]:
    if run_dir not in _SUBGOAL_CACHE:
        _SUBGOAL_CACHE[run_dir] = asrd_runs.read_subgoals(run_dir)
    return _SUBGOAL_CACHE[run_dir]


def members_of_run_dir(run_dir: Path) -> list[MemberRef]:
    """Members of one trainer run folder, from its sweep manifest (or its config.yaml); its files are checked."""
    run_dir = Path(run_dir)
    if asrd_runs.is_run_folder(run_dir):
        asrd_runs.check_run_folder(run_dir)
    if (run_dir / store.MANIFEST).exists():
        m = store.read_manifest(run_dir)
        return [MemberRef(run_dir, i, m["env"], m["algo"], m["steps"], r["member"], r["run_id"])
                for i, r in enumerate(m["runs"])]
    cfg = asrd_runs.read_config(run_dir)
    members = cfg.get("members") or [{"seed": cfg["seed"]}]
    return [MemberRef(run_dir, i, cfg["env"], cfg["algo"], int(cfg["steps"]), dict(mem)) for i, mem in enumerate(members)]


def discover(paths: list[Path]) -> list[MemberRef]:
    """Every member under the given run folders and/or sweep folders."""
    out: list[MemberRef] = []
    for p in paths:
        p = Path(p)
        if asrd_runs.is_run_folder(p) or (p / store.MANIFEST).exists():
            out.extend(members_of_run_dir(p))
        elif store.procs_dir(p).exists():
            for rec in store.processes(p):
                out.extend(members_of_run_dir(rec.path))
        else:
            raise asrd_runs.RunFolderError(p, "missing" if not p.exists() else
                                           "expected a run folder (config.yaml) or a sweep folder (procs/)")
    return out


def plan_members(plan: grid.Plan, sweep_dirs: Path | Sequence[Path]) -> dict[str, MemberRef]:
    """Run id -> member in a finished process, for the runs of a plan that are done (their files checked).

    ``sweep_dirs`` is one sweep folder or several (a run found in any of them counts).
    """
    index = store.scan_all(sweep_dirs)
    out: dict[str, MemberRef] = {}
    for run in plan.runs:
        loc = index.get(run.run_id)
        if loc is not None and loc.proc.finished:
            out[run.run_id] = MemberRef(loc.proc.path, loc.index, run.env, run.algo, run.steps, run.member, run.run_id)
    return out


# ----------------------------------------------------------------------------- cells

@dataclass(frozen=True)
class CellResult:
    """One cell of an artefact: its axis values, our aggregate, and the paper's number if any."""

    key: tuple[Any, ...]
    cell: dict[str, Any]
    stats: Stats
    expected_seeds: tuple[int, ...]
    reported: Reported | None
    members: tuple[MemberRef, ...] = field(default=())

    @property
    def missing_seeds(self) -> tuple[int, ...]:
        return tuple(s for s in self.expected_seeds if s not in self.stats.seeds)


def aggregate(plan: grid.Plan, sweep_dirs: Path | Sequence[Path]) -> list[CellResult]:
    """The paper's metric for every cell of the plan, in spec order (unfinished seeds, and members stopped
    before any evaluation of their last 10 %, left out)."""
    found = plan_members(plan, sweep_dirs)
    by_cell: dict[tuple[Any, ...], list[grid.Run]] = {}
    cells: dict[tuple[Any, ...], dict[str, Any]] = {}
    for run in plan.runs:
        key = cell_key(plan.spec, run.cell)
        by_cell.setdefault(key, []).append(run)
        cells[key] = run.cell
    out = []
    for key, runs in by_cell.items():
        # a member stopped (non-finite networks) before any evaluation of its last 10 % has no
        # final success; it is left out of the cell, as an unfinished seed is, everywhere it is read
        finals = [(found[r.run_id], found[r.run_id].final_success()) for r in runs if r.run_id in found]
        kept = [(m, final) for m, final in finals if math.isfinite(final)]
        refs = [m for m, _ in kept]
        values = [100.0 * final for _, final in kept]
        seeds = [int(m.member["seed"]) for m in refs]
        out.append(CellResult(key=key, cell=cells[key], stats=summarise(values, seeds),
                              expected_seeds=tuple(r.seed for r in runs), reported=plan.spec.reported.get(key),
                              members=tuple(refs)))
    return out
