"""``asrd ablate final-eps`` and ``asrd tune-q``: questions beyond the paper's grid.

Thin: parse, validate, call ``asrd.experiments.studies.ablate`` and ``asrd.experiments.studies.tune``, print. Bad
input prints one line ``error: ...`` and exits with code 2 (``asrd_cli.errors``). The library is
imported when a command runs.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Optional

import typer
from rich.console import Console

from asrd_cli.errors import check_output_folder, fail, one_line_errors
from asrd_cli.options import parse_floats, parse_seeds, parse_where
from asrd_cli.runtime_options import acting_option, device_option, env_workers_option, replay_option, runtime_of

console = Console(stderr=True, width=None if sys.stderr.isatty() else 160)
ablate_app = typer.Typer(help="Controls of ASRD runs.", no_args_is_help=True)


def _print_done(process_dir: str, outcome: dict[str, Any]) -> None:
    console.print(f"{outcome['status']} {Path(process_dir).name}")


@ablate_app.command("final-eps")
@one_line_errors
def final_eps(
    run_dirs: list[Path] = typer.Argument(..., help="Run or sweep folders: their ASRD members, and their "
                                          "fixed-SRD members as the baselines at ε0."),
    steps: Optional[int] = typer.Option(None, "--steps", min=1, help="Env steps of each control.", show_default="its ASRD run's"),
    out: Optional[Path] = typer.Option(None, "--out", help="Controls (OUT/sweep) and the table.", show_default="results/final-eps/<source>"),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Parallel trainer processes."),
    dry_run: bool = typer.Option(False, "--dry-run", help="Print the controls and their cost; train nothing."),
    where: list[str] = typer.Option([], "--where", help="Only the ASRD members with AXIS in the values, e.g. "
                                    "quantile=0.1,0.25 or algo=hac (repeatable; axes: env, algo, quantile, "
                                    "srd_multiplier, window, goal_tolerance_scale)."),
) -> None:
    """For every ASRD member, train a fixed-SRD member at its final ε; tabulate ASRD, fixed at ε0, fixed at final ε."""
    from asrd.experiments.studies import ablate
    from asrd.experiments.sweeps import store

    if out is None and len(run_dirs) > 1:
        fail("--out: expected with several source folders (its default is named after one)")
    found, refs = ablate.sources_of(run_dirs, steps, dict(parse_where(w) for w in where))
    out_dir = out or ablate.default_out(run_dirs[0])
    sources = " ".join(map(str, run_dirs))
    check_output_folder(out_dir, "--out", ablate.is_ablation_folder, "final-eps folder")
    sweep_dir = out_dir / ablate.SWEEP
    if sweep_dir.exists():
        check_output_folder(sweep_dir, "--out", store.is_sweep_folder, "sweep folder")
    todo = ablate.controls_to_train(found, sweep_dir)
    console.print(f"{len(found)} ASRD members in {sources}; {todo.runs} controls to train in "
                  f"{todo.processes} processes ({todo.new_agent_env_steps:,} agent-env-steps in new processes) -> {sweep_dir}")
    if dry_run:
        for s in found:
            console.print(f"  {s.control.run_id} {s.ref.env} {s.ref.algo} seed={s.ref.member['seed']} "
                          f"q={s.ref.member['quantile']} ε={[f'{e:.4g}' for e in s.epsilon]}")
        return
    failures = ablate.train_controls(found, sweep_dir, jobs, on_done=_print_done)
    rows = ablate.compare(found, refs, ablate.finished_controls([sweep_dir]))
    paths = ablate.write_table(rows, out_dir, f"Adaptive, or just tighter? {sources}")
    console.print("wrote " + ", ".join(map(str, paths)))
    for f in failures:
        console.print(f"[red]failed[/] {f['process']}: {f.get('error')} (log: {f.get('log')})")
    if failures:
        raise typer.Exit(1)


@one_line_errors
def tune_q(
    env: str = typer.Option(..., help="drawbridge | platforms | pendulum | ur5reacher"),
    algo: str = typer.Option(..., help="hac | hits"),
    quantiles: str = typer.Option("0.05,0.1,0.25,0.5,0.75", help="Candidate quantile orders in (0, 1)."),
    seeds: str = typer.Option("0-2", help="Seeds of every candidate, e.g. 0-2 or 0,3,7."),
    rungs: str = typer.Option("0.4,0.7", help="Rungs: fractions of the steps, increasing in (0, 1)."),
    steps: Optional[int] = typer.Option(None, "--steps", min=1, help="Env steps per member.", show_default="the original's"),
    out: Optional[Path] = typer.Option(None, "--out", help="Output folder.", show_default="runs/tune-q-<env>-<algo>"),
    window: int = typer.Option(1000, help="ASRD window N (ended subgoals)."),
    srd_multiplier: float = typer.Option(1.0, help="Multiplier of the default SRD ε0."),
    goal_tolerance_scale: float = typer.Option(1.0, help="Multiplier of the env's success tolerance."),
    set_: list[str] = typer.Option([], "--set", help="Override any preset value: key=value."),
    confirm_seeds: Optional[str] = typer.Option(
        None, help="Then train the chosen q to the end on these seeds (OUT/confirm), e.g. 0-9.",
        show_default="no confirmation"),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="Processes side by side (one core each); the "
                             "members are split over them and merged into one run folder."),
    device: Optional[str] = device_option(),
    env_workers: int = env_workers_option(),
    replay_on: Optional[str] = replay_option(),
    act_on: Optional[str] = acting_option(),
) -> None:
    """Choose ASRD's q by successive halving: every candidate × seed is a member of one process (or of
    one of -j processes)."""
    from asrd import runs
    from asrd.config import parse_override
    from asrd.experiments.sweeps import split_run
    from asrd.experiments.studies import tune
    from asrd.process import configure_training_process

    runtime = runtime_of(device, env_workers, replay_on, act_on)
    plan = tune.TunePlan(env=env, algo=algo, quantiles=tune.check_quantiles(parse_floats(quantiles, "--quantiles")),
                         seeds=tuple(parse_seeds(0, seeds)), rungs=tune.check_rungs(parse_floats(rungs, "--rungs")),
                         steps=steps, overrides=dict(parse_override(s) for s in set_),
                         member_fields={"window": window, "srd_multiplier": srd_multiplier,
                                        "goal_tolerance_scale": goal_tolerance_scale})
    if confirm_seeds is not None and not confirm_seeds.strip():
        fail("--confirm-seeds: expected a range like 0-4 or a list like 0,3,7, got ''")
    confirm = None if confirm_seeds is None else parse_seeds(0, confirm_seeds, "--confirm-seeds")
    cfg = plan.config()
    out_dir = out or tune.default_out(plan, cfg.env)
    check_output_folder(out_dir, "--out", tune.is_tune_folder, "tune-q folder")
    if runs.is_run_folder(out_dir / tune.RUN):
        runs.check_run_folder(out_dir / tune.RUN)
    if not runs.is_done(out_dir / tune.RUN) and split_run.in_parts(out_dir / tune.RUN, jobs):
        split_run.check_split(cfg, split_run.parts_folder(out_dir / tune.RUN), jobs)
    split = f", in {jobs} processes (logs: {split_run.parts_folder(out_dir / tune.RUN)}/part_*/train.log)"
    console.print(f"tune-q {cfg.env} {algo}: {len(plan.quantiles)} orders × {len(plan.seeds)} seeds, "
                  f"{cfg.steps:,} steps, rungs {list(plan.rungs)}{split if jobs > 1 else ''} -> {out_dir}")
    configure_training_process()
    res = tune.tune(plan, out_dir, confirm_seeds=confirm, processes=jobs, runtime=runtime)
    console.print(tune.markdown(res))


def register(app: typer.Typer) -> None:
    """Add the ``ablate`` sub-app and ``tune-q`` to the ``asrd`` app."""
    app.add_typer(ablate_app, name="ablate")
    app.command("tune-q")(tune_q)
