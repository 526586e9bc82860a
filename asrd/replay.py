"""Replay memory of one level of one member: named arrays that grow as data arrives.

The original preallocates FIFO buffers sized for the whole run (up to 20 million transitions for
Platforms). Here each field is a numpy array that grows as data arrives (doubling, up to
``capacity``) and then becomes a FIFO ring of ``capacity`` rows. Growing resizes the array in place
(``realloc``, which remaps large blocks instead of copying them), so a buffer never holds two
copies of its data. Sampling is uniform with replacement, as in the original, using the member's
own random generator.

A buffer can also keep a copy of its rows on a torch device (``keep_on``): every write goes to
both, and ``sample_on_device`` gathers a batch there. The row indices are drawn from the member's
stream exactly as ``sample`` draws them, and the batch holds the same values bit for bit.
"""

from __future__ import annotations

import numpy as np
import torch

MIN_CHUNK = 4096


def transition_fields(obs_dim: int, act_dim: int) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
    """The fields of a plain transition row (the top level's): obs, act, rew, done, obs_next, all float32."""
    f32 = np.dtype(np.float32)
    return {"obs": ((obs_dim,), f32), "act": ((act_dim,), f32), "rew": ((), f32), "done": ((), f32),
            "obs_next": ((obs_dim,), f32)}


def _to_numpy(rows: np.ndarray | torch.Tensor) -> np.ndarray:
    """A new array owning a copy of ``rows`` (a tensor from a checkpoint, or an array from an older one)."""
    return (rows.numpy() if isinstance(rows, torch.Tensor) else np.asarray(rows)).copy()


class ReplayBuffer:
    """FIFO replay with fields ``name -> (shape, dtype)``; all fields share the row index."""

    def __init__(self, capacity: int, fields: dict[str, tuple[tuple[int, ...], np.dtype]]) -> None:
        self.capacity = int(capacity)
        self.fields = dict(fields)
        self.data = {k: np.zeros((0, *shape), dtype) for k, (shape, dtype) in self.fields.items()}
        self.size = 0    # rows holding data
        self.cursor = 0  # next row to write once the ring is full
        self.device: torch.device | None = None  # where a copy of the rows lives (None: host only)
        self.device_data: dict[str, torch.Tensor] = {}

    def __len__(self) -> int:
        return self.size

    @property
    def obs_dim(self) -> int:
        return int(np.prod(self.fields["obs"][0]))

    def _grow(self, needed: int) -> None:
        allocated = len(next(iter(self.data.values())))
        if needed <= allocated:
            return
        new = min(self.capacity, max(needed, 2 * allocated, MIN_CHUNK))
        for arr in self.data.values():
            arr.resize((new, *arr.shape[1:]), refcheck=False)  # in place; new rows are zero
        for k, t in self.device_data.items():
            grown = t.new_zeros((new, *t.shape[1:]))
            grown[: len(t)] = t
            self.device_data[k] = grown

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
            self._copy_rows(slice(self.size, self.size + take))
            self.size += take
            self.cursor = self.size % self.capacity
            rows = {k: v[take:] for k, v in rows.items()}
            n -= take
        if n:
            idx = (self.cursor + np.arange(n)) % self.capacity
            for k in self.fields:
                self.data[k][idx] = rows[k]
            self._copy_rows(idx)
            self.cursor = int((self.cursor + n) % self.capacity)

    def keep_on(self, device: torch.device) -> None:
        """From now on, also keep a copy of the rows on ``device`` (the rows held now are copied)."""
        self.device = torch.device(device)
        self.device_data = {k: torch.from_numpy(v).to(self.device, copy=True) for k, v in self.data.items()}

    def _copy_rows(self, rows: slice | np.ndarray) -> None:
        """Write the host rows ``rows`` (just written) into the device copy, if there is one."""
        if self.device is None:
            return
        at = rows if isinstance(rows, slice) else torch.from_numpy(rows).to(self.device)
        for k, t in self.device_data.items():
            t[at] = torch.from_numpy(np.ascontiguousarray(self.data[k][rows])).to(self.device)

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` row indices, uniform with replacement, from ``rng`` (the draw ``sample`` makes)."""
        return rng.integers(0, self.size, size=n)

    def gather(self, idx: np.ndarray) -> dict[str, torch.Tensor]:
        """The rows ``idx`` of every field, from the device copy (``keep_on``)."""
        at = torch.from_numpy(np.asarray(idx, np.int64)).to(self.device)
        return {k: t.index_select(0, at) for k, t in self.device_data.items()}

    def sample_on_device(self, rng: np.random.Generator, n: int) -> dict[str, torch.Tensor]:
        """``sample`` of ``n`` rows gathered on the device copy: the same draw, the same values."""
        return self.gather(self.draw(rng, n))

    def sample(self, rng: np.random.Generator, out: dict[str, np.ndarray]) -> None:
        """Uniform with replacement, as the original, into ``out`` (arrays of the batch's shapes)."""
        idx = self.draw(rng, len(out["obs"]))
        for k, v in self.data.items():
            np.take(v, idx, axis=0, out=out[k])

    def take(self, idx: np.ndarray) -> dict[str, np.ndarray]:
        """The rows ``idx`` of every field."""
        return {k: v[idx] for k, v in self.data.items()}

    def nbytes(self) -> int:
        return sum(v.nbytes for v in self.data.values())

    def state_dict(self) -> dict:
        """The rows holding data, as tensors that share this buffer's memory (no copy): a
        checkpoint written from it needs no second copy of the replay (``torch.save`` of numpy
        arrays would hold several). Serialise it before the buffer changes."""
        return {"data": {k: torch.from_numpy(v[: self.size]) for k, v in self.data.items()},
                "size": self.size, "cursor": self.cursor}

    def load_state_dict(self, state: dict) -> None:
        """Copy the rows in; each loaded array leaves ``state`` as it is copied, so a resume holds
        at most one array twice."""
        self.size = int(state["size"])
        self.cursor = int(state["cursor"])
        self.data = {k: _to_numpy(state["data"].pop(k)) for k in self.fields}
        if self.device is not None:
            self.keep_on(self.device)


class LowLevelReplay:
    """Compact replay of the low level: each partial observation is stored once.

    A low-level transition's observation is ``[time_left,] subgoal, partial_obs`` and its next
    observation the same with the next partial observation and, in HiTS, one step less time
    (``time_left − 2/Δt_max`` in normalised units, for originals and timed-HER copies alike). So
    the partial observations of a subgoal episode (n + 1 rows) go into a table once, and each
    transition keeps only its table row, goal, time, action, reward and done flag. For Platforms
    HiTS (20 million transitions at the original budget) this needs about 0.9 GB instead of 3.1 GB.

    The table only grows; with the original buffer sizes the transition FIFO never wraps, so no
    row is ever orphaned.
    """

    def __init__(self, capacity: int, partial_dim: int, goal_dim: int, act_dim: int,
                 delta_t_max: float | None = None) -> None:
        self.timed = delta_t_max is not None
        self.time_step = 2.0 / delta_t_max if delta_t_max else 0.0
        self.goal_dim = goal_dim
        self.table = ReplayBuffer(2**31 - 1, {"obs": ((partial_dim,), np.dtype(np.float32))})
        fields = {"row": ((), np.dtype(np.int32)), "goal": ((goal_dim,), np.dtype(np.float32)),
                  "act": ((act_dim,), np.dtype(np.float32)), "rew": ((), np.dtype(np.int8)),
                  "done": ((), np.dtype(np.uint8))}
        if self.timed:
            fields["time"] = ((), np.dtype(np.float32))
        self.transitions = ReplayBuffer(capacity, fields)

    def __len__(self) -> int:
        return len(self.transitions)

    @property
    def obs_dim(self) -> int:
        """``[time_left,] goal, partial_obs``."""
        return int(self.timed) + self.goal_dim + self.table.obs_dim

    @property
    def data(self) -> dict[str, np.ndarray]:
        return {**self.transitions.data, "table": self.table.data["obs"]}

    @property
    def device(self) -> torch.device | None:
        """Where a copy of the rows lives (``keep_on``); None: the host only."""
        return self.transitions.device

    def add_episode(self, partial_obs: np.ndarray, transitions: dict[str, np.ndarray]) -> None:
        """Store one subgoal episode: its n + 1 partial observations and its transitions.

        ``transitions`` is the output of the low-level relabeling (``obs`` laid out as
        ``[time,] goal, partial``, plus ``src``, the index of each transition's source step).
        """
        base = len(self.table)
        self.table.add({"obs": np.asarray(partial_obs, np.float32)})
        offset = 1 if self.timed else 0
        rows = {"row": (base + transitions["src"]).astype(np.int32),
                "goal": transitions["obs"][:, offset: offset + self.goal_dim],
                "act": transitions["act"], "rew": transitions["rew"].astype(np.int8),
                "done": transitions["done"].astype(np.uint8)}
        if self.timed:
            rows["time"] = transitions["obs"][:, 0]
        self.transitions.add(rows)

    def keep_on(self, device: torch.device) -> None:
        """Also keep a copy of the table and the transitions on ``device`` (``ReplayBuffer.keep_on``)."""
        self.table.keep_on(device)
        self.transitions.keep_on(device)

    def sample(self, rng: np.random.Generator, out: dict[str, np.ndarray]) -> None:
        """Uniform with replacement, as the original, into ``out`` (float32 arrays of the batch's
        shapes); the observations are reassembled as ``take`` does."""
        idx = self.transitions.draw(rng, len(out["obs"]))
        data, table = self.transitions.data, self.table.data["obs"]
        rows = data["row"][idx]
        obs, obs_next = out["obs"], out["obs_next"]
        start = 1 if self.timed else 0
        goal_end = start + self.goal_dim
        obs[:, start:goal_end] = data["goal"][idx]
        obs_next[:, start:goal_end] = obs[:, start:goal_end]
        obs[:, goal_end:] = table[rows]
        obs_next[:, goal_end:] = table[rows + 1]
        if self.timed:
            time = data["time"][idx]
            obs[:, 0] = time
            obs_next[:, 0] = time - np.float32(self.time_step)
        np.take(data["act"], idx, axis=0, out=out["act"])
        out["rew"][:] = data["rew"][idx]
        out["done"][:] = data["done"][idx]

    def sample_on_device(self, rng: np.random.Generator, n: int) -> dict[str, torch.Tensor]:
        """``sample`` of ``n`` transitions gathered and reassembled on the device copy (``keep_on``):
        the same draw and the same float32 values as ``sample``."""
        t = self.transitions.gather(self.transitions.draw(rng, n))
        table = self.table.device_data["obs"]
        rows = t["row"].long()
        now, nxt = table.index_select(0, rows), table.index_select(0, rows + 1)
        parts_now, parts_next = [t["goal"], now], [t["goal"], nxt]
        if self.timed:
            time = t["time"][:, None]
            parts_now.insert(0, time)
            step = torch.tensor(np.float32(self.time_step), device=time.device)  # float32 - float32, as in sample
            parts_next.insert(0, time - step)
        return {"obs": torch.cat(parts_now, dim=1), "act": t["act"], "rew": t["rew"].float(),
                "done": t["done"].float(), "obs_next": torch.cat(parts_next, dim=1)}

    def take(self, idx: np.ndarray) -> dict[str, np.ndarray]:
        """The transitions ``idx`` with their observations reassembled."""
        t = self.transitions.take(idx)
        table = self.table.data["obs"]
        now, nxt = table[t["row"]], table[t["row"] + 1]
        parts_now, parts_next = [t["goal"], now], [t["goal"], nxt]
        if self.timed:
            time = t["time"][:, None]
            parts_now.insert(0, time)
            parts_next.insert(0, (time - np.float32(self.time_step)).astype(np.float32))
        return {"obs": np.concatenate(parts_now, axis=1), "act": t["act"], "rew": t["rew"].astype(np.float32),
                "done": t["done"].astype(np.float32), "obs_next": np.concatenate(parts_next, axis=1)}

    def state_dict(self) -> dict:
        return {"table": self.table.state_dict(), "transitions": self.transitions.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        self.table.load_state_dict(state["table"])
        self.transitions.load_state_dict(state["transitions"])
