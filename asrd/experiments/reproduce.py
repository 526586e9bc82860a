"""Reproduce one artefact: sweep what is missing, aggregate, render into ``results/<artefact>/<budget>/``.

Tables (``render.kind: table``) give ``table.md``, ``table.tex``, ``cells.csv``, ``seeds.csv`` and a
plot of the cells (``cells.png``/``.pdf``) plus the learning curves behind them (``curves.*``).
Curve figures give ``curves.*``; histogram figures give ``histograms.*``, the statistics of their
panels (``histograms_stats.md``/``.csv``) and ``curves.*``. Learning curves carry the paper's final
success of every cell a paper spec reports, as a dashed line.
Every output states the budget; ``budget.txt`` repeats it with the run counts and the sweep folders that
hold the runs. Rendering the same runs again writes the same bytes (no dates in the files), so
reproducing a committed budget leaves its folder as committed.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence


from asrd import runs as asrd_runs
from asrd.experiments.studies import ablate
from asrd.experiments.results import aggregate, plots, references, tables
from asrd.experiments.sweeps import grid, store
from asrd.experiments.sweeps import sweep as sweep_mod
from asrd.experiments.sweeps.committed import Coverage, committed_sweeps
from asrd.experiments.sweeps.spec import Reported, Spec, load_spec
from asrd.experiments.sweeps.sweep import SweepResult, run_sweep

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


def paper_references(spec: Spec) -> dict[references.CellValues, Reported]:
    """The paper's final success of every cell of ``spec`` that it or a paper spec (``paper/``) reports."""
    return references.paper_finals(spec, [load_artefact(a) for a in ARTEFACTS])


@dataclass
class Rendered:
    out_dir: Path
    files: list[Path]
    results: list[aggregate.CellResult]


def render(plan: grid.Plan, sweep_dirs: Path | Sequence[Path], out_dir: Path) -> Rendered:
    """Aggregate the finished runs of a plan (found in one or several sweep folders) and write its tables and figures."""
    spec = plan.spec
    sources = [Path(sweep_dirs)] if isinstance(sweep_dirs, (str, Path)) else [Path(d) for d in sweep_dirs]
    results = aggregate.aggregate(plan, sources)
    out_dir.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    budget_text = plan.budget.describe()
    refs = [m for r in results for m in r.members]
    r = spec.render
    if r.kind == "table":
        files += tables.write_tables(plan, results, out_dir)
        if r.final_eps_control:  # the controls of ``asrd ablate final-eps``, beside the table
            rows = ablate.spec_rows(results, sources)
            title = f"{spec.paper_ref or spec.artefact}: ASRD against a fixed SRD at its final ε"
            files += ablate.write_table(rows, out_dir, title)
            with (out_dir / "table.md").open("a") as f:
                f.write("\n#" + ablate.markdown(rows, title))
        files += plots.plot_table_cells(results, r.rows, r.columns or "", out_dir / "cells",
                                        f"{spec.paper_ref}: {spec.title}", budget_text, len(plan.seeds()))
    if refs:
        finals = paper_references(spec)
        if r.kind == "curves":
            files += plots.plot_curves(refs, out_dir / "curves", f"{spec.paper_ref}: {spec.title}", budget_text,
                                       panels=[r.panels] if r.panels else None, lines=r.lines, references=finals)
        else:
            files += plots.plot_curves(refs, out_dir / "curves", f"{spec.paper_ref}: learning curves", budget_text,
                                       references=finals)
        if r.kind == "histograms":
            files += plots.plot_histograms(refs, out_dir / "histograms", f"{spec.paper_ref}: {spec.title}",
                                           budget_text, panels=r.panels, compare=r.compare or "quantile",
                                           phases=r.phases)
    n_done = sum(len(c.members) for c in results)
    (out_dir / "budget.txt").write_text(
        f"{budget_text}\nruns planned: {len(plan.runs)}; runs finished and aggregated: {n_done}\n"
        f"seeds: {', '.join(map(str, plan.seeds()))}\n"
        f"sweep folders: {', '.join(map(str, holding_sources(refs, sources))) or 'none'}\n")
    files.append(out_dir / "budget.txt")
    return Rendered(out_dir, files, results)


def holding_sources(refs: Sequence[aggregate.MemberRef], sources: Sequence[Path]) -> list[Path]:
    """The sweep folders of ``sources`` that hold a process of ``refs``, in their order: what
    ``budget.txt`` names, so that committing another budget's sweep folder leaves it as it is."""
    procs = {Path(r.run_dir).resolve().parent for r in refs}
    return [s for s in sources if store.procs_dir(s).resolve() in procs]


def archive_sweep(plan: grid.Plan, sweep_dir: Path, archive_dir: Path,
                  committed_elsewhere: Sequence[Path] = ()) -> list[Path]:
    """Copy the finished processes of a sweep folder that hold runs of ``plan`` into an archive, without checkpoints.

    The archive holds every such run's config, metrics, subgoal records and summary, so the results
    can be rebuilt from it alone. Processes of other artefacts or budgets that share the sweep
    folder are left out, and so are those that another committed archive (``committed_elsewhere``)
    already holds finished (a process id names its runs, so one name is one process): a budget
    that shares runs with another reads them there. Processes already in the archive and not in
    the sweep folder stay. Returns the copied process folders.
    """
    if sweep_dir.resolve() == archive_dir.resolve():
        return []
    wanted = {r.run_id for r in plan.runs}
    elsewhere = [d for d in committed_elsewhere if d.resolve() != archive_dir.resolve()]
    procs = sorted({loc.proc.path for rid, loc in store.scan(sweep_dir).items() if rid in wanted and loc.proc.done
                    and not any(asrd_runs.is_done(store.procs_dir(d) / loc.proc.path.name) for d in elsewhere)})
    store.procs_dir(archive_dir).mkdir(parents=True, exist_ok=True)
    # the plan's own spec and budget: a shared sweep folder's files name whichever sweep wrote last
    sweep_mod.save_spec_copy(plan, archive_dir, sweep_mod.read_sweep_info(archive_dir))
    copied = []
    for proc in procs:
        target = store.procs_dir(archive_dir) / proc.name
        if target.exists():
            shutil.rmtree(target)
        shutil.copytree(proc, target, ignore=shutil.ignore_patterns("checkpoints", "*.lock", "submitit"))
        copied.append(target)
    return copied


def result_sources(results_dir: Path, sweep_dir: Path | None) -> list[Path]:
    """Where finished runs are looked for: every committed sweep folder, then the local sweep folder."""
    sources = committed_sweeps(results_dir)
    if sweep_dir is not None and store.procs_dir(sweep_dir).is_dir() and sweep_dir.resolve() not in {
            s.resolve() for s in sources}:
        sources.append(sweep_dir)
    return sources


def train_missing(cov: Coverage, sweep_dir: Path, **sweep_kwargs: Any) -> SweepResult:
    """Train the runs of a plan that no source holds yet, into ``sweep_dir`` (resumable)."""
    plan = cov.plan
    missing = grid.Plan(spec=plan.spec, budget=plan.budget, runs=cov.missing,
                        processes=tuple(cov.missing_processes))
    return run_sweep(missing, sweep_dir, **sweep_kwargs)


def render_artefact(plan: grid.Plan, sources: Sequence[Path], results_dir: Path,
                    trained_in: Path | None = None, out_dir: Path | None = None) -> Rendered:
    """Render ``results/<artefact>/<budget>/`` (or ``out_dir``) from the finished runs in ``sources``.

    The finished runs of the plan in the local sweep folder (``trained_in``: trained in this call
    or by an earlier ``asrd sweep``) are archived into the output's ``sweep/`` first, so that the
    committed results alone rebuild the outputs.
    """
    out_dir = out_dir or results_folder(results_dir, plan.spec, plan.budget.name)
    archive = out_dir / "sweep"
    dirs = [d for d in sources if trained_in is None or d.resolve() != trained_in.resolve()]
    if trained_in is not None:
        archive_sweep(plan, trained_in, archive, committed_elsewhere=dirs)
    if store.procs_dir(archive).is_dir() and archive.resolve() not in {d.resolve() for d in dirs}:
        dirs.append(archive)
    rendered = render(plan, dirs, out_dir)
    with (out_dir / "budget.txt").open("a") as f:
        f.write(f"rebuild from the committed results: asrd reproduce {plan.spec.artefact} --budget {plan.budget.name}\n")
    return rendered
