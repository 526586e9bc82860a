"""How many processes wait for a file's flock: lets a test hold two processes at one lock and release them together."""

from __future__ import annotations

import os
from pathlib import Path


def waiting_on(lock: Path) -> int:
    """Processes blocked on the flock of ``lock`` (Linux ``/proc/locks`` marks a waiter with '->')."""
    st = os.stat(lock)
    key = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
    return sum(1 for line in Path("/proc/locks").read_text().splitlines() if "->" in line and key in line.split())
