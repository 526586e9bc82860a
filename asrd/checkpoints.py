"""Checkpoint files: a trainer's whole state written to its run folder, read back, and checked.

A checkpoint holds ``Trainer.state_dict``, saved with ``torch.save`` to the run folder's
``checkpoints/`` (``asrd.runs.checkpoint_path`` names the file of a round, ``asrd.runs.list_checkpoints``
lists them newest first). Its ``layout`` says how the state is laid out (``CHECKPOINT_LAYOUT``);
``upgraded_checkpoint`` brings a state of an earlier layout to the current one. A checkpoint and a
finished run's ``summary.json`` record the configuration they were trained under, so a run folder
whose ``config.yaml`` was edited afterwards is refused (``check_trained_under``,
``check_finished_under``) instead of being trained half under one configuration and half under another.
"""

from __future__ import annotations

import pickle
import zipfile
from pathlib import Path
from typing import Any, Callable

import torch

from asrd import runs
from asrd.config import ConfigError, RunConfig, config_differences, from_dict, same_training, with_checkpoints


class CheckpointError(RuntimeError):
    """No usable checkpoint in a run folder."""


CHECKPOINT_LAYOUT = 2
# what torch.load raises for a truncated or garbled file: a torn zip archive, a broken pickle
_UNREADABLE = (RuntimeError, EOFError, OSError, pickle.UnpicklingError, zipfile.BadZipFile)
_FIRST_LAYOUT_MEMBER_LISTS = ("window_train", "finished_eval", "last_eval_wall", "last_eval_steps")


def upgraded_checkpoint(state: dict[str, Any]) -> dict[str, Any]:
    """A checkpoint state in the current layout.

    The first layout (no ``layout`` key) kept four per-member lists beside ``members``:
    ``window_train``, ``finished_eval``, ``last_eval_wall`` and ``last_eval_steps``, item i
    belonging to member i. They now live in each member's own state.
    """
    layout = state.get("layout", 1)
    if layout == CHECKPOINT_LAYOUT:
        return state
    if layout != 1:
        raise CheckpointError(f"checkpoint: unknown layout {layout!r} (this asrd writes layout {CHECKPOINT_LAYOUT})")
    members = [{**ms, **{key: state[key][i] for key in _FIRST_LAYOUT_MEMBER_LISTS}}
               for i, ms in enumerate(state["members"])]
    rest = {k: v for k, v in state.items() if k not in _FIRST_LAYOUT_MEMBER_LISTS}
    return {**rest, "layout": CHECKPOINT_LAYOUT, "members": members}


def write_checkpoint(path: Path, state: dict[str, Any]) -> None:
    """``state`` into ``path`` with ``torch.save``, atomically (``asrd.runs.atomic_write``). It is
    streamed to the file: the replay goes out of its own memory, with no copy in between."""
    runs.atomic_write(path, lambda f: torch.save(state, f))


def read_checkpoint(path: Path) -> dict[str, Any]:
    """A checkpoint's trainer state; CheckpointError where the file is truncated, garbled or not a state."""
    try:
        state = torch.load(path, weights_only=False, map_location="cpu")  # a GPU run's resumes anywhere
    except _UNREADABLE as exc:
        raise CheckpointError(f"{type(exc).__name__}: {exc}") from exc
    if not isinstance(state, dict) or "round" not in state:
        raise CheckpointError("not a trainer state")
    return state


def newest_readable(run_dir: Path,
                    warn: Callable[[str], None] = print) -> tuple[runs.CheckpointRef, dict[str, Any]] | None:
    """The newest checkpoint of ``run_dir`` that reads, with its state; a corrupt one is reported and
    skipped. None where the run has no checkpoint; ``CheckpointError`` where none of them reads."""
    refs = runs.list_checkpoints(run_dir)
    for ref in refs:
        try:
            return ref, read_checkpoint(ref.path)
        except CheckpointError as exc:  # any other error is a bug and keeps its traceback
            warn(f"checkpoint {ref.path.name} is corrupt ({exc}); trying the previous one")
    if refs:
        raise CheckpointError(f"checkpoints: no readable checkpoint in {Path(run_dir) / 'checkpoints'}")
    return None


def check_trained_under(state: dict[str, Any], cfg: RunConfig, config_path: Path, checkpoint: Path) -> None:
    """``ConfigError`` where the checkpoint ``state`` records a configuration other than ``cfg``, but
    for how often it checkpoints (``asrd.config.same_training``). Checkpoints written before they
    recorded their configuration are trusted."""
    if "config" not in state:
        return
    trained = from_dict(state["config"])
    if not same_training(trained, cfg):
        same_cadence = with_checkpoints(trained, cfg.checkpoint_every, cfg.checkpoint_minutes)
        keys = ", ".join(config_differences(same_cadence, cfg))
        raise ConfigError(f"{config_path}: differs from what {checkpoint.name} was trained under ({keys}); "
                          "restore it, or train the new configuration into a new --out")


def check_finished_under(run_dir: Path, cfg: RunConfig) -> None:
    """``ConfigError`` where a finished run's ``config.yaml`` was edited after it finished: its
    ``summary.json`` records the configuration (or, written before it did, the steps) it was trained under."""
    summary = runs.read_summary(run_dir)
    config_path = Path(run_dir) / "config.yaml"
    if "config" in summary:
        check_trained_under(summary, cfg, config_path, Path(run_dir) / "summary.json")
    elif summary.get("steps") not in (None, cfg.steps):
        raise ConfigError(f"{config_path}: differs from what summary.json was trained under "
                          f"(steps: {summary['steps']!r} -> {cfg.steps!r}); restore it, or train the new "
                          "configuration into a new --out")
