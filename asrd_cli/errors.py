"""The one-line path for user errors, shared by every command, and the checks of output paths.

A command decorated with ``one_line_errors`` turns the project's own error types (a bad option,
config, spec, budget, run or sweep folder, checkpoint, a failed part of a split run, or a device
this machine lacks) into ``error: <message>`` on stderr and exit code 2. Any other exception is a
bug and keeps its traceback.

An output file may replace an existing file (the same command run again), never a folder; an
output folder must be new, empty, or of the kind the command writes (a run folder, a sweep
folder, a results folder), so that no command writes into a folder of something else.

Both checks also refuse, before any work starts, a path the command could not write: one in a
folder where no file can be created (no permission, a read-only or pseudo file system such as
``/proc`` or ``/sys``: a file is created there and removed at once to find out), and one too long
for the file system. A name may be at most ``NAME_MAX`` less ``NAME_ROOM`` bytes (room for the
temporary file of an atomic write, ``.<name>.<8 random>.tmp``, and a run folder's ``<name>.parts``
beside it); the whole path of a file at most ``PATH_MAX`` less ``NAME_ROOM``, of a folder at most
``PATH_MAX`` less ``FOLDER_ROOM`` (room for the files written inside it).

Importing this module imports none of the library: the error types are looked up, by module and
name, among the modules already imported when an exception ends a command (an error of a module
that was never imported cannot have been raised), so ``asrd --help`` stays fast.
"""

from __future__ import annotations

import functools
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, NoReturn, TypeVar

import typer

USER_ERRORS = (("asrd.config", "ConfigError"), ("envs", "UnknownEnvError"), ("asrd.experiments.sweeps.spec", "SpecError"),
               ("asrd.experiments.sweeps.budgets", "BudgetError"), ("asrd.experiments.sweeps.memory", "MemoryLimitError"),
               ("asrd.experiments.sweeps.slurm", "SlurmError"), ("asrd.runs", "RunFolderError"),
               ("asrd.checkpoints", "CheckpointError"), ("asrd.experiments.sweeps.split_run", "SplitRunError"),
               ("asrd.device", "DeviceError"))  # (module, name) of each error type of the one-line path
Command = TypeVar("Command", bound=Callable[..., Any])


def fail(message: str) -> NoReturn:
    """Print ``error: <message>`` on stderr and exit with code 2 (no traceback)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(2)


def user_errors() -> tuple[type[Exception], ...]:
    """The error types of ``USER_ERRORS`` whose modules are imported (it imports none)."""
    found = (getattr(sys.modules.get(module), name, None) for module, name in USER_ERRORS)
    return tuple(t for t in found if isinstance(t, type) and issubclass(t, Exception))


def one_line_errors(command: Command) -> Command:
    """Run ``command``; the project's error types end it with ``fail``, any other exception propagates."""

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except Exception as err:
            if not isinstance(err, user_errors()):
                raise
            fail(str(err))

    return run  # type: ignore[return-value]


def check_output_file(path: Path, option: str) -> None:
    """``path`` can be written as a file: it is not a folder and no folder above it is a file (it may exist)."""
    _check_length(path, option, _nearest_folder(path.parent), NAME_ROOM, "beside it")  # first: stat fails on such
    if path.is_dir():
        fail(f"{option}: {path} is a folder; expected a file name")
    _check_parents(path, option)
    _check_writable(path, option, _nearest_folder(path.parent))


def check_output_folder(path: Path, option: str, is_ours: Callable[[Path], bool] | None = None,
                        kind: str = "folder") -> None:
    """``path`` can be written into: it is new, empty, or already a ``kind`` (``is_ours``; None: any folder)."""
    expected = f"a {kind} or a new path" if is_ours is None else f"a {kind}, an empty folder or a new path"
    _check_length(path, option, _nearest_folder(path), FOLDER_ROOM, "inside it")
    if path.exists() and not path.is_dir():
        fail(f"{option}: {path} is a file; expected {expected}")
    if is_ours is not None and path.is_dir() and _holds_files(path) and not is_ours(path):
        fail(f"{option}: {path} holds files but is not a {kind}; expected {expected}")
    _check_parents(path, option)
    _check_writable(path, option, _nearest_folder(path))


def _check_parents(path: Path, option: str) -> None:
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                fail(f"{option}: {path}: {parent} is a file, not a folder")
            return


NAME_ROOM = 16  # bytes a name leaves free: .<name>.<8 random>.tmp (an atomic write) adds 14, <name>.parts 6
FOLDER_ROOM = 128  # bytes the files written inside an output folder add to its path: the longest, a sweep
# folder's procs/<env>-<algo>-<10 hex>/checkpoints/.round_0000000.pt.<8 random>.tmp, is 76 bytes for the
# built-in envs; a run folder's tensorboard/member_0/events.out.tfevents.<time>.<host>.<pid>.0 is 55 and the host
WRITE_CHECK = ".asrd-write-check-"  # the prefix of the file _check_writable creates and removes at once


def _holds_files(folder: Path) -> bool:
    """Whether ``folder`` holds anything but the file of another command's ``_check_writable``."""
    return any(not entry.name.startswith(WRITE_CHECK) for entry in folder.iterdir())


def _nearest_folder(path: Path) -> Path:
    """``path`` if it is a folder, else the nearest folder above it: where what is written there is created."""
    return next((p for p in (path, *path.parents) if os.path.isdir(p)), Path.cwd())  # False for a name too long


def _limit(folder: Path, name: str, default: int) -> int:
    try:
        return int(os.pathconf(folder, name))
    except (OSError, ValueError):
        return default


def _shown(text: str, limit: int = 80) -> str:
    return text if len(text) <= limit else f"{text[:limit // 2]}...{text[-(limit // 2 - 3):]}"


def _check_length(path: Path, option: str, folder: Path, room: int, where: str) -> None:
    """The names below ``folder`` (the part of the path still to be created; a file's own name) and the
    whole path fit the file system's limits, with ``NAME_ROOM`` bytes left beside each name and ``room``
    for the files written ``where``."""
    name_max = _limit(folder, "PC_NAME_MAX", 255) - NAME_ROOM
    new = path.parts[len(folder.parts):] if path.parts[:len(folder.parts)] == folder.parts else ()
    for name in new:
        if len(os.fsencode(name)) > name_max:
            fail(f"{option}: {_shown(str(path))}: the name '{_shown(name, 40)}' is {len(os.fsencode(name))} bytes "
                 f"long; at most {name_max} fit (the file system's limit less {NAME_ROOM} for the temporary "
                 f"names written beside it)")
    path_max = _limit(folder, "PC_PATH_MAX", 4096) - 1 - room
    length = len(os.fsencode(os.path.abspath(path)))
    if length > path_max:
        fail(f"{option}: {_shown(str(path))}: the path is {length} bytes long; at most {path_max} fit (the "
             f"system's limit less {room} for the files written {where})")


def _check_writable(path: Path, option: str, folder: Path) -> None:
    """A file can be created in ``folder``: permission bits do not stop root, so one is created and removed."""
    if not os.access(folder, os.W_OK | os.X_OK):
        fail(f"{option}: {path}: cannot create files in {folder} (no write permission, or a read-only file system)")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=WRITE_CHECK)
    except OSError as err:
        fail(f"{option}: {path}: cannot create files in {folder} ({err.strerror or err})")
    os.close(fd)
    try:
        os.unlink(probe)
    except OSError:
        pass
