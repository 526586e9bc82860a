"""A new run from the options of ``asrd train``: its members, and the run folder it trains into
unless one is given.

Every member shares the SRD settings (quantile order, window, ε0 multiplier, goal tolerance
scale) and has its own seed. The default folder is named after the env, the algorithm, the SRD
(``fixed``, or ``q<quantile>-w<window>``), the multiplier and the seeds as they were given, so
that training the same options again resumes the same folder.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

RUNS = Path("runs")


def members(seeds: Sequence[int], quantile: float | tuple[float, ...] | None, window: int, srd_multiplier: float,
            goal_tolerance_scale: float) -> list[dict[str, Any]]:
    """One member per seed with the given SRD settings (one quantile order per norm group: a list)."""
    return [{"seed": s, "quantile": list(quantile) if isinstance(quantile, tuple) else quantile, "window": window,
             "srd_multiplier": srd_multiplier, "goal_tolerance_scale": goal_tolerance_scale} for s in seeds]


def default_folder(env: str, algo: str, quantile: str | None, window: int, srd_multiplier: float,
                   seeds: str) -> Path:
    """``runs/<env>-<algo>-<srd>-m<multiplier>-s<seeds>``: ``env`` with every character but letters,
    digits and ``._-`` made ``_``; ``quantile`` and ``seeds`` as given on the command line (None: fixed SRD)."""
    env_tag = "".join(c if c.isalnum() or c in "._-" else "_" for c in env)
    srd = "fixed" if quantile is None else f"q{quantile}-w{window}"
    return RUNS / f"{env_tag}-{algo}-{srd}-m{srd_multiplier:g}-s{seeds}"
