"""How far a sweep's processes have trained, and what finishing them needs: what
``asrd sweep --dry-run`` and ``paper/snapshot.sh`` show of each unfinished process.

``read_progress`` reads a process folder's ``metrics.csv`` (written at each checkpoint), so it
tells where the process stood at its last checkpoint, not where its trainer is now.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from asrd import runs


def steps_text(n: int) -> str:
    """A step count in three significant digits with a k, M or G suffix (``3.5M``); below 1,000 as it is."""
    for unit, size in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if n >= size:
            return f"{n / size:.3g}{unit}"
    return str(n)


def hours_text(seconds: float) -> str:
    """A duration in hours with one decimal (``3.5 h``), in minutes below six minutes (``4 min``)."""
    return f"{seconds / 3600:.1f} h" if seconds >= 360 else f"{seconds / 60:.0f} min"


@dataclass(frozen=True)
class Progress:
    """An unfinished process at its last checkpoint: each member's env steps and the process's wall
    time, or, where it has no evaluation row yet, why (``not started``, ``no evaluation yet``, or
    ``unreadable: ...``) and no steps."""

    trained: tuple[int, ...]
    wall_s: float
    reason: str = ""

    def seconds_left(self, steps: int) -> float | None:
        """The wall time its slowest member still needs to reach ``steps`` at its pace so far;
        None where it has not trained or took no measurable time."""
        slowest = min(self.trained, default=0)
        if slowest <= 0 or self.wall_s <= 0:
            return None
        return max(0, steps - slowest) * self.wall_s / slowest


def read_progress(run_dir: Path, members: int) -> Progress:
    """Where the process in ``run_dir`` (of ``members`` members) stood at its last checkpoint."""
    if not (run_dir / "config.yaml").exists():
        return Progress((), 0.0, "not started")
    try:
        rows = runs.read_metrics(run_dir)
    except runs.RunFolderError as err:
        return Progress((), 0.0, f"unreadable: {err}")
    last: dict[int, dict[str, float]] = {}
    for row in rows:
        last[row["member"]] = row
    if not last:
        return Progress((), 0.0, "no evaluation yet")
    trained = tuple(int(last[m]["env_steps"]) if m in last else 0 for m in range(max(members, len(last))))
    return Progress(trained, max(r["wall_time_s"] for r in last.values()))


def progress_row(progress: Progress, steps: int, estimate_s: float | None = None) -> tuple[str, str, str, str]:
    """A process's env steps per member (least to most), the share of the budget its slowest member
    has trained, its wall time, and the wall time its slowest member still needs at its pace so far;
    where it has no pace yet, ``estimate_s`` (marked ``est.``) if given."""
    left_s = progress.seconds_left(steps)
    left = (hours_text(left_s) if left_s is not None else "—" if estimate_s is None
            else f"{hours_text(estimate_s)} (est.)")
    if progress.reason.startswith("unreadable"):
        return progress.reason, "", "", ""
    if not progress.trained:
        return progress.reason, "0 %", "—", left
    low, high = min(progress.trained), max(progress.trained)
    share = f"{100 * low / steps:.0f} %" if steps else "?"
    return f"{steps_text(low)}–{steps_text(high)}", share, f"{progress.wall_s / 3600:.1f} h", left


def process_progress(run_dir: Path, steps: int, members: int) -> tuple[str, str, str, str]:
    """``progress_row`` of the process in ``run_dir``, without an estimate (``paper/snapshot.sh``'s status)."""
    return progress_row(read_progress(run_dir, members), steps)
