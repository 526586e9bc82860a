"""Replay memory of one level of one member: named arrays that grow as data arrives.

The original preallocates FIFO buffers sized for the whole run (up to 20 million transitions for
Platforms). Here each field is a numpy array that grows in chunks (doubling, up to ``capacity``)
and then becomes a FIFO ring of ``capacity`` rows. Sampling is uniform with replacement, as in
the original, using the member's own random generator.
"""

from __future__ import annotations

import numpy as np

MIN_CHUNK = 4096


class ReplayBuffer:
    """FIFO replay with fields ``name -> (shape, dtype)``; all fields share the row index."""

    def __init__(self, capacity: int, fields: dict[str, tuple[tuple[int, ...], np.dtype]]) -> None:
        self.capacity = int(capacity)
        self.fields = dict(fields)
        self.data = {k: np.zeros((0, *shape), dtype) for k, (shape, dtype) in self.fields.items()}
        self.size = 0    # rows holding data
        self.cursor = 0  # next row to write once the ring is full

    def __len__(self) -> int:
        return self.size

    def _grow(self, needed: int) -> None:
        allocated = len(next(iter(self.data.values())))
        if needed <= allocated:
            return
        new = min(self.capacity, max(needed, 2 * allocated, MIN_CHUNK))
        for k, arr in self.data.items():
            grown = np.zeros((new, *arr.shape[1:]), arr.dtype)
            grown[: self.size] = arr[: self.size]
            self.data[k] = grown

    def add(self, rows: dict[str, np.ndarray]) -> None:
        """Append rows (every field with the same leading length); the oldest rows go first when full."""
        n = len(rows[next(iter(self.fields))])
        if n == 0:
            return
        if n > self.capacity:
            rows = {k: v[-self.capacity:] for k, v in rows.items()}
            n = self.capacity
        if self.size < self.capacity:
            take = min(n, self.capacity - self.size)
            self._grow(self.size + take)
            for k in self.fields:
                self.data[k][self.size: self.size + take] = rows[k][:take]
            self.size += take
            self.cursor = self.size % self.capacity
            rows = {k: v[take:] for k, v in rows.items()}
            n -= take
        if n:
            idx = (self.cursor + np.arange(n)) % self.capacity
            for k in self.fields:
                self.data[k][idx] = rows[k]
            self.cursor = int((self.cursor + n) % self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> dict[str, np.ndarray]:
        idx = rng.integers(0, self.size, size=batch_size)
        return {k: v[idx] for k, v in self.data.items()}

    def nbytes(self) -> int:
        return sum(v.nbytes for v in self.data.values())

    def state_dict(self) -> dict:
        return {"data": {k: v[: self.size].copy() for k, v in self.data.items()},
                "size": self.size, "cursor": self.cursor}

    def load_state_dict(self, state: dict) -> None:
        self.size = int(state["size"])
        self.cursor = int(state["cursor"])
        self.data = {k: np.asarray(state["data"][k]).copy() for k in self.fields}
