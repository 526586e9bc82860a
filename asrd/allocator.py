"""Keeping freed memory inside the training process (glibc's malloc only).

A gradient step allocates and frees activation tensors of a few MB each. By default glibc serves
blocks that large with fresh ``mmap`` calls and returns freed heap tops to the OS, so every step
pays page faults on memory it used a moment ago: with 25 members and 1024-sample batches, about
17 % of the step's time on a 2-core Xeon. Raising the mmap threshold to its maximum (32 MiB) and
the trim threshold to 512 MiB lets the heap keep and reuse those blocks. Blocks above 32 MiB (the
replay buffers) are still mapped on their own.
"""

from __future__ import annotations

import ctypes
import ctypes.util

M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD_BYTES = 32 << 20
TRIM_THRESHOLD_BYTES = 512 << 20


def retain_freed_memory() -> bool:
    """Apply the thresholds to this process; False where the C library has no ``mallopt``."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
