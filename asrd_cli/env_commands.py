"""``asrd envs``: list the envs, check them against the original's reference values, render frames."""

from __future__ import annotations

import importlib
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

import envs
from asrd_cli.errors import check_output_file, check_output_folder, one_line_errors
from envs import fidelity

console = Console()
envs_app = typer.Typer(help="The four benchmark envs: list, check fidelity, render.", invoke_without_command=True)


@envs_app.callback()
@one_line_errors
def list_envs(ctx: typer.Context) -> None:
    """List the envs with their observation, goal and action dimensions and episode length."""
    if ctx.invoked_subcommand is not None:
        return
    table = Table(title="asrd environments")
    for col in ("name", "gymnasium id", "obs", "goal", "action", "episode", "subgoal", "ε0", "top budget (HAC/HiTS)"):
        table.add_column(col)
    for name, item in envs.ENV_TABLE.items():
        env = envs.env_class(name)()
        view = envs.hierarchy_view(name)
        obs_space = env.observation_space
        table.add_row(
            name, item.gym_id, str(obs_space["observation"].shape[0]), str(obs_space["desired_goal"].shape[0]),
            str(env.action_space.shape[0]), str(item.episode_length), str(view.subgoal_dim),
            ", ".join(f"{e:g}" for e in view.epsilon0),
            f"{view.top_budget['hac']}/{view.top_budget['hits']}",
        )
        env.close()
    console.print(table)


@envs_app.command("check")
@one_line_errors
def check(out: Path = typer.Option(Path("results/envs/fidelity.md"), help="Where to write the Markdown table.")) -> None:
    """Run every reference scenario on our envs and write the fidelity table."""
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
    check_output_folder(out_dir, "--out-dir")
    for name, module in fidelity.CHECK_MODULES.items():
        path = importlib.import_module(module).render_frame(out_dir / f"{name}.png")
        console.print(f"{name}: {path}")


def register(app: typer.Typer) -> None:
    app.add_typer(envs_app, name="envs")
