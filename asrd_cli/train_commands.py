"""``asrd train``, ``asrd evaluate``, ``asrd top-values`` and ``asrd summarize``.

Thin: parse, validate, call the library (``asrd.trainer``, ``asrd.new_run``, ``asrd.evaluation``, ``asrd.top_values``,
``asrd.experiments.results.summaries``), print. The library is imported when a command runs.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Optional

import typer
from rich.console import Console
from rich.table import Table

from asrd_cli.errors import check_output_file, check_output_folder, fail, one_line_errors
from asrd_cli.options import parse_quantile, parse_seeds
from asrd_cli.runtime_options import acting_option, device_option, env_workers_option, replay_option, runtime_of

if TYPE_CHECKING:
    from asrd.trainer import Trainer

console = Console()


def load_trainer(run_dir: Path) -> Trainer:
    """``asrd.trainer.load_trainer`` (imported when called: it imports torch)."""
    from asrd.trainer import load_trainer as load

    return load(run_dir)


class ProgressView:
    """A live table: env steps, steps/s, ETA, recent train/eval success and ε per member."""

    def __init__(self, env: str, algo: str) -> None:
        from rich.live import Live

        self.title = f"{algo.upper()} on {env}"
        self.start = time.perf_counter()
        self.live = Live(self._table(None), console=console, refresh_per_second=2, transient=False)

    def _table(self, info: dict[str, Any] | None) -> Table:
        table = Table(title=self.title)
        for col in ("member", "env steps", "steps/s", "ETA", "train success", "eval success", "ε"):
            table.add_column(col)
        if info is None:
            return table
        elapsed = time.perf_counter() - self.start
        for i, steps in enumerate(info["env_steps"]):
            rate = steps / max(elapsed, 1e-9)
            left = max(info["total_steps"] - steps, 0)
            eta = f"{left / rate / 60:.1f} min" if rate > 0 else "?"
            table.add_row(
                str(i), f"{steps:,}/{info['total_steps']:,}", f"{rate:.0f}", eta,
                _fmt(info["train_success"][i]), _fmt(info["eval_success"][i]),
                " ".join(f"{e:.3g}" for e in info["epsilon"][i]),
            )
        return table

    def __call__(self, info: dict[str, Any]) -> None:
        self.live.update(self._table(info))


def _fmt(x: float) -> str:
    return "–" if x != x else f"{x:.2f}"


def _warn(message: str) -> None:
    """One line per warning, also where the output is piped."""
    console.print(message, soft_wrap=True)


@one_line_errors
def train(
    env: str = typer.Option("drawbridge", help="drawbridge | platforms | pendulum | ur5reacher"),
    env_id: Optional[str] = typer.Option(None, help="Instead of --env: any gymnasium goal env, by registered id "
                                         "(PointMaze_UMaze-v3) or module:Class; see 'asrd envs inspect'."),
    algo: str = typer.Option("hits", help="hac | hits"),
    quantile: Optional[str] = typer.Option(None, help="ASRD quantile order q in (0, 1), or one per norm group "
                                           "(comma list). Omit for the fixed-SRD baseline."),
    window: int = typer.Option(1000, help="ASRD window N (ended subgoals)."),
    srd_multiplier: float = typer.Option(1.0, help="Multiplier of the default SRD ε0."),
    goal_tolerance_scale: float = typer.Option(1.0, help="Multiplier of the env's success tolerance."),
    seed: int = typer.Option(0, help="Seed of a single member."),
    seeds: Optional[str] = typer.Option(None, help="Several members, e.g. 0-4 or 0,3,7."),
    steps: Optional[int] = typer.Option(None, help="Training env steps per member (default: the original's)."),
    out: Optional[Path] = typer.Option(None, help="Run folder (default: runs/<env>-<algo>-<srd>-s<seeds>)."),
    set_: list[str] = typer.Option([], "--set", help="Override any preset value: key=value, e.g. low.lr=1e-3 or srd_rule=joint."),
    resume: Optional[Path] = typer.Option(None, help="Continue the run in this folder from its latest checkpoint."),
    quiet: bool = typer.Option(False, help="No live progress display."),
    tensorboard: bool = typer.Option(False, help="Also log metrics to RUN_DIR/tensorboard (needs tensorboard)."),
    device: Optional[str] = device_option(),
    env_workers: int = env_workers_option(),
    replay_on: Optional[str] = replay_option(),
    act_on: Optional[str] = acting_option(),
) -> None:
    """Train HAC or HiTS (optionally with ASRD) with the original hyperparameters."""
    from asrd import new_run, runs
    from asrd.config import parse_override, resolve
    from asrd.experiments.sweeps import memory
    from asrd.process import configure_training_process
    from asrd.checkpoints import check_finished_under
    from asrd.trainer import open_run, read_run_config

    runtime = runtime_of(device, env_workers, replay_on, act_on)  # first: a missing device writes nothing
    if resume is not None:
        given = [name for name, value, default in (
            ("--env", env, "drawbridge"), ("--env-id", env_id, None), ("--algo", algo, "hits"),
            ("--quantile", quantile, None), ("--window", window, 1000), ("--srd-multiplier", srd_multiplier, 1.0),
            ("--goal-tolerance-scale", goal_tolerance_scale, 1.0), ("--seed", seed, 0), ("--seeds", seeds, None),
            ("--steps", steps, None), ("--out", out, None), ("--set", set_, [])) if value != default]
        if given:
            fail(f"--resume: continues the run as its config.yaml says; {', '.join(given)} would change it "
                 "(train a new run into a new --out instead)")
        if not runs.is_run_folder(resume):
            fail(f"--resume: {resume} is not a run folder (no config.yaml)")
        cfg = read_run_config(resume)
        run_dir = resume
        if runs.is_done(run_dir):
            check_finished_under(run_dir, cfg)
        runs.check_run_folder(resume)
    else:
        overrides = dict(parse_override(s) for s in set_)
        if steps is not None:
            overrides["steps"] = steps
        q = parse_quantile(quantile)
        member_seeds = parse_seeds(seed, seeds)
        if window <= 0:
            fail(f"--window: expected a positive integer, got {window}")
        memory.check_run_fits(env_id or env, algo, overrides, len(member_seeds), window)
        members = new_run.members(member_seeds, q, window, srd_multiplier, goal_tolerance_scale)
        cfg = resolve(env_id or env, algo, overrides, members)
        run_dir = out or new_run.default_folder(cfg.env, algo, quantile, window, srd_multiplier, seeds or str(seed))
        check_output_folder(run_dir, "--out", lambda p: runs.is_run_folder(p) or runs.holds_only_lock(p), "run folder")
        if runs.is_run_folder(run_dir):
            runs.check_run_folder(run_dir)
            runs.check_same_config(run_dir, cfg, f"use a new --out (or --resume {run_dir} to continue that run)")
    if runs.is_done(run_dir):
        console.print(f"{run_dir} is already finished (DONE); nothing to do.")
        return
    hooks: list[Callable[[dict[str, Any]], None]] = []
    if tensorboard:
        from asrd.tensorboard import TensorBoardLogger

        hooks.append(TensorBoardLogger(run_dir / "tensorboard", cfg.n_members))
    view = None if quiet else ProgressView(cfg.env, cfg.algo)
    if view is not None:
        hooks.append(view)

    def progress(info: dict[str, Any]) -> None:
        for hook in hooks:
            hook(info)

    configure_training_process()
    with runs.training_lock(run_dir):  # a second trainer on this folder stops here, in one line
        trainer = open_run(cfg, run_dir, _warn, runtime)  # its checkpoint must have been trained under this config
        where = trainer.runtime
        workers = f", {where.env_workers} env workers" if where.env_workers else ""
        console.print(f"run folder: {run_dir}  ({cfg.n_members} member(s), {cfg.steps:,} steps each; "
                      f"device {where.device}{workers})")
        try:
            if view is None:
                trainer.run(progress)
            else:
                with view.live:
                    trainer.run(progress)
        finally:
            trainer.close()
    summary = runs.read_summary(run_dir)
    console.print(f"final success (mean eval success over the last 10% of steps): {summary['final_success']}")
    stopped = [s["message"] for s in summary.get("member_status", []) if s["status"] == "stopped"]
    if stopped:
        fail("; ".join(stopped) + f" (see {run_dir / 'summary.json'})")


@one_line_errors
def evaluate(
    run_dir: Path = typer.Argument(..., help="A run folder written by asrd train."),
    episodes: int = typer.Option(20, help="Deterministic episodes per member."),
    gif: Optional[Path] = typer.Option(None, help="Also write a GIF of one episode of member 0, subgoal drawn."),
) -> None:
    """Report success with deterministic policies at every level, from the latest checkpoint."""
    import envs
    from asrd import runs
    from asrd.evaluation import evaluate_run, record_gif
    from asrd.process import configure_training_process

    if not runs.is_run_folder(run_dir):
        fail(f"run_dir: {run_dir} is not a run folder (no config.yaml)")
    if episodes < 1:
        fail(f"--episodes: expected a positive number of episodes per member, got {episodes}")
    if gif is not None:
        check_output_file(gif, "--gif")
        if gif.suffix.lower() != ".gif":
            fail(f"--gif: expected a file name ending in .gif (only GIFs are written), got {gif}")
    runs.check_run_folder(run_dir)
    configure_training_process()  # evaluation batches its members as training does: one thread
    trainer = load_trainer(run_dir)
    settings = trainer.cfg.env_settings
    if gif is not None and settings is not None and not envs.describe_external(trainer.cfg.env, settings).renders_rgb_array:
        fail(f"--gif: {trainer.cfg.env} does not render rgb_array frames")
    table = Table(title=f"{trainer.cfg.algo.upper()} on {trainer.cfg.env}: {episodes} deterministic episodes")
    for col in ("member", "seed", "env steps trained", "success", "return", "length", "subgoals"):
        table.add_column(col)
    for ev in evaluate_run(trainer, episodes):
        m = trainer.members[ev.member]
        table.add_row(str(ev.member), str(m.cfg.seed), f"{m.total_step:,}", f"{ev.success_rate:.2f}",
                      f"{ev.mean_return:.1f}", f"{ev.mean_length:.0f}", f"{ev.mean_subgoals:.1f}")
    console.print(table)
    if gif is not None:
        n = record_gif(trainer, gif)
        console.print(f"wrote {gif} ({n} frames)")


@one_line_errors
def top_values(
    run_dir: Path = typer.Argument(..., help="A run folder written by asrd train."),
    csv_out: Optional[Path] = typer.Option(None, "--csv", help="Also write one row per member and kind here."),
    seed: int = typer.Option(0, help="Seed of the noise that draws a′ for the TD targets."),
) -> None:
    """Per member, from the latest checkpoint: the top level's buffer by kind (penalty, step, goal),
    each kind's share, done share, mean Q and mean TD target."""
    from asrd import runs
    from asrd.process import configure_training_process
    from asrd.top_values import KINDS, csv_text, top_values as values_of

    if not runs.is_run_folder(run_dir):
        fail(f"run_dir: {run_dir} is not a run folder (no config.yaml)")
    if csv_out is not None:
        check_output_file(csv_out, "--csv")
    runs.check_run_folder(run_dir)
    configure_training_process()
    trainer = load_trainer(run_dir)
    try:
        values = values_of(trainer, seed)
    finally:
        trainer.close()
    if not values:
        fail(f"run_dir: {run_dir}'s latest checkpoint holds no top-level transitions (every member stopped)")
    table = Table(title=f"{trainer.cfg.algo.upper()} on {trainer.cfg.env}: top level's buffer by kind, "
                        f"penalty {trainer.cfg.child_failure_penalty:g}")
    for col in ("member", "seed", "env steps", "kind", "rows", "share", "done", "mean Q", "mean y", "y step − y penalty"):
        table.add_column(col)
    for mv in values:
        for kind in KINDS:
            v = mv.kinds[kind]
            first = kind == KINDS[0]
            table.add_row(*((str(mv.member), str(mv.seed), f"{mv.env_steps:,}") if first else ("", "", "")), kind,
                          f"{v.rows:,}", f"{v.share:.1%}", f"{v.done_share:.2f}", f"{v.q:.2f}", f"{v.target:.2f}",
                          f"{mv.target_gap:.2f}" if first else "", end_section=kind == KINDS[-1])
    console.print(table)
    if csv_out is not None:
        runs.atomic_write_text(csv_out, csv_text(values))
        console.print(f"wrote {csv_out}")


@one_line_errors
def summarize(
    run_dirs: list[Path] = typer.Argument(..., help="Run folders written by asrd train."),
    from_step: Optional[int] = typer.Option(None, help="Window start (env steps); default: the last 10%."),
    to_step: Optional[int] = typer.Option(None, help="Window end (env steps); default: the run's steps."),
    out: Optional[Path] = typer.Option(None, help="Also write the table as Markdown here."),
    phases: Optional[int] = typer.Option(
        None, min=1, max=100, help="Instead: per member, N equal training phases (eval and train success, "
                                   "subgoals reached, steps per subgoal, ε, distance to the subgoal; "
                                   "and each level's α, Q, TD error and log π where the run has learner.csv)."),
    by_method: bool = typer.Option(
        False, "--by-method", help="Instead: per method (all but the seed) across the finished run folders, "
                                   "final success with its 95% CI and training speed."),
) -> None:
    """Per member: mean eval and train success over a window of env steps (default: the paper's last 10%)."""
    from asrd import runs
    from asrd.experiments.results import summaries

    if out is not None:
        check_output_file(out, "--out")
    if from_step is not None and to_step is not None and from_step > to_step:
        fail(f"--from-step: expected at most --to-step ({to_step:,}), got {from_step:,}: the window would be empty")
    if phases is not None and (from_step is not None or to_step is not None):
        fail("--phases: the phases span the whole run; leave out --from-step and --to-step")
    if by_method and (phases is not None or from_step is not None or to_step is not None):
        fail("--by-method: it reads the paper's final window of finished runs; leave out --phases, "
             "--from-step and --to-step")
    for run_dir in run_dirs:
        if not runs.is_run_folder(run_dir):
            fail(f"run_dirs: {run_dir} is not a run folder (no config.yaml)")
        runs.check_run_folder(run_dir)
    if by_method:
        from asrd.experiments.results import methods

        text = methods.markdown(methods.collect(run_dirs))
    elif phases is not None:
        text = summaries.phase_tables(run_dirs, phases)
    else:
        text = summaries.window_table(run_dirs, from_step, to_step)
    typer.echo(text)
    if out is not None:  # atomic_write_text makes the folder; a failure is one line naming the file
        runs.atomic_write_text(out, text)


def register(app: typer.Typer) -> None:
    """Add ``train``, ``evaluate``, ``top-values`` and ``summarize`` to the ``asrd`` app."""
    app.command("train")(train)
    app.command("evaluate")(evaluate)
    app.command("top-values")(top_values)
    app.command("summarize")(summarize)
