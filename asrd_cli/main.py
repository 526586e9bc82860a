"""The ``asrd`` command-line app. Thin: it parses and validates, then calls the library.

The command modules import only typer and rich when they load; each command imports the part of the
library it needs when it runs, so ``asrd --help`` and ``asrd envs`` import neither torch nor the envs
(``benchmarks/cli_startup.py`` measures it).
"""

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
