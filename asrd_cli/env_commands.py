"""``asrd envs``: list the envs, inspect any goal env, check them against the original's reference values, render frames.

The listing reads ``asrd.env_catalogue`` and imports no env; the other commands import the envs
they need when they run.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Iterable

import typer
from rich.console import Console
from rich.table import Table

from asrd_cli.errors import check_output_file, check_output_folder, one_line_errors

console = Console()
envs_app = typer.Typer(help="The four benchmark envs: list, check fidelity, render; inspect any goal env.",
                       invoke_without_command=True)


def _numbers(values: Iterable[float]) -> str:
    return ", ".join(f"{v:g}" for v in values)


@envs_app.callback()
@one_line_errors
def list_envs(ctx: typer.Context) -> None:
    """List the envs with their observation, goal and action dimensions and episode length."""
    if ctx.invoked_subcommand is not None:
        return
    from asrd.env_catalogue import CATALOGUE

    table = Table(title="asrd environments")
    for col in ("name", "gymnasium id", "obs", "goal", "action", "episode", "subgoal", "ε0", "top budget (HAC/HiTS)"):
        table.add_column(col)
    for env in CATALOGUE:
        table.add_row(env.name, env.gym_id, str(env.obs_dim), str(env.goal_dim), str(env.act_dim),
                      str(env.episode_length), str(env.subgoal_dim), _numbers(env.epsilon0),
                      f"{env.top_budget['hac']}/{env.top_budget['hits']}")
    console.print(table)


@envs_app.command("inspect")
@one_line_errors
def inspect(
    env_id: str = typer.Argument(..., help="A built-in env, a gymnasium id (PointMaze_UMaze-v3) or module:Class."),
    set_: list[str] = typer.Option([], "--set", help="Override a preset value, e.g. env_settings.epsilon0=0.1."),
) -> None:
    """What asrd derives from an env (dims, subgoal bounds, ε0, budgets, episode length), or why it cannot use it."""
    import envs
    from asrd import config

    overrides = dict(config.parse_override(s) for s in set_)
    cfgs = {algo: config.resolve(env_id, algo, overrides) for algo in config.ALGOS}
    hac, hits = cfgs["hac"], cfgs["hits"]
    view = envs.hierarchy_view(hac.env, hac.env_settings)
    settings = hac.env_settings
    info = None if settings is None else envs.describe_external(hac.env, settings)
    if info is None:
        env = envs.env_class(hac.env)()
        dims = (env.observation_space["observation"].shape[0], env.observation_space["desired_goal"].shape[0],
                env.action_space.shape[0])
        env.close()
    else:  # the env's own observation; the levels see the achieved goal before it
        dims = (info.obs_dim, info.goal_dim, info.act_dim)
    rows = [
        ("env", hac.env),
        ("presets", ", ".join(config.preset_file(env_id, algo) for algo in config.ALGOS)),
        ("observation / goal / action dims", " / ".join(str(d) for d in dims)),
        ("episode length", str(config.episode_length(hac))),
        ("subgoal low", _numbers(view.subgoal_low)),
        ("subgoal high", _numbers(view.subgoal_high)),
        ("ε0", _numbers(view.epsilon0)),
        ("HAC: top budget, low-level budget", f"{hac.top_budget}, {config.low_budget(hac)}"),
        ("HiTS: top budget, Δt_max", f"{hits.top_budget}, {config.delta_t_max(hits):g}"),
    ]
    if info is not None:
        threshold = info.distance_threshold
        rows += [
            ("ε0 from", info.epsilon0_source),
            ("success from", info.success_source),
            ("goal tolerance scale", "only 1 (no distance_threshold)" if threshold is None
             else f"scales distance_threshold {threshold:g}"),
            ("rgb_array frames (GIFs)", "yes" if info.renders_rgb_array else "no"),
            ("env kwargs", str(settings.kwargs or "none")),
        ]
    table = Table(title=f"what asrd derives from {hac.env}", show_header=False)
    for key, value in rows:
        table.add_row(key, value)
    console.print(table)


@envs_app.command("check")
@one_line_errors
def check(out: Path = typer.Option(Path("results/envs/fidelity.md"), help="Where to write the Markdown table.")) -> None:
    """Run every reference scenario on our envs and write the fidelity table."""
    from envs import fidelity

    check_output_file(out, "--out")
    rows = fidelity.all_rows()
    header = ("# Fidelity of the envs against values measured on the original implementations\n\n"
              "Rebuilt by `asrd envs check`. Tolerances are absolute; 0 means exact.\n\n")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(header + fidelity.markdown_table(rows))
    bad = [r for r in rows if not r.ok]
    console.print(f"{len(rows) - len(bad)}/{len(rows)} reference values within tolerance; table written to {out}")
    if bad:
        for r in bad:
            console.print(f"[red]{r.env}: {r.quantity}: reference {r.reference:g}, ours {r.ours:g}, tolerance {r.tolerance:g}")
        raise typer.Exit(1)


@envs_app.command("render")
@one_line_errors
def render(out_dir: Path = typer.Option(Path("results/envs"), help="Folder for one PNG per env.")) -> None:
    """Write one representative rendered frame per env (with a subgoal drawn)."""
    from envs import fidelity

    check_output_folder(out_dir, "--out-dir")
    for name, module in fidelity.CHECK_MODULES.items():
        path = importlib.import_module(module).render_frame(out_dir / f"{name}.png")
        console.print(f"{name}: {path}")


def register(app: typer.Typer) -> None:
    """Add the ``envs`` sub-app to the ``asrd`` app."""
    app.add_typer(envs_app, name="envs")
