"""Where a trainer computes: the torch device, the placement of replay and acting, and env workers.

``Runtime`` holds the settings of one trainer start. None of them is part of the ``RunConfig`` (or of
a run id): on ``cpu`` with replay and acting on the host, which is the default, a run is computed
exactly as before these settings existed, bit for bit; env workers never change a result. A
start records its settings in the run folder (``record``, in ``starts.jsonl``), and a resumed run
keeps its recorded device, replay and acting unless the start names a device (``for_start``).

- ``device``: ``cpu``, ``cuda`` or ``auto`` (``cuda`` where this machine has CUDA, else ``cpu``).
  On ``cuda`` the parameters, optimiser state and batched SAC step of every member live on the GPU;
  the envs stay on the CPU. A run on ``cuda`` agrees with the same run on ``cpu`` within float
  tolerance, not bit for bit (other kernels round differently).
- ``replay``: ``host`` keeps every member's replay in host memory (numpy) and, on ``cuda``, gathers
  each batch into pinned memory and copies it to the GPU asynchronously; ``device`` also keeps a
  copy of every buffer on the device, written as rows arrive, and gathers batches there. The
  default is ``host``, chosen without a GPU measurement (``benchmarks/gpu.py`` measures both): a
  device copy doubles the replay's memory (the Platforms HiTS low-level replay is about 0.9 GB per
  member at the original budget, so 100 members do not fit one GPU) and its gathers cost about ten
  small kernels per member and gradient step. Both give the same batches bit for bit.
- ``acting``: ``host`` acts from a numpy copy of the actors, refreshed after each gradient step
  that changed them; ``device`` acts with one torch forward pass of all members on the device. The
  default is ``host``, chosen without a GPU measurement: acting is K rows per env step, where a
  device pass costs a kernel launch and a synchronisation per layer and step. On ``cpu``,
  ``device`` acting differs from ``host`` acting in the last bits of the matmuls.
- ``env_workers``: 0 steps every member's envs in the training process, one after another; N > 0
  steps them in N worker processes (``asrd.env_workers``), all at once. Each env is its own
  instance in one worker and every random draw stays in the member's own stream, so a member's run
  is bit-identical whether its envs run in-process or in a worker, and whatever the worker count.
"""

from __future__ import annotations

import platform
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import torch

DEVICES = ("cpu", "cuda", "auto")
PLACEMENTS = ("host", "device")
NO_CUDA = "CUDA is not available on this machine (torch.cuda.is_available() is False)"


class DeviceError(ValueError):
    """A device that this machine cannot use, or a bad runtime setting; the message is one line."""


@dataclass(frozen=True)
class Runtime:
    """The settings of one trainer start (see the module docstring); None: the run's recorded value,
    else the default (``cpu``, ``host``, ``host``)."""

    device: str | None = None
    replay: str | None = None
    acting: str | None = None
    env_workers: int = 0

    def torch_device(self) -> torch.device:
        return torch.device(self.device or "cpu")


DEFAULT = Runtime(device="cpu", replay="host", acting="host")


def cuda_available() -> bool:
    return bool(torch.cuda.is_available())


def resolve_device(name: str) -> str:
    """``cpu`` or ``cuda`` for ``name`` (``auto``: ``cuda`` where available); ``DeviceError`` for
    ``cuda`` on a machine without CUDA or an unknown name."""
    if name not in DEVICES:
        raise DeviceError(f"device: expected one of {', '.join(DEVICES)}, got {name!r}")
    if name == "auto":
        return "cuda" if cuda_available() else "cpu"
    if name == "cuda" and not cuda_available():
        raise DeviceError(f"device: {NO_CUDA}")
    return name


def check_runtime(device: str | None = None, replay: str | None = None, acting: str | None = None,
                  env_workers: int = 0, here: bool = True) -> Runtime:
    """The runtime of the given options, checked: a known device, known placements, a non-negative
    number of env workers; ``DeviceError`` otherwise. With ``here`` (training on this machine) the
    device must be one this machine has and ``auto`` is resolved; without it (jobs on other machines)
    each trainer start checks and resolves it where it runs."""
    if device is not None and not here:
        if device not in DEVICES:
            raise DeviceError(f"device: expected one of {', '.join(DEVICES)}, got {device!r}")
        here_device: str | None = device
    else:
        here_device = None if device is None else resolve_device(device)
    for option, value in (("replay", replay), ("acting", acting)):
        if value is not None and value not in PLACEMENTS:
            raise DeviceError(f"{option}: expected one of {', '.join(PLACEMENTS)}, got {value!r}")
    if isinstance(env_workers, bool) or not isinstance(env_workers, int) or env_workers < 0:
        raise DeviceError(f"env workers: expected a non-negative integer (0: in the training process), got {env_workers!r}")
    return Runtime(device=here_device, replay=replay, acting=acting, env_workers=env_workers)


def for_start(given: Runtime | None, recorded: dict[str, Any] | None) -> Runtime:
    """The runtime a start trains with: each setting ``given`` names, else the one ``recorded`` by the
    run's last start (a resumed run keeps its device, and with it its replay and acting placement),
    else the default. A start that names its device takes the default placements where it names
    none. A recorded ``cuda`` on a machine without CUDA is a ``DeviceError`` that says how to go on."""
    given = given or Runtime()
    recorded = (recorded or {}) if given.device is None else {}
    device = given.device or recorded.get("device") or DEFAULT.device
    if device == "cuda" and given.device is None and not cuda_available():
        raise DeviceError(f"device: the run was trained on cuda and {NO_CUDA}; pass --device cpu to go on on the CPU")
    return replace(given, device=resolve_device(device),
                   replay=given.replay or recorded.get("replay") or DEFAULT.replay,
                   acting=given.acting or recorded.get("acting") or DEFAULT.acting)


def cpu_model() -> str:
    """The CPU's model name (Linux), else what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def device_name(device: str) -> str:
    """The GPU's name on ``cuda``, the CPU's model otherwise."""
    if device.startswith("cuda"):
        return torch.cuda.get_device_name(torch.device(device))
    return cpu_model()


def record(runtime: Runtime) -> dict[str, Any]:
    """What a start's ``starts.jsonl`` line records of its runtime: the settings, the device's name,
    and torch's CUDA build and cuDNN (the library versions are the start's ``versions``)."""
    assert runtime.device is not None
    out: dict[str, Any] = {**asdict(runtime), "device_name": device_name(runtime.device),
                           "torch_cuda": str(torch.version.cuda)}
    if runtime.device.startswith("cuda"):
        out["cudnn"] = str(torch.backends.cudnn.version())
    return out


def recorded_runtime(starts: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The runtime recorded by the last start that recorded one (None: starts from before they did)."""
    for start in reversed(starts):
        if isinstance(start.get("runtime"), dict):
            return start["runtime"]
    return None


def to_device(tensor: torch.Tensor, device: torch.device) -> torch.Tensor:
    """``tensor`` on ``device``: itself where it is there already; a pinned host tensor is copied
    asynchronously (the copy is ordered before every later kernel on the device's stream)."""
    if tensor.device == device:
        return tensor
    return tensor.to(device, non_blocking=tensor.is_pinned())


def host_tensor(shape: tuple[int, ...], dtype: torch.dtype, device: torch.device) -> torch.Tensor:
    """An uninitialised host tensor to gather a batch for ``device`` into: pinned for a GPU (so the copy
    to it is asynchronous; torch's pinned-memory cache reuses the blocks), plain for the CPU."""
    return torch.empty(shape, dtype=dtype, pin_memory=device.type == "cuda")
