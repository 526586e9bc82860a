"""How far a sweep's processes have trained, as text: what ``asrd sweep --dry-run`` and
``paper/snapshot.sh`` show of each unfinished process.

``process_progress`` reads a process folder's ``metrics.csv`` (written at each checkpoint), so it
tells where the process stood at its last checkpoint, not where its trainer is now.
"""

from __future__ import annotations

from pathlib import Path

from asrd import runs


def steps_text(n: int) -> str:
    """A step count in three significant digits with a k, M or G suffix (``3.5M``); below 1,000 as it is."""
    for unit, size in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if n >= size:
            return f"{n / size:.3g}{unit}"
    return str(n)


def process_progress(run_dir: Path, steps: int, members: int) -> tuple[str, str, str, str]:
    """An unfinished process's env steps per member (least to most), the share of the budget its
    slowest member has trained, its wall time, and the wall time its slowest member still needs at
    its pace so far, from its ``metrics.csv``."""
    if not (run_dir / "config.yaml").exists():
        return "not started", "0 %", "—", "—"
    try:
        rows = runs.read_metrics(run_dir)
    except runs.RunFolderError as err:
        return f"unreadable: {err}", "", "", ""
    last: dict[int, dict[str, float]] = {}
    for row in rows:
        last[row["member"]] = row
    if not last:
        return "no evaluation yet", "0 %", "—", "—"
    trained = [int(last[m]["env_steps"]) if m in last else 0 for m in range(max(members, len(last)))]
    share = f"{100 * min(trained) / steps:.0f} %" if steps else "?"
    wall = max(r["wall_time_s"] for r in last.values())
    left = f"{(steps - min(trained)) * wall / min(trained) / 3600:.1f} h" if min(trained) > 0 and wall > 0 else "—"
    return f"{steps_text(min(trained))}–{steps_text(max(trained))}", share, f"{wall / 3600:.1f} h", left
