"""Who waits for or holds a file's flock: lets a test hold two processes at one lock and release them
together, and see when the processes it killed are gone (the kernel drops a dead process's locks)."""

from __future__ import annotations

import fcntl
import os
import time
from pathlib import Path


def waiting_on(lock: Path) -> int:
    """Processes blocked on the flock of ``lock`` (Linux ``/proc/locks`` marks a waiter with '->')."""
    st = os.stat(lock)
    key = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
    return sum(1 for line in Path("/proc/locks").read_text().splitlines() if "->" in line and key in line.split())


def unlocked(lock: Path) -> bool:
    """Whether no process holds the flock of ``lock`` (taken and dropped again at once if free)."""
    fd = os.open(lock, os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    finally:
        os.close(fd)  # closing drops the lock, if it was taken
    return True


def wait_for(condition, what: str, seconds: float) -> None:
    """Look at ``condition`` until it holds. The deadline only bounds a hang: nothing here depends on
    how long a step takes, and the pause between looks only sets how often it looks."""
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, f"gave up waiting for {what} after {seconds} s"
        time.sleep(0.05)
