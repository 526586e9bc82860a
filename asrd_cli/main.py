"""The ``asrd`` command-line app. Thin: it parses and validates, then calls the library."""

from __future__ import annotations

import typer

from asrd_cli import env_commands, experiment_commands, study_commands, train_commands

app = typer.Typer(
    help="HAC and HiTS with Adaptive Subgoal Required Distance: train, evaluate, sweep, reproduce, plot.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
env_commands.register(app)
train_commands.register(app)
experiment_commands.register(app)
study_commands.register(app)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
