"""The one-line path for user errors, shared by every command, and the checks of output paths.

A command decorated with ``one_line_errors`` turns the project's own error types (a bad option,
config, spec, budget, run or sweep folder, checkpoint, or a failed part of a split run) into
``error: <message>`` on stderr and exit code 2. Any other exception is a bug and keeps its traceback.

An output file may replace an existing file (the same command run again), never a folder; an
output folder must be new, empty, or of the kind the command writes (a run folder, a sweep
folder, a results folder), so that no command writes into a folder of something else.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any, Callable, NoReturn, TypeVar

import typer

from asrd.config import ConfigError
from asrd.experiments.budgets import BudgetError
from asrd.experiments.memory import MemoryLimitError
from asrd.experiments.slurm import SlurmError
from asrd.experiments.spec import SpecError
from asrd.experiments.split_run import SplitRunError
from asrd.runs import RunFolderError
from asrd.trainer import CheckpointError
from envs import UnknownEnvError

USER_ERRORS = (ConfigError, UnknownEnvError, SpecError, BudgetError, MemoryLimitError, SlurmError, RunFolderError,
               CheckpointError, SplitRunError)
Command = TypeVar("Command", bound=Callable[..., Any])


def fail(message: str) -> NoReturn:
    """Print ``error: <message>`` on stderr and exit with code 2 (no traceback)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(2)


def one_line_errors(command: Command) -> Command:
    """Run ``command``; the project's error types end it with ``fail``."""

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except USER_ERRORS as err:
            fail(str(err))

    return run  # type: ignore[return-value]


def check_output_file(path: Path, option: str) -> None:
    """``path`` can be written as a file: it is not a folder and no folder above it is a file (it may exist)."""
    if path.is_dir():
        fail(f"{option}: {path} is a folder; expected a file name")
    _check_parents(path, option)


def check_output_folder(path: Path, option: str, is_ours: Callable[[Path], bool] | None = None,
                        kind: str = "folder") -> None:
    """``path`` can be written into: it is new, empty, or already a ``kind`` (``is_ours``; None: any folder)."""
    expected = f"a {kind} or a new path" if is_ours is None else f"a {kind}, an empty folder or a new path"
    if path.exists() and not path.is_dir():
        fail(f"{option}: {path} is a file; expected {expected}")
    if is_ours is not None and path.is_dir() and any(path.iterdir()) and not is_ours(path):
        fail(f"{option}: {path} holds files but is not a {kind}; expected {expected}")
    _check_parents(path, option)


def _check_parents(path: Path, option: str) -> None:
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                fail(f"{option}: {path}: {parent} is a file, not a folder")
            return
