"""Reproduce one artefact: sweep what is missing, aggregate, render into ``results/<artefact>/<budget>/``.

Tables (``render.kind: table``) give ``table.md``, ``table.tex``, ``cells.csv``, ``seeds.csv`` and a
plot of the cells (``cells.png``/``.pdf``) plus the learning curves behind them (``curves.*``).
Curve figures give ``curves.*``; histogram figures give ``histograms.*`` (and ``curves.*``).
Every output states the budget; ``budget.txt`` repeats it with the run counts.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.console import Console

from asrd.experiments import aggregate, grid, plots, tables
from asrd.experiments.spec import Spec, load_spec
from asrd.experiments.sweep import SweepResult, run_sweep

ARTEFACTS = ("table1", "table2", "figure4", "figure5")


def paper_dir() -> Path:
    """The folder of the paper specs (``paper/`` at the project root)."""
    return Path(__file__).resolve().parents[2] / "paper"


def spec_path(artefact: str) -> Path:
    return paper_dir() / f"{artefact}.yaml"


def load_artefact(artefact_or_spec: str | Path) -> Spec:
    """The spec of a paper artefact (``table1``, ...) or of a spec file."""
    path = Path(artefact_or_spec)
    return load_spec(path if path.suffix in (".yaml", ".yml") else spec_path(str(artefact_or_spec)))


def results_folder(results_dir: Path, spec: Spec, budget: str) -> Path:
    return Path(results_dir) / spec.artefact / budget


def is_results_folder(path: Path) -> bool:
    """A folder ``render`` or ``reproduce`` wrote into (it holds ``budget.txt`` or an archived ``sweep/``)."""
    return (Path(path) / "budget.txt").exists() or (Path(path) / "sweep").is_dir()


@dataclass
class Rendered:
    out_dir: Path
    files: list[Path]
    results: list[aggregate.CellResult]


def render(plan: grid.Plan, sweep_dir: Path, out_dir: Path) -> Rendered:
    """Aggregate the finished runs of a plan and write its tables and figures."""
    spec = plan.spec
    results = aggregate.aggregate(plan, sweep_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    budget_text = plan.budget.describe()
    refs = [m for r in results for m in r.members]
    r = spec.render
    if r.kind == "table":
        files += tables.write_tables(plan, results, out_dir)
        files += plots.plot_table_cells(results, r.rows, r.columns or "", out_dir / "cells",
                                        f"{spec.paper_ref}: {spec.title}", budget_text, len(plan.seeds()))
    if refs:
        if r.kind == "curves":
            files += plots.plot_curves(refs, out_dir / "curves", f"{spec.paper_ref}: {spec.title}", budget_text,
                                       panels=[r.panels] if r.panels else None, lines=r.lines)
        else:
            files += plots.plot_curves(refs, out_dir / "curves", f"{spec.paper_ref}: learning curves", budget_text)
        if r.kind == "histograms":
            files += plots.plot_histograms(refs, out_dir / "histograms", f"{spec.paper_ref}: {spec.title}",
                                           budget_text, panels=r.panels, compare=r.compare or "quantile",
                                           phases=r.phases)
    n_done = sum(len(c.members) for c in results)
    (out_dir / "budget.txt").write_text(
        f"{budget_text}\nruns planned: {len(plan.runs)}; runs finished and aggregated: {n_done}\n"
        f"seeds: {', '.join(map(str, plan.seeds()))}\nsweep folder: {sweep_dir}\n")
    files.append(out_dir / "budget.txt")
    return Rendered(out_dir, files, results)


def archive_sweep(sweep_dir: Path, archive_dir: Path) -> None:
    """Copy a sweep folder without its checkpoints beside the rendered results.

    The copy holds every finished run's config, metrics, subgoal records and summary, so the
    results can be rebuilt from it alone: ``asrd reproduce ARTEFACT --budget B --sweep-dir ARCHIVE``
    finds every run DONE, trains nothing, and renders again.
    """
    if sweep_dir.resolve() == archive_dir.resolve():
        return
    if archive_dir.exists():
        shutil.rmtree(archive_dir)
    shutil.copytree(sweep_dir, archive_dir, ignore=shutil.ignore_patterns("checkpoints", "*.lock"))


def reproduce(spec: Spec, budget: str, sweep_dir: Path, results_dir: Path, jobs: int = 1, backend: str = "local",
              retry_failed: bool = False, console: Console | None = None,
              **sweep_kwargs: Any) -> tuple[SweepResult, Rendered]:
    """Train what is missing of ``spec`` under ``budget`` in ``sweep_dir``, then archive and render it."""
    plan = grid.expand(spec, spec.budget(budget))
    result = run_sweep(plan, sweep_dir, jobs=jobs, backend=backend, retry_failed=retry_failed,
                       console=console, **sweep_kwargs)
    out_dir = results_folder(results_dir, spec, budget)
    archive_sweep(sweep_dir, out_dir / "sweep")
    rendered = render(plan, out_dir / "sweep", out_dir)
    with (out_dir / "budget.txt").open("a") as f:
        f.write(f"rebuild from the files here: asrd reproduce {spec.artefact} --budget {budget} "
                f"--sweep-dir {out_dir / 'sweep'}\n")
    return result, rendered
