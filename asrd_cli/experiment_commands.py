"""``asrd sweep``, ``asrd reproduce`` and ``asrd plot curves|histograms|table``.

Thin: parse, validate, call ``asrd.experiments``. A bad spec, budget, path or sweep folder prints
one line ``error: <file>: <field>: expected ..., got ...`` and exits with code 2
(``asrd_cli.errors``).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Optional

import typer
import yaml
from rich.console import Console
from rich.table import Table

from asrd.experiments import aggregate, committed, cost, grid, memory, plots, reproduce as reproduce_mod, store, sweep as sweep_mod
from asrd import runs
from asrd.config import ALGOS
from asrd.experiments.budgets import MEMBER_AXES, replace
from asrd.experiments.spec import cell_key, load_spec
from asrd.validation import suggest
from asrd_cli.errors import check_output_file, check_output_folder, fail, one_line_errors
from asrd_cli.runtime_options import acting_option, device_option, env_workers_option, replay_option, runtime_of

console = Console(stderr=True, width=None if sys.stderr.isatty() else 160)
out_console = Console(width=None if sys.stdout.isatty() else 160)


def _parse_params(items: list[str]) -> dict[str, Any]:
    out = {}
    for item in items:
        if "=" not in item:
            fail(f"--slurm-param: expected key=value, got '{item}'")
        k, v = item.split("=", 1)
        out[k.strip()] = yaml.safe_load(v)
    return out


def _fmt_steps(n: int) -> str:
    for unit, size in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if n >= size:
            return f"{n / size:.3g}{unit}"
    return str(n)


def process_progress(run_dir: Path, steps: int, members: int) -> tuple[str, str, str, str]:
    """An unfinished process's env steps per member (least to most), the share of the budget its
    slowest member has trained, its wall time, and the wall time its slowest member still needs at
    its pace so far, from its ``metrics.csv``."""
    if not (run_dir / "config.yaml").exists():
        return "not started", "0 %", "—", "—"
    try:
        rows = runs.read_metrics(run_dir)
    except runs.RunFolderError as err:
        return f"unreadable: {err}", "", "", ""
    last: dict[int, dict[str, float]] = {}
    for row in rows:
        last[row["member"]] = row
    if not last:
        return "no evaluation yet", "0 %", "—", "—"
    trained = [int(last[m]["env_steps"]) if m in last else 0 for m in range(max(members, len(last)))]
    share = f"{100 * min(trained) / steps:.0f} %" if steps else "?"
    wall = max(r["wall_time_s"] for r in last.values())
    left = f"{(steps - min(trained)) * wall / min(trained) / 3600:.1f} h" if min(trained) > 0 and wall > 0 else "—"
    return f"{_fmt_steps(min(trained))}–{_fmt_steps(max(trained))}", share, f"{wall / 3600:.1f} h", left


def print_dry_run(plan: grid.Plan, sweep_dir: Path, list_runs: bool) -> None:
    spec = plan.spec
    state = sweep_mod.assess(plan, sweep_dir)
    out_console.print(f"[bold]{spec.artefact}[/] ({spec.path}): {plan.budget.describe()}")
    out_console.print(f"seeds {list(plan.seeds())}; {len(plan.runs)} runs in {len(plan.processes)} processes; "
                      f"{plan.agent_env_steps:,} agent-env-steps")
    out_console.print(f"in {sweep_dir}: {len(state.done)} runs done, {len(state.failed)} failed, "
                      f"{state.runs_in(state.to_run)} runs in {len(state.to_run)} unfinished processes to resume, "
                      f"{sum(len(p.runs) for p in state.new)} runs in {len(state.new)} new processes")
    peaks = [memory.of_process(p.env, p.algo, p.overrides, len(p.runs)).peak_bytes for p in plan.processes]
    if peaks:
        out_console.print(f"expected peak memory per process: up to {memory.format_size(max(peaks))} "
                          "(--backend slurm asks this much for each job, rounded up to 256 MB)")
    t = Table(title="processes (one trainer call each)")
    for col in ("process", "env", "algo", "members", "steps", "peak memory", "member axes (values)"):
        t.add_column(col)
    for p, peak in zip(plan.processes, peaks):
        axes = []
        for axis in ("seed",) + MEMBER_AXES:
            vals = sorted({repr(r.member[axis]) for r in p.runs})
            if len(vals) > 1 or axis != "seed":
                axes.append(f"{axis}={','.join(vals)}")
        t.add_row(p.process_id, p.env, p.algo, str(len(p.runs)), _fmt_steps(p.steps), memory.format_size(peak),
                  " ".join(axes))
    out_console.print(t)
    if state.to_run:
        pt = Table(title="unfinished processes: training so far (from their metrics.csv, written at each checkpoint)")
        for col in ("process", "members", "env steps per member", "of the budget", "wall time",
                    "left at its pace so far"):
            pt.add_column(col)
        for rec in state.to_run:
            n = len(rec.run_ids)
            pt.add_row(rec.process_id, str(n), *process_progress(rec.path, int(rec.manifest["steps"]), n))
        out_console.print(pt)
    if list_runs:
        rt = Table(title="runs")
        for col in ("run id", "env", "algo", "seed") + MEMBER_AXES + ("steps",):
            rt.add_column(col)
        for r in plan.runs:
            values = [f"{v:g}" if isinstance(v, float) else str(v) for v in (r.member[a] for a in MEMBER_AXES)]
            rt.add_row(r.run_id, r.env, r.algo, str(r.seed), *values, _fmt_steps(r.steps))
        out_console.print(rt)
    bt = Table(title="cost per budget")
    for col in ("budget", "runs", "processes", "agent-env-steps", "what it changes"):
        bt.add_column(col)
    for name in spec.budget_names:
        b = spec.budget(name)
        p = grid.expand(spec, b)
        bt.add_row(name, str(len(p.runs)), str(len(p.processes)), f"{p.agent_env_steps:,}", b.describe())
    out_console.print(bt)


def _hours(h: float | None) -> str:
    return "unknown" if h is None else f"{h:.1f} h" if h >= 0.1 else f"{h * 60:.0f} min"


def print_coverage(cov: committed.Coverage, jobs: int, benchmark: cost.Speeds, measured: cost.Speeds) -> None:
    """Which runs of a plan the results hold, per env and algorithm, and what the missing ones cost.

    Costs use ``measured`` (whole committed runs) where an env and algorithm have it, else the benchmark
    scaled by the ratio of whole-run to benchmark speed where both are known (``cost.combined``).
    """
    speeds = cost.combined(benchmark, measured)
    factor = cost.calibration(benchmark, measured)
    scaled = "benchmark" if factor is None else f"benchmark × {factor:.2f}"
    plan = cov.plan
    out_console.print(f"[bold]{plan.spec.artefact}[/]: {plan.budget.describe()}")
    done_ids = {r.run_id for r in cov.done}
    stopped_ids = {r.run_id for r in cov.stopped}
    t = Table(title="runs the results hold, and what the missing ones cost")
    for col in ("env", "algo", "cells complete", "runs done", "of them stopped", "missing agent-env-steps",
                f"time here (-j {jobs})", "time on a cluster", "speed from"):
        t.add_column(col)
    by_pair: dict[tuple[str, str], list[grid.Run]] = {}
    for r in plan.runs:
        by_pair.setdefault((r.env, r.algo), []).append(r)
    for (env, algo), pair_runs in by_pair.items():
        cells: dict[tuple, list[bool]] = {}
        for r in pair_runs:
            cells.setdefault(cell_key(plan.spec, r.cell), []).append(r.run_id in done_ids and r.run_id not in stopped_ids)
        missing = [r for r in pair_runs if r.run_id not in done_ids]
        here, cluster = cost.estimate(grid.group(missing, plan.budget), jobs, speeds)
        t.add_row(env, algo, f"{sum(all(v) for v in cells.values())}/{len(cells)}",
                  f"{len(pair_runs) - len(missing)}/{len(pair_runs)}",
                  str(sum(r.run_id in stopped_ids for r in pair_runs)), f"{sum(r.steps for r in missing):,}",
                  _hours(here), _hours(cluster),
                  "committed runs" if (env, algo) in measured else scaled if (env, algo) in benchmark else "—")
    out_console.print(t)
    here, cluster = cost.estimate(cov.missing_processes, jobs, speeds)
    if cov.stopped:
        out_console.print(f"{len(cov.stopped)} finished run(s) stopped before their budget (see each summary.json's "
                          "member_status): their cells are not complete until they are trained again "
                          "(paper/campaign.sh trains their processes again)")
    out_console.print(f"{len(cov.done)} of {len(plan.runs)} runs done; {len(cov.missing)} missing "
                      f"({cov.missing_agent_env_steps:,} agent-env-steps): about {_hours(here)} here on {jobs} "
                      f"core(s), {_hours(cluster)} on a cluster with one core per process "
                      "(from the CPU time of committed runs of the same env and algorithm, else from "
                      "results/benchmarks/throughput.md"
                      + ("" if factor is None else f", times {factor:.2f}: the median ratio of whole-run speed to "
                         "benchmark speed where both are measured") + ")")


def _check_backend(backend: str) -> None:
    if backend not in ("local", "slurm"):
        fail(f"--backend: expected local or slurm, got '{backend}'")


def _check_sweep_folder(path: Path, option: str) -> None:
    check_output_folder(path, option, store.is_sweep_folder, "sweep folder")


def _check_results_folder(path: Path, option: str) -> None:
    check_output_folder(path, option, reproduce_mod.is_results_folder, "results folder")


def _check_figure_file(out: Path, with_stats: bool) -> None:
    """``--out`` of a figure: it and the PNG and PDF written in its place (and, ``with_stats``, the
    statistics table of a histogram figure) can be written as files."""
    stats = plots.stats_files(out.with_suffix("")) if with_stats else ()
    for path in (out, out.with_suffix(".png"), out.with_suffix(".pdf"), *stats):
        check_output_file(path, "--out")


def register(app: typer.Typer) -> None:
    """Add ``sweep``, ``reproduce`` and the ``plot`` sub-app to the ``asrd`` app."""

    @app.command("sweep")
    @one_line_errors
    def sweep_cmd(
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
        device: Optional[str] = device_option(),
        env_workers: int = env_workers_option(),
        replay_on: Optional[str] = replay_option(),
        act_on: Optional[str] = acting_option(),
    ) -> None:
        """Expand a spec into runs and train what is not finished yet (resume is the default)."""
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
        if dry_run:
            print_dry_run(plan, sweep_dir, list_runs)
            return
        params = _parse_params(slurm_param)
        result = sweep_mod.run_sweep(plan, sweep_dir, jobs=jobs, backend=backend, retry_failed=retry_failed,
                                     console=console, slurm_parameters=params, runtime=runtime)
        if not result.ok:
            raise typer.Exit(1)

    @app.command("reproduce")
    @one_line_errors
    def reproduce_cmd(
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
        if artefact not in reproduce_mod.ARTEFACTS and not artefact.endswith((".yaml", ".yml")):
            fail(f"artefact: expected one of {', '.join(reproduce_mod.ARTEFACTS)} or a spec file, got "
                 f"'{artefact}'{suggest(artefact, list(reproduce_mod.ARTEFACTS))}")
        _check_backend(backend)
        spec = reproduce_mod.load_artefact(artefact)
        plan = grid.expand(spec, spec.budget(budget))
        local = sweep_dir or Path("sweeps") / spec.artefact
        _check_sweep_folder(local, "--sweep-dir")
        _check_results_folder(reproduce_mod.results_folder(results_dir, spec, budget), "--results-dir")
        if store.procs_dir(local).is_dir():
            sweep_mod.read_sweep_info(local)  # a garbled sweep.json stops here, before anything is written
        sources = reproduce_mod.result_sources(results_dir, local)
        cov = committed.coverage(plan, sources)
        print_coverage(cov, jobs, cost.measured_speeds(results_dir / "benchmarks" / "throughput.md"),
                       cost.run_speeds(sources))
        trained_in = local if store.procs_dir(local).is_dir() else None
        result = None
        if cov.missing:
            train = yes or backend == "slurm"
            if not train and sys.stdin.isatty():
                train = typer.confirm(f"train the {len(cov.missing)} missing runs here (-j {jobs})?", default=False)
            if train:
                result = reproduce_mod.train_missing(cov, local, jobs=jobs, backend=backend, retry_failed=retry_failed,
                                                     console=console, slurm_parameters=_parse_params(slurm_param))
                trained_in = local
            else:
                console.print(f"not training the {len(cov.missing)} missing runs: pass --yes to train them here, "
                              "or --backend slurm to submit them; rendering what exists")
        rendered = reproduce_mod.render_artefact(plan, sources, results_dir, trained_in)
        for f in rendered.files:
            out_console.print(f"wrote {f}")
        if result is not None and not result.ok:
            console.print(f"[yellow]{result.total_runs - result.done_runs} runs unfinished or failed; "
                          "the outputs show the cells with fewer seeds[/]")
            raise typer.Exit(1)

    @app.command("report")
    @one_line_errors
    def report_cmd(
        out: Path = typer.Option(Path("results") / "REPORT.md", "--out", "-o", help="The report file."),
        results_dir: Path = typer.Option(Path("results"), "--results-dir", help="Committed results (results/<artefact>/<budget>/sweep)."),
        claims_file: Optional[Path] = typer.Option(None, "--claims", help="Claims and criteria.", show_default="paper/claims.yaml"),
    ) -> None:
        """Write REPORT.md: each claim of the paper, ours beside it, and its verdict (no training)."""
        from asrd.experiments import report

        check_output_file(out, "--out")
        path = claims_file or reproduce_mod.paper_dir() / "claims.yaml"
        text = report.build_report(path, reproduce_mod.paper_dir(), results_dir, out_dir=out.parent, figures=True)
        out.write_text(text)
        out_console.print(f"wrote {out}")

    plot_app = typer.Typer(help="Plots of run and sweep folders.", no_args_is_help=True)
    app.add_typer(plot_app, name="plot")

    @plot_app.command("curves")
    @one_line_errors
    def plot_curves_cmd(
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
        text = budget_text or _budget_text_of(refs)
        for f in plots.plot_curves(refs, out.with_suffix(""), title, text, panels=panel_axes, x=x):
            out_console.print(f"wrote {f}")

    @plot_app.command("histograms")
    @one_line_errors
    def plot_histograms_cmd(
        paths: Optional[list[Path]] = typer.Argument(None, help="Run folders and/or sweep folders.", show_default="Figure 5 from the committed results"),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output file; a .pdf and the statistics table <name>_stats.md/.csv are written next to it.", show_default="histograms.png, or beside the committed runs"),
        compare: str = typer.Option("quantile", "--compare", help="Member axis to overlay (baseline vs ASRD)."),
        phases: int = typer.Option(3, "--phases", min=1, help="Equal training phases (by env steps)."),
        title: str = typer.Option("Distance to the subgoal at the end of HL actions", "--title"),
        budget_text: str = typer.Option("", "--budget-text"),
    ) -> None:
        """Normalised histograms of subgoal distance per training phase, baseline vs ASRD, and their mean,
        std and 90th percentile per phase (also in <out>_stats.md and .csv)."""
        if compare not in MEMBER_AXES:
            fail(f"--compare: expected one of {', '.join(MEMBER_AXES)}, got '{compare}'")
        found = _runs_to_plot(paths, out, "figure5", "histograms.png", with_stats=True)
        if found is None:
            return
        refs, out = found
        text = budget_text or _budget_text_of(refs)
        for f in plots.plot_histograms(refs, out.with_suffix(""), title, text, compare=compare, phases=phases):
            out_console.print(f"wrote {f}")

    @plot_app.command("learner")
    @one_line_errors
    def plot_learner_cmd(
        paths: list[Path] = typer.Argument(..., help="Run folders and/or sweep folders."),
        where: list[str] = typer.Option([], "--where", help="Only the members with AXIS in the values, e.g. "
                                        "--where quantile=0.1,none --where goal_tolerance_scale=0.1 (repeatable)."),
        out: Path = typer.Option(Path("learner.png"), "--out", "-o", help="Output file; a .pdf is written next to it."),
        title: str = typer.Option("Learner diagnostics", "--title"),
        budget_text: str = typer.Option("", "--budget-text", help="Budget line for the title.", show_default="from the runs"),
    ) -> None:
        """Per level, each member's α, mean Q(s, a), RMS TD error and −log π(ã|s) between evaluations
        (learner.csv), beside its eval success: where a run collapses, and what its learner did then."""
        from asrd.experiments import ablate
        from asrd_cli.study_commands import parse_where

        _check_figure_file(out, False)
        refs = aggregate.discover(paths)
        for axis, values in (parse_where(w) for w in where):
            refs = [r for r in refs if ablate.cell_of(r)[axis] in values]
        refs = [r for r in refs if r.algo in ALGOS]  # a flat baseline has no learner.csv
        if not refs:
            fail(f"{paths[0]}: runs: expected at least one asrd run" + (" matching --where" if where else "") + ", got none")
        if not any(r.learner() for r in refs):
            fail(f"{paths[0]}: learner.csv: expected learner records, got none (the runs were trained before asrd wrote them)")
        for f in plots.plot_learner(refs, out.with_suffix(""), title, budget_text or _budget_text_of(refs)):
            out_console.print(f"wrote {f}")

    @plot_app.command("table")
    @one_line_errors
    def plot_table_cmd(
        sweep_dir: Optional[Path] = typer.Argument(None, help="A sweep folder (with spec.yaml).", show_default="Table 1 from the committed results"),
        budget: Optional[str] = typer.Option(None, "--budget", "-b", help="The budget to render.",
                                              show_default="the last budget swept there"),
        out: Optional[Path] = typer.Option(None, "--out", help="Output folder.", show_default="SWEEP_DIR/results/<budget>"),
    ) -> None:
        """Aggregate a sweep folder into the artefact's tables and figures (no training)."""
        if sweep_dir is None:
            _render_committed("table1", out, budget)
            return
        spec_file = sweep_dir / "spec.yaml"
        if not spec_file.exists():
            fail(f"{sweep_dir}: spec.yaml: expected a sweep folder written by 'asrd sweep', got no spec.yaml")
        spec = load_spec(spec_file)
        name = budget or sweep_mod.last_budget(sweep_dir) or "paper"
        plan = grid.expand(spec, spec.budget(name))
        out_dir = out or sweep_dir / "results" / name
        _check_results_folder(out_dir, "--out")
        rendered = reproduce_mod.render(plan, sweep_dir, out_dir)
        for f in rendered.files:
            out_console.print(f"wrote {f}")


def _runs_to_plot(paths: Optional[list[Path]], out: Optional[Path], artefact: str, default_file: str,
                  with_stats: bool = False) -> tuple[list[aggregate.MemberRef], Path] | None:
    """The runs under ``paths`` and the output file; with no paths, ``artefact`` is rendered from
    the committed runs instead and None is returned."""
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
    spec = reproduce_mod.load_artefact(artefact)
    sources = committed.committed_sweeps(results_dir)
    name = budget or committed.most_complete_budget(spec, sources)
    if name is None:
        fail(f"{results_dir}: runs: expected committed {artefact} runs under {results_dir}/*/*/sweep, got none")
    plan = grid.expand(spec, spec.budget(name))
    rendered = reproduce_mod.render(plan, sources, out or results_dir / artefact / name)
    for f in rendered.files:
        out_console.print(f"wrote {f}")


def _budget_text_of(refs: list[aggregate.MemberRef]) -> str:
    """Budget names from the sweep manifests of the runs, else their step counts."""
    names = set()
    for r in refs:
        if (r.run_dir / store.MANIFEST).exists():
            names.add(store.read_manifest(r.run_dir).get("budget"))
    steps = sorted({r.steps for r in refs})
    step_text = f"{_fmt_steps(steps[0])}" if len(steps) == 1 else f"{_fmt_steps(steps[0])}-{_fmt_steps(steps[-1])}"
    known = sorted(n for n in names if n)
    prefix = f"budget {', '.join(known)}" if known else "budget n/a (plain run folders)"
    return f"{prefix}; {step_text} env steps per run"
