"""Process-wide settings of a training process, set once by each entry point before a trainer is built.

The entry points are the ``asrd train`` command, a sweep's trainer process
(``asrd.experiments.sweeps.backends.run_process``), the benchmarks and the test suite. The settings:
- one torch thread: a process batches its members into every operation, and a sweep runs one
  process per core; the fixed-seed fingerprints are recorded with one thread;
- glibc's heap keeps freed memory for reuse (``asrd.allocator``).
"""

from __future__ import annotations

import torch

from asrd.allocator import retain_freed_memory


def configure_training_process() -> None:
    """One torch thread and a heap that keeps freed blocks, for this whole process."""
    torch.set_num_threads(1)
    retain_freed_memory()
