"""``asrd sweep``, ``asrd reproduce`` and ``asrd plot curves|histograms|table``.

Thin: parse, validate, call ``asrd.experiments``. A bad spec, budget or path prints one line
``error: <file>: <field>: expected ..., got ...`` and exits with code 2.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Callable, Optional, TypeVar

import typer
import yaml
from rich.console import Console
from rich.table import Table

from asrd import config as asrd_config
from asrd.experiments import aggregate, grid, plots, reproduce as reproduce_mod, sweep as sweep_mod
from asrd.experiments.spec import SpecError, load_spec
from asrd_cli.errors import fail

T = TypeVar("T")
console = Console(stderr=True, width=None if sys.stderr.isatty() else 160)
out_console = Console(width=None if sys.stdout.isatty() else 160)


def _guard(fn: Callable[[], T]) -> T:
    """Run ``fn``; user errors become one-line messages and exit code 2."""
    try:
        return fn()
    except SpecError as err:
        fail(str(err))
    except asrd_config.ConfigError as err:
        fail(str(err))
    except FileNotFoundError as err:
        fail(str(err))
    raise AssertionError("unreachable")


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


def print_dry_run(plan: grid.Plan, sweep_dir: Path, list_runs: bool) -> None:
    spec = plan.spec
    state = sweep_mod.assess(plan, sweep_dir)
    out_console.print(f"[bold]{spec.artefact}[/] ({spec.path}): {plan.budget.describe()}")
    out_console.print(f"seeds {list(plan.seeds())}; {len(plan.runs)} runs in {len(plan.processes)} processes; "
                      f"{plan.agent_env_steps:,} agent-env-steps")
    out_console.print(f"in {sweep_dir}: {len(state.done)} runs done, {len(state.failed)} failed, "
                      f"{state.runs_in(state.to_run)} runs in {len(state.to_run)} unfinished processes to resume, "
                      f"{sum(len(p.runs) for p in state.new)} runs in {len(state.new)} new processes")
    t = Table(title="processes (one trainer call each)")
    for col in ("process", "env", "algo", "members", "steps", "member axes (values)"):
        t.add_column(col)
    for p in plan.processes:
        axes = []
        for axis in ("seed", "quantile", "srd_multiplier", "window", "goal_tolerance_scale"):
            vals = sorted({repr(r.member[axis]) for r in p.runs})
            if len(vals) > 1 or axis != "seed":
                axes.append(f"{axis}={','.join(vals)}")
        t.add_row(p.process_id, p.env, p.algo, str(len(p.runs)), _fmt_steps(p.steps), " ".join(axes))
    out_console.print(t)
    if list_runs:
        rt = Table(title="runs")
        for col in ("run id", "env", "algo", "seed", "quantile", "srd_multiplier", "window", "goal_tol_scale", "steps"):
            rt.add_column(col)
        for r in plan.runs:
            m = r.member
            rt.add_row(r.run_id, r.env, r.algo, str(r.seed), str(m["quantile"]), f"{m['srd_multiplier']:g}",
                       str(m["window"]), f"{m['goal_tolerance_scale']:g}", _fmt_steps(r.steps))
        out_console.print(rt)
    bt = Table(title="cost per budget")
    for col in ("budget", "runs", "processes", "agent-env-steps", "what it changes"):
        bt.add_column(col)
    for name in spec.budget_names:
        b = spec.budget(name)
        p = grid.expand(spec, b)
        bt.add_row(name, str(len(p.runs)), str(len(p.processes)), f"{p.agent_env_steps:,}", b.describe())
    out_console.print(bt)


def _check_backend(backend: str) -> None:
    if backend not in ("local", "slurm"):
        fail(f"--backend: expected local or slurm, got '{backend}'")


def register(app: typer.Typer) -> None:
    """Add ``sweep``, ``reproduce`` and the ``plot`` sub-app to the ``asrd`` app."""

    @app.command("sweep")
    def sweep_cmd(
        spec_path: Path = typer.Argument(..., help="A spec YAML, e.g. paper/table1.yaml."),
        budget: str = typer.Option("paper", "--budget", "-b", help="Named budget: paper, short, smoke (or the spec's own)."),
        jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Parallel trainer processes (one torch thread each)."),
        backend: str = typer.Option("local", "--backend", help="local (process pool) or slurm (submitit job arrays)."),
        out: Optional[Path] = typer.Option(None, "--out", help="Sweep folder [default: sweeps/<artefact>]."),
        dry_run: bool = typer.Option(False, "--dry-run", help="Print the expanded grid and its cost; run nothing."),
        list_runs: bool = typer.Option(False, "--list-runs", help="With --dry-run: one line per run."),
        retry_failed: bool = typer.Option(False, "--retry-failed", help="Rerun processes recorded as failed."),
        members_per_process: Optional[int] = typer.Option(None, "--members-per-process", min=1,
                                                          help="Override the budget's members per trainer process."),
        slurm_cluster: str = typer.Option("slurm", "--slurm-cluster", help="submitit cluster: slurm, or local (for tests)."),
        slurm_param: list[str] = typer.Option([], "--slurm-param", help="submitit parameter key=value, repeatable."),
    ) -> None:
        """Expand a spec into runs and train what is not finished yet (resume is the default)."""
        _check_backend(backend)
        spec = _guard(lambda: load_spec(spec_path))
        b = _guard(lambda: spec.budget(budget))
        if members_per_process is not None:
            from asrd.experiments.budgets import replace

            b = replace(b, members_per_process=members_per_process)
        plan = _guard(lambda: grid.expand(spec, b))
        sweep_dir = out or Path("sweeps") / spec.artefact
        if dry_run:
            print_dry_run(plan, sweep_dir, list_runs)
            return
        result = sweep_mod.run_sweep(plan, sweep_dir, jobs=jobs, backend=backend, retry_failed=retry_failed,
                                     console=console, slurm_cluster=slurm_cluster,
                                     slurm_parameters=_parse_params(slurm_param))
        if not result.ok:
            raise typer.Exit(1)

    @app.command("reproduce")
    def reproduce_cmd(
        artefact: str = typer.Argument(..., help="table1, table2, figure4 or figure5 (or a spec YAML)."),
        budget: str = typer.Option("paper", "--budget", "-b", help="Named budget: paper, short, smoke."),
        jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Parallel trainer processes."),
        backend: str = typer.Option("local", "--backend", help="local or slurm."),
        sweep_dir: Optional[Path] = typer.Option(None, "--sweep-dir", help="[default: sweeps/<artefact>]"),
        results_dir: Path = typer.Option(Path("results"), "--results-dir", help="Outputs go to <dir>/<artefact>/<budget>/."),
        retry_failed: bool = typer.Option(False, "--retry-failed", help="Rerun processes recorded as failed."),
    ) -> None:
        """Run (or finish) the sweep of one paper artefact, then aggregate and render it."""
        if artefact not in reproduce_mod.ARTEFACTS and not artefact.endswith((".yaml", ".yml")):
            fail(f"artefact: expected one of {', '.join(reproduce_mod.ARTEFACTS)} or a spec file, got '{artefact}'")
        _check_backend(backend)
        result, rendered = _guard(lambda: reproduce_mod.reproduce(
            artefact, budget, jobs=jobs, sweep_dir=sweep_dir, results_dir=results_dir, backend=backend,
            retry_failed=retry_failed, console=console))
        for f in rendered.files:
            out_console.print(f"wrote {f}")
        if not result.ok:
            console.print(f"[yellow]{result.total_runs - result.done_runs} runs unfinished or failed; "
                          "the outputs show the cells with fewer seeds[/]")
            raise typer.Exit(1)

    plot_app = typer.Typer(help="Plots of run and sweep folders.", no_args_is_help=True)
    app.add_typer(plot_app, name="plot")

    @plot_app.command("curves")
    def plot_curves_cmd(
        paths: list[Path] = typer.Argument(..., help="Run folders and/or sweep folders."),
        out: Path = typer.Option(Path("curves.png"), "--out", "-o", help="Output file; a .pdf is written next to it."),
        title: str = typer.Option("Success rate vs env steps", "--title"),
        budget_text: str = typer.Option("", "--budget-text", help="Budget line for the title [default: from the runs]."),
        x: str = typer.Option("env_steps", "--x", help="x axis: env_steps | wall_time_s."),
        panels: Optional[str] = typer.Option(None, "--panels", help="Axes that split the panels, comma separated, "
                                             "or 'none' for one panel [default: env and algo where they vary]."),
    ) -> None:
        """Eval success vs env steps, mean and 95% bootstrap band over seeds, one line per variant."""
        if x not in plots.X_AXES:
            fail(f"--x: expected one of {', '.join(plots.X_AXES)}, got '{x}'")
        panel_axes = None if panels is None else [] if panels == "none" else panels.split(",")
        if panel_axes and any(a not in plots.AXES for a in panel_axes):
            fail(f"--panels: expected 'none' or axes among {', '.join(plots.AXES)}, got '{panels}'")
        refs = _guard(lambda: aggregate.discover(paths))
        if not refs:
            fail(f"{paths[0]}: runs: expected at least one run, got none")
        text = budget_text or _budget_text_of(refs)
        for f in plots.plot_curves(refs, out.with_suffix(""), title, text, panels=panel_axes, x=x):
            out_console.print(f"wrote {f}")

    @plot_app.command("histograms")
    def plot_histograms_cmd(
        paths: list[Path] = typer.Argument(..., help="Run folders and/or sweep folders."),
        out: Path = typer.Option(Path("histograms.png"), "--out", "-o", help="Output file; a .pdf is written next to it."),
        compare: str = typer.Option("quantile", "--compare", help="Member axis to overlay (baseline vs ASRD)."),
        phases: int = typer.Option(3, "--phases", min=1, help="Equal training phases (by env steps)."),
        title: str = typer.Option("Distance to the subgoal at the end of HL actions", "--title"),
        budget_text: str = typer.Option("", "--budget-text"),
    ) -> None:
        """Normalised histograms of subgoal distance per training phase, baseline vs ASRD."""
        refs = _guard(lambda: aggregate.discover(paths))
        if not refs:
            fail(f"{paths[0]}: runs: expected at least one run, got none")
        text = budget_text or _budget_text_of(refs)
        for f in plots.plot_histograms(refs, out.with_suffix(""), title, text, compare=compare, phases=phases):
            out_console.print(f"wrote {f}")

    @plot_app.command("table")
    def plot_table_cmd(
        sweep_dir: Path = typer.Argument(..., help="A sweep folder (with spec.yaml)."),
        budget: Optional[str] = typer.Option(None, "--budget", "-b", help="[default: the last budget swept there]"),
        out: Optional[Path] = typer.Option(None, "--out", help="Output folder [default: SWEEP_DIR/results/<budget>]."),
    ) -> None:
        """Aggregate a sweep folder into the artefact's tables and figures (no training)."""
        spec_file = sweep_dir / "spec.yaml"
        if not spec_file.exists():
            fail(f"{sweep_dir}: spec.yaml: expected a sweep folder written by 'asrd sweep', got no spec.yaml")
        spec = _guard(lambda: load_spec(spec_file))
        name = budget or sweep_mod.last_budget(sweep_dir) or "paper"
        b = _guard(lambda: spec.budget(name))
        plan = grid.expand(spec, b)
        rendered = reproduce_mod.render(plan, sweep_dir, out or sweep_dir / "results" / name)
        for f in rendered.files:
            out_console.print(f"wrote {f}")


def _budget_text_of(refs: list[aggregate.MemberRef]) -> str:
    """Budget names from the sweep manifests of the runs, else their step counts."""
    names = set()
    for r in refs:
        try:
            names.add(json.loads((r.run_dir / "process.json").read_text()).get("budget"))
        except (OSError, json.JSONDecodeError):
            names.add(None)
    steps = sorted({r.steps for r in refs})
    step_text = f"{_fmt_steps(steps[0])}" if len(steps) == 1 else f"{_fmt_steps(steps[0])}-{_fmt_steps(steps[-1])}"
    known = sorted(n for n in names if n)
    prefix = f"budget {', '.join(known)}" if known else "budget n/a (plain run folders)"
    return f"{prefix}; {step_text} env steps per run"
