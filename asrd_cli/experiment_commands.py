"""``asrd sweep``, ``asrd reproduce``, ``asrd report`` and ``asrd plot curves|histograms|learner|table``.

Thin: parse, validate, call ``asrd.experiments``, print. A bad spec, budget, path or sweep folder
prints one line ``error: <file>: <field>: expected ..., got ...`` and exits with code 2
(``asrd_cli.errors``). The library is imported when a command runs.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer
from rich.console import Console
from rich.table import Table

from asrd_cli.errors import check_output_file, check_output_folder, fail, one_line_errors
from asrd_cli.options import parse_params, parse_where
from asrd_cli.runtime_options import acting_option, device_option, env_workers_option, replay_option, runtime_of

if TYPE_CHECKING:
    from asrd.experiments.results import aggregate
    from asrd.experiments.sweeps import committed, grid
    from asrd.experiments.sweeps.coverage_cost import CoverageCost
    from asrd.experiments.sweeps.dry_run import DryRun, ToFinish

console = Console(stderr=True, width=None if sys.stderr.isatty() else 160)
out_console = Console(width=None if sys.stdout.isatty() else 160)


def _table(title: str, columns: tuple[str, ...], rows: tuple[tuple[str, ...], ...]) -> Table:
    table = Table(title=title)
    for col in columns:
        table.add_column(col)
    for row in rows:
        table.add_row(*row)
    return table


def print_dry_run(plan: grid.Plan, sweep_dir: Path, dry: DryRun) -> None:
    """The dry run of ``plan`` into ``sweep_dir``: what is done and to do there, and its tables."""
    from asrd.experiments.sweeps import memory
    from asrd.experiments.sweeps.budgets import MEMBER_AXES

    spec, state = plan.spec, dry.state
    out_console.print(f"[bold]{spec.artefact}[/] ({spec.path}): {plan.budget.describe()}")
    out_console.print(f"seeds {list(plan.seeds())}; {len(plan.runs)} runs in {len(plan.processes)} processes; "
                      f"{plan.agent_env_steps:,} agent-env-steps")
    out_console.print(f"in {sweep_dir}: {len(state.done)} runs done, {len(state.failed)} failed, "
                      f"{state.runs_in(state.to_run)} runs in {len(state.to_run)} unfinished processes to resume, "
                      f"{sum(len(p.runs) for p in state.new)} runs in {len(state.new)} new processes")
    if dry.peak_bytes:
        out_console.print(f"expected peak memory per process: up to {memory.format_size(max(dry.peak_bytes))} "
                          "(--backend slurm asks this much for each job, rounded up to 256 MB)")
    out_console.print(_table("processes (one trainer call each)", (
        "process", "env", "algo", "members", "steps", "peak memory", "member axes (values)"), dry.processes))
    if dry.unfinished:
        out_console.print(_table(
            "unfinished processes: training so far (from their metrics.csv, written at each checkpoint)",
            ("process", "members", "env steps per member", "of the budget", "wall time",
             "left at its pace so far (or est.)"),
            dry.unfinished))
    out_console.print(to_finish_text(dry.to_finish))
    if dry.runs is not None:
        out_console.print(_table("runs", ("run id", "env", "algo", "seed") + MEMBER_AXES + ("steps",), dry.runs))
    out_console.print(_table("cost per budget", ("budget", "runs", "processes", "agent-env-steps", "what it changes"),
                             dry.budgets))


def to_finish_text(left: ToFinish) -> str:
    """One line: what the plan's unfinished and new processes still need here, and where the figures come from."""
    if not left.processes:
        return "to finish: nothing left to train here"
    head = f"to finish: {left.processes} processes ({left.estimated} of them not trained yet, so estimated)"
    if left.core_seconds is None or left.seconds_on_jobs is None:
        return f"{head}; time unknown: an env and algorithm with no measured speed"
    scaled = "" if left.calibration is None else f" × {left.calibration:.2f}"
    return (f"{head}: about {_hours(left.core_seconds / 3600)} of one core in all, "
            f"{_hours(left.seconds_on_jobs / 3600)} with -j {left.jobs}; a process that has trained at its pace "
            "so far (wall time), the others from the "
            "CPU time of finished runs of their env and algorithm (committed or in this folder), else from "
            f"results/benchmarks/throughput.md{scaled}")


def _hours(h: float | None) -> str:
    from asrd.experiments.sweeps.progress import hours_text

    return "unknown" if h is None else hours_text(h * 3600)


def print_coverage(cov: committed.Coverage, jobs: int, costs: CoverageCost) -> None:
    """Which runs of a plan the results hold, per env and algorithm, and what the missing ones cost."""
    plan = cov.plan
    out_console.print(f"[bold]{plan.spec.artefact}[/]: {plan.budget.describe()}")
    t = Table(title="runs the results hold, and what the missing ones cost")
    for col in ("env", "algo", "cells complete", "runs done", "of them stopped", "missing agent-env-steps",
                f"time here (-j {jobs})", "time on a cluster", "speed from"):
        t.add_column(col)
    for p in costs.pairs:
        t.add_row(p.env, p.algo, f"{p.complete_cells}/{p.cells}", f"{p.done_runs}/{p.runs}", str(p.stopped_runs),
                  f"{p.missing_agent_env_steps:,}", _hours(p.hours_here), _hours(p.hours_on_cluster), p.speed_from)
    out_console.print(t)
    factor = costs.calibration
    if cov.stopped:
        out_console.print(f"{len(cov.stopped)} finished run(s) stopped before their budget (see each summary.json's "
                          "member_status): their cells are not complete until they are trained again "
                          "(paper/campaign.sh trains their processes again)")
    out_console.print(f"{len(cov.done)} of {len(plan.runs)} runs done; {len(cov.missing)} missing "
                      f"({cov.missing_agent_env_steps:,} agent-env-steps): about {_hours(costs.hours_here)} here on "
                      f"{jobs} core(s), {_hours(costs.hours_on_cluster)} on a cluster with one core per process "
                      "(from the CPU time of committed runs of the same env and algorithm, else from "
                      "results/benchmarks/throughput.md"
                      + ("" if factor is None else f", times {factor:.2f}: the median ratio of whole-run speed to "
                         "benchmark speed where both are measured") + ")")


def _checkpoint_cadence(every: int | None, minutes: float | None) -> tuple[int | None, float | None]:
    """``--checkpoint-every`` and ``--checkpoint-minutes``, checked: a positive count of rounds, a
    non-negative number of minutes (one line naming the option otherwise)."""
    if every is not None and every < 1:
        fail(f"--checkpoint-every: expected a positive number of rounds, got {every}")
    if minutes is not None and not (minutes >= 0 and minutes != float("inf")):
        fail(f"--checkpoint-minutes: expected a non-negative number of minutes (0: by rounds only), got {minutes}")
    return every, minutes


def _check_backend(backend: str) -> None:
    if backend not in ("local", "slurm"):
        fail(f"--backend: expected local or slurm, got '{backend}'")


def _check_sweep_folder(path: Path, option: str) -> None:
    from asrd.experiments.sweeps import store

    check_output_folder(path, option, store.is_sweep_folder, "sweep folder")


def _check_results_folder(path: Path, option: str) -> None:
    from asrd.experiments import reproduce

    check_output_folder(path, option, reproduce.is_results_folder, "results folder")


def _check_figure_file(out: Path, with_stats: bool) -> None:
    """``--out`` of a figure: it and the PNG and PDF written in its place (and, ``with_stats``, the
    statistics table of a histogram figure) can be written as files."""
    from asrd.experiments.results import plots

    stats = plots.stats_files(out.with_suffix("")) if with_stats else ()
    for path in (out, out.with_suffix(".png"), out.with_suffix(".pdf"), *stats):
        check_output_file(path, "--out")


@one_line_errors
def sweep(
    spec_path: Path = typer.Argument(..., help="A spec YAML, e.g. paper/table1.yaml."),
    budget: str = typer.Option("paper", "--budget", "-b", help="Named budget: paper, short, smoke (or the spec's own)."),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Parallel trainer processes (one torch thread each); "
                             "with --backend slurm, the tasks of each job array that run at once."),
    backend: str = typer.Option("local", "--backend", help="local (process pool) or slurm (submitit job arrays)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Sweep folder.", show_default="sweeps/<artefact>"),
    dry_run: bool = typer.Option(False, "--dry-run", help="Print the expanded grid and its cost; run nothing."),
    list_runs: bool = typer.Option(False, "--list-runs", help="With --dry-run: one line per run."),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="Rerun processes recorded as failed."),
    members_per_process: Optional[int] = typer.Option(None, "--members-per-process", min=1,
                                                      help="Override the budget's members per trainer process."),
    max_mem_per_process: Optional[str] = typer.Option(
        None, "--max-mem-per-process", help="e.g. 4G: fewer members per process where one would need more."),
    slurm_param: list[str] = typer.Option([], "--slurm-param",
                                          help="submitit parameter key=value, repeatable (e.g. slurm_partition=cpu)."),
    checkpoint_every: Optional[int] = typer.Option(
        None, "--checkpoint-every", help="Checkpoint every N rounds (resumed processes too); no part of a run's "
        "id, and never changes a result.", show_default="the configuration's, 20"),
    checkpoint_minutes: Optional[float] = typer.Option(
        None, "--checkpoint-minutes", help="Also checkpoint after M minutes of wall time since the last "
        "checkpoint (0: by rounds only); as --checkpoint-every.", show_default="the configuration's, 10"),
    device: Optional[str] = device_option(),
    env_workers: int = env_workers_option(),
    replay_on: Optional[str] = replay_option(),
    act_on: Optional[str] = acting_option(),
) -> None:
    """Expand a spec into runs and train what is not finished yet (resume is the default)."""
    from asrd.experiments.sweeps import grid, memory
    from asrd.experiments.sweeps import sweep as sweeps
    from asrd.experiments.sweeps.budgets import replace
    from asrd.experiments.sweeps.dry_run import dry_run as dry_run_of
    from asrd.experiments.sweeps.spec import load_spec

    _check_backend(backend)
    # with slurm the jobs' machines are not this one: each trainer start checks its device there
    runtime = runtime_of(device, env_workers, replay_on, act_on, here=backend == "local")
    spec = load_spec(spec_path)
    b = spec.budget(budget)
    if members_per_process is not None:
        b = replace(b, members_per_process=members_per_process)
    if max_mem_per_process is not None:
        try:
            b = replace(b, max_mem_per_process=memory.parse_size(max_mem_per_process))
        except ValueError as err:
            fail(f"--max-mem-per-process: {err}")
    plan = grid.expand(spec, b)
    sweep_dir = out or Path("sweeps") / spec.artefact
    _check_sweep_folder(sweep_dir, "--out")
    checkpoints = _checkpoint_cadence(checkpoint_every, checkpoint_minutes)
    if dry_run:
        print_dry_run(plan, sweep_dir, dry_run_of(plan, sweep_dir, list_runs, jobs))
        return
    params = parse_params(slurm_param)
    result = sweeps.run_sweep(plan, sweep_dir, jobs=jobs, backend=backend, retry_failed=retry_failed,
                              console=console, slurm_parameters=params, runtime=runtime, checkpoints=checkpoints)
    if not result.ok:
        raise typer.Exit(1)


@one_line_errors
def reproduce(
    artefact: str = typer.Argument(..., help="table1, table2, figure4 or figure5 (or a spec YAML)."),
    budget: str = typer.Option("paper", "--budget", "-b", help="Named budget: paper, short, smoke or the spec's own."),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Parallel trainer processes."),
    backend: str = typer.Option("local", "--backend", help="local or slurm (slurm submits the missing runs)."),
    sweep_dir: Optional[Path] = typer.Option(None, "--sweep-dir", help="Where missing runs train.", show_default="sweeps/<artefact>"),
    results_dir: Path = typer.Option(Path("results"), "--results-dir", help="Committed results; outputs go to <dir>/<artefact>/<budget>/."),
    yes: bool = typer.Option(False, "--yes", "-y", help="Train the missing runs here without asking."),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="Rerun processes recorded as failed."),
    slurm_param: list[str] = typer.Option([], "--slurm-param", help="submitit parameter key=value, repeatable."),
) -> None:
    """Show which runs of an artefact the committed results hold, train the missing ones if asked, and render."""
    from asrd.experiments.sweeps import committed, cost, grid, store
    from asrd.experiments import reproduce as reproducing
    from asrd.experiments.sweeps import sweep as sweeps
    from asrd.experiments.sweeps.coverage_cost import coverage_cost
    from asrd.validation import suggest

    if artefact not in reproducing.ARTEFACTS and not artefact.endswith((".yaml", ".yml")):
        fail(f"artefact: expected one of {', '.join(reproducing.ARTEFACTS)} or a spec file, got "
             f"'{artefact}'{suggest(artefact, list(reproducing.ARTEFACTS))}")
    _check_backend(backend)
    spec = reproducing.load_artefact(artefact)
    plan = grid.expand(spec, spec.budget(budget))
    local = sweep_dir or Path("sweeps") / spec.artefact
    _check_sweep_folder(local, "--sweep-dir")
    _check_results_folder(reproducing.results_folder(results_dir, spec, budget), "--results-dir")
    if store.procs_dir(local).is_dir():
        sweeps.read_sweep_info(local)  # a garbled sweep.json stops here, before anything is written
    sources = reproducing.result_sources(results_dir, local)
    cov = committed.coverage(plan, sources)
    print_coverage(cov, jobs, coverage_cost(cov, jobs, cost.measured_speeds(results_dir / "benchmarks" / "throughput.md"),
                                            cost.run_speeds(sources)))
    trained_in = local if store.procs_dir(local).is_dir() else None
    result = None
    if cov.missing:
        train = yes or backend == "slurm"
        if not train and sys.stdin.isatty():
            train = typer.confirm(f"train the {len(cov.missing)} missing runs here (-j {jobs})?", default=False)
        if train:
            result = reproducing.train_missing(cov, local, jobs=jobs, backend=backend, retry_failed=retry_failed,
                                               console=console, slurm_parameters=parse_params(slurm_param))
            trained_in = local
        else:
            console.print(f"not training the {len(cov.missing)} missing runs: pass --yes to train them here, "
                          "or --backend slurm to submit them; rendering what exists")
    rendered = reproducing.render_artefact(plan, sources, results_dir, trained_in)
    for f in rendered.files:
        out_console.print(f"wrote {f}")
    if result is not None and not result.ok:
        console.print(f"[yellow]{result.total_runs - result.done_runs} runs unfinished or failed; "
                      "the outputs show the cells with fewer seeds[/]")
        raise typer.Exit(1)


@one_line_errors
def report(
    out: Path = typer.Option(Path("results") / "REPORT.md", "--out", "-o", help="The report file."),
    results_dir: Path = typer.Option(Path("results"), "--results-dir", help="Committed results (results/<artefact>/<budget>/sweep)."),
    claims_file: Optional[Path] = typer.Option(None, "--claims", help="Claims and criteria.", show_default="paper/claims.yaml"),
) -> None:
    """Write REPORT.md: each claim of the paper, ours beside it, and its verdict (no training)."""
    from asrd.experiments.report import build as reports
    from asrd.experiments.reproduce import paper_dir

    check_output_file(out, "--out")
    path = claims_file or paper_dir() / "claims.yaml"
    text = reports.build_report(path, paper_dir(), results_dir, out_dir=out.parent, figures=True)
    out.write_text(text)
    out_console.print(f"wrote {out}")


plot_app = typer.Typer(help="Plots of run and sweep folders.", no_args_is_help=True)


@plot_app.command("curves")
@one_line_errors
def plot_curves(
    paths: Optional[list[Path]] = typer.Argument(None, help="Run folders and/or sweep folders.", show_default="Figure 4 from the committed results"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output file; a .pdf is written next to it.", show_default="curves.png, or beside the committed runs"),
    title: str = typer.Option("Success rate vs env steps", "--title"),
    budget_text: str = typer.Option("", "--budget-text", help="Budget line for the title.", show_default="from the runs"),
    x: str = typer.Option("env_steps", "--x", help="x axis: env_steps | wall_time_s."),
    panels: Optional[str] = typer.Option(None, "--panels", help="Axes that split the panels, comma separated, "
                                         "or 'none' for one panel.", show_default="env and algo where they vary"),
) -> None:
    """Eval success vs env steps, mean and 95% bootstrap band over seeds, one line per variant; Figure 4
    rendered from the committed runs carries the paper's final success of each reported cell, dashed."""
    from asrd.experiments.results import plots

    if x not in plots.X_AXES:
        fail(f"--x: expected one of {', '.join(plots.X_AXES)}, got '{x}'")
    panel_axes = None if panels is None else [] if panels == "none" else panels.split(",")
    if panel_axes and any(a not in plots.AXES for a in panel_axes):
        fail(f"--panels: expected 'none' or axes among {', '.join(plots.AXES)}, got '{panels}'")
    found = _runs_to_plot(paths, out, "figure4", "curves.png")
    if found is None:
        return
    refs, out = found
    if not any(r.metrics() for r in refs):
        fail(f"{paths[0]}: metrics.csv: expected at least one evaluation row to plot, got none (no member "
             "has reached its first evaluation)")
    text = budget_text or plots.budget_text(refs)
    for f in plots.plot_curves(refs, out.with_suffix(""), title, text, panels=panel_axes, x=x):
        out_console.print(f"wrote {f}")


@plot_app.command("histograms")
@one_line_errors
def plot_histograms(
    paths: Optional[list[Path]] = typer.Argument(None, help="Run folders and/or sweep folders.", show_default="Figure 5 from the committed results"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output file; a .pdf and the statistics table <name>_stats.md/.csv are written next to it.", show_default="histograms.png, or beside the committed runs"),
    compare: str = typer.Option("quantile", "--compare", help="Member axis to overlay (baseline vs ASRD)."),
    phases: int = typer.Option(3, "--phases", min=1, help="Equal training phases (by env steps)."),
    title: str = typer.Option("Distance to the subgoal at the end of HL actions", "--title"),
    budget_text: str = typer.Option("", "--budget-text"),
) -> None:
    """Normalised histograms of subgoal distance per training phase, baseline vs ASRD, and their mean,
    std and 90th percentile per phase (also in <out>_stats.md and .csv)."""
    from asrd.experiments.results import plots
    from asrd.experiments.sweeps.budgets import MEMBER_AXES

    if compare not in MEMBER_AXES:
        fail(f"--compare: expected one of {', '.join(MEMBER_AXES)}, got '{compare}'")
    found = _runs_to_plot(paths, out, "figure5", "histograms.png", with_stats=True)
    if found is None:
        return
    refs, out = found
    text = budget_text or plots.budget_text(refs)
    for f in plots.plot_histograms(refs, out.with_suffix(""), title, text, compare=compare, phases=phases):
        out_console.print(f"wrote {f}")


@plot_app.command("learner")
@one_line_errors
def plot_learner(
    paths: list[Path] = typer.Argument(..., help="Run folders and/or sweep folders."),
    where: list[str] = typer.Option([], "--where", help="Only the members with AXIS in the values, e.g. "
                                    "--where quantile=0.1,none --where goal_tolerance_scale=0.1 (repeatable)."),
    out: Path = typer.Option(Path("learner.png"), "--out", "-o", help="Output file; a .pdf is written next to it."),
    title: str = typer.Option("Learner diagnostics", "--title"),
    budget_text: str = typer.Option("", "--budget-text", help="Budget line for the title.", show_default="from the runs"),
) -> None:
    """Per level, each member's α, mean Q(s, a), RMS TD error and −log π(ã|s) between evaluations
    (learner.csv), beside its eval success: where a run collapses, and what its learner did then."""
    from asrd.config import ALGOS
    from asrd.experiments.studies import ablate
    from asrd.experiments.results import aggregate, plots

    _check_figure_file(out, False)
    refs = aggregate.discover(paths)
    for axis, values in (parse_where(w) for w in where):
        refs = [r for r in refs if ablate.cell_of(r)[axis] in values]
    refs = [r for r in refs if r.algo in ALGOS]  # a flat baseline has no learner.csv
    if not refs:
        fail(f"{paths[0]}: runs: expected at least one asrd run" + (" matching --where" if where else "") + ", got none")
    if not any(r.learner() for r in refs):
        fail(f"{paths[0]}: learner.csv: expected learner records, got none (the runs were trained before asrd wrote them)")
    for f in plots.plot_learner(refs, out.with_suffix(""), title, budget_text or plots.budget_text(refs)):
        out_console.print(f"wrote {f}")


@plot_app.command("table")
@one_line_errors
def plot_table(
    sweep_dir: Optional[Path] = typer.Argument(None, help="A sweep folder (with spec.yaml).", show_default="Table 1 from the committed results"),
    budget: Optional[str] = typer.Option(None, "--budget", "-b", help="The budget to render.",
                                          show_default="the last budget swept there"),
    out: Optional[Path] = typer.Option(None, "--out", help="Output folder.", show_default="SWEEP_DIR/results/<budget>"),
) -> None:
    """Aggregate a sweep folder into the artefact's tables and figures (no training)."""
    from asrd.experiments.sweeps import grid
    from asrd.experiments import reproduce as reproducing
    from asrd.experiments.sweeps import sweep as sweeps
    from asrd.experiments.sweeps.spec import load_spec

    if sweep_dir is None:
        _render_committed("table1", out, budget)
        return
    spec_file = sweep_dir / "spec.yaml"
    if not spec_file.exists():
        fail(f"{sweep_dir}: spec.yaml: expected a sweep folder written by 'asrd sweep', got no spec.yaml")
    spec = load_spec(spec_file)
    name = budget or sweeps.last_budget(sweep_dir) or "paper"
    plan = grid.expand(spec, spec.budget(name))
    out_dir = out or sweep_dir / "results" / name
    _check_results_folder(out_dir, "--out")
    rendered = reproducing.render(plan, sweep_dir, out_dir)
    for f in rendered.files:
        out_console.print(f"wrote {f}")


def _runs_to_plot(paths: Optional[list[Path]], out: Optional[Path], artefact: str, default_file: str,
                  with_stats: bool = False) -> tuple[list[aggregate.MemberRef], Path] | None:
    """The runs under ``paths`` and the output file; with no paths, ``artefact`` is rendered from
    the committed runs instead and None is returned."""
    from asrd.experiments.results import aggregate

    if not paths:
        _render_committed(artefact, out)
        return None
    out = out or Path(default_file)
    _check_figure_file(out, with_stats)
    refs = aggregate.discover(paths)
    if not refs:
        fail(f"{paths[0]}: runs: expected at least one run, got none")
    return refs, out


def _render_committed(artefact: str, out: Optional[Path], budget: Optional[str] = None,
                      results_dir: Path = Path("results")) -> None:
    """Render an artefact from the committed runs: the given budget, else the most complete one."""
    from asrd.experiments.sweeps import committed, grid
    from asrd.experiments import reproduce as reproducing

    spec = reproducing.load_artefact(artefact)
    sources = committed.committed_sweeps(results_dir)
    name = budget or committed.most_complete_budget(spec, sources)
    if name is None:
        fail(f"{results_dir}: runs: expected committed {artefact} runs under {results_dir}/*/*/sweep, got none")
    plan = grid.expand(spec, spec.budget(name))
    rendered = reproducing.render(plan, sources, out or results_dir / artefact / name)
    for f in rendered.files:
        out_console.print(f"wrote {f}")


def register(app: typer.Typer) -> None:
    """Add ``sweep``, ``reproduce``, ``report`` and the ``plot`` sub-app to the ``asrd`` app."""
    app.command("sweep")(sweep)
    app.command("reproduce")(reproduce)
    app.command("report")(report)
    app.add_typer(plot_app, name="plot")
