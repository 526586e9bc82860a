"""The options that say where a trainer computes, shared by ``train``, ``sweep`` and ``tune-q``.

Each function returns a fresh typer option; ``runtime_of`` checks the values given into an
``asrd.device.Runtime`` (a device this machine lacks is one line ``error: device: ...``, exit 2,
before anything is written). None of them changes a run's id or configuration.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import typer

if TYPE_CHECKING:
    from asrd.device import Runtime


def device_option() -> Any:
    return typer.Option(None, "--device", help="cpu | cuda | auto (cuda where this machine has it, else cpu). "
                        "A resumed run keeps its recorded device unless this is given.",
                        show_default="cpu, or the run's recorded device")


def env_workers_option() -> Any:
    return typer.Option(0, "--env-workers", min=0, help="Step the members' envs in N worker processes, all at "
                        "once (0: one after another in the training process); results are bit-identical.")


def replay_option() -> Any:
    return typer.Option(None, "--replay-on", help="host | device: gather batches from host memory (pinned on a "
                        "GPU) or also keep each replay on the device and gather there; the same batches.",
                        show_default="host, or the run's recorded placement")


def acting_option() -> Any:
    return typer.Option(None, "--act-on", help="host | device: act from a numpy copy of the actors, or in one "
                        "torch forward pass of all members on the device.",
                        show_default="host, or the run's recorded placement")


def runtime_of(device: str | None, env_workers: int, replay: str | None, acting: str | None,
               here: bool = True) -> Runtime:
    """The checked runtime of the options (``here``: the trainers run on this machine; see
    ``asrd.device.check_runtime``; it imports torch, so only the commands that train call this)."""
    from asrd.device import check_runtime

    return check_runtime(device, replay, acting, env_workers, here=here)
