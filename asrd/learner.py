"""Training: the learning burst at the end of each training episode, batched over members.

The original learns once per training episode, for every level: n = int(g · Δ) gradient steps,
where g is ``grad_steps_per_env_step`` and Δ the training env steps since that level's previous
learn call (Δ = 1 on the first call; the fraction is dropped, not carried over). The steps run
only if the level's buffer holds at least ``batch_size`` transitions and the member's total step
count exceeds ``learning_starts``; a skipped call is not made up later.

With K members, member k needs n_k steps per level; step u runs batched for the members with
n_k > u. A member that takes no part keeps its parameters, optimiser state and random stream.

A batch is built where the level's networks live (``BatchedSAC.device``): on the CPU as numpy
arrays the tensors share; for another device gathered on the host into pinned memory and copied
over, or, where the members' replays keep a copy on that device (``ReplayBuffer.keep_on``),
gathered there. In every case each member draws its rows, then its two noise tensors, from its own
stream in that order, and the batch holds the same values.
"""

from __future__ import annotations

import numpy as np
import torch

from asrd.config import LevelConfig
from asrd.device import host_tensor, to_device
from asrd.replay import LowLevelReplay, ReplayBuffer
from asrd.member import Member
from asrd.sac import BatchedSAC


def grad_steps(level: LevelConfig, replay: ReplayBuffer | LowLevelReplay, total_step: int, last_learn_step: int | None) -> int:
    """Number of gradient steps of one level of one member at the end of an episode."""
    delta = 1 if last_learn_step is None else total_step - last_learn_step
    if len(replay) < level.batch_size or total_step <= level.learning_starts:
        return 0
    return int(level.grad_steps_per_env_step * delta)


def _batch(members: list[Member], replay_of, batch_size: int, act_dim: int,
           device: torch.device | None = None) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor]:
    """A batch ``(A, B, ·)`` for the given members on ``device`` (default: the CPU): each samples from
    its own replay with its own stream.

    Each member's rows are written straight into the stacked arrays: first its transitions, then
    the two noise draws (target action, then actor-loss action).
    """
    if (device is not None and device.type != "cpu") or replay_of(members[0]).device is not None:
        return _device_batch(members, replay_of, batch_size, act_dim, torch.device(device or "cpu"))
    a, obs_dim = len(members), replay_of(members[0]).obs_dim
    batch = {"obs": np.empty((a, batch_size, obs_dim), np.float32), "act": np.empty((a, batch_size, act_dim), np.float32),
             "rew": np.empty((a, batch_size), np.float32), "done": np.empty((a, batch_size), np.float32),
             "obs_next": np.empty((a, batch_size, obs_dim), np.float32)}
    noise_next = np.empty((a, batch_size, act_dim), np.float32)
    noise_now = np.empty((a, batch_size, act_dim), np.float32)
    for j, m in enumerate(members):
        replay_of(m).sample(m.rng, {k: v[j] for k, v in batch.items()})
        m.rng.standard_normal(out=noise_next[j], dtype=np.float32)
        m.rng.standard_normal(out=noise_now[j], dtype=np.float32)
    return ({k: torch.from_numpy(v) for k, v in batch.items()}, torch.from_numpy(noise_next),
            torch.from_numpy(noise_now))


def _device_batch(members: list[Member], replay_of, batch_size: int, act_dim: int,
                  device: torch.device) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor]:
    """``_batch`` for a batch on ``device``: the same draws in the same order, gathered on the host into
    (pinned) host tensors and copied over, or gathered on the device where the replays keep a copy there."""
    a, obs_dim = len(members), replay_of(members[0]).obs_dim
    on_device = replay_of(members[0]).device is not None
    shapes = {"obs": (obs_dim,), "act": (act_dim,), "rew": (), "done": (), "obs_next": (obs_dim,)}
    host = {} if on_device else {k: host_tensor((a, batch_size, *s), torch.float32, device) for k, s in shapes.items()}
    noise_next = host_tensor((a, batch_size, act_dim), torch.float32, device)
    noise_now = host_tensor((a, batch_size, act_dim), torch.float32, device)
    arrays = {k: v.numpy() for k, v in host.items()}
    next_np, now_np = noise_next.numpy(), noise_now.numpy()
    gathered: list[dict[str, torch.Tensor]] = []
    for j, m in enumerate(members):
        if on_device:
            gathered.append(replay_of(m).sample_on_device(m.rng, batch_size))
        else:
            replay_of(m).sample(m.rng, {k: v[j] for k, v in arrays.items()})
        m.rng.standard_normal(out=next_np[j], dtype=np.float32)
        m.rng.standard_normal(out=now_np[j], dtype=np.float32)
    if on_device:
        batch = {k: torch.stack([g[k] for g in gathered]) for k in shapes}
    else:
        batch = {k: to_device(v, device) for k, v in host.items()}
    return batch, to_device(noise_next, device), to_device(noise_now, device)


def update_once(members: list[Member], active: np.ndarray, sac: BatchedSAC, level: LevelConfig,
                replay_of) -> list[Member]:
    """One batched SAC step of one level for the members where ``active`` is true; returns those
    whose networks hold a non-finite value after it."""
    stepping = [m for m in members if active[m.index]]
    batch, noise_next, noise_now = _batch(stepping, replay_of, level.batch_size, sac.act_dim, sac.device)
    bad = sac.update_members(np.array([m.index for m in stepping], np.int64), batch, noise_next, noise_now)
    return [members[i] for i in bad]


def burst_sizes(member: Member, top_cfg: LevelConfig, low_cfg: LevelConfig) -> tuple[int, int]:
    """(low, top) gradient steps of a member at the end of a training episode; records the learn call."""
    counts = (grad_steps(low_cfg, member.replay_low, member.total_step, member.last_learn_step),
              grad_steps(top_cfg, member.replay_top, member.total_step, member.last_learn_step))
    member.last_learn_step = member.total_step
    return counts


def learn(members: list[Member], trained: list[bool], top: BatchedSAC, low: BatchedSAC,
          top_cfg: LevelConfig, low_cfg: LevelConfig) -> list[tuple[Member, str]]:
    """The end-of-episode learning burst of every member that trained in this round.

    Member k takes its n_k steps per level; step u of a level runs for the members with n_k > u,
    batched together, so the burst costs Σ n_k member-steps, not K · max n_k. A member whose
    networks turn non-finite takes no further step; it is returned with its level (``"low"`` or
    ``"top"``), in the order found.
    """
    counts = np.zeros((2, len(members)), np.int64)
    for m in members:
        if trained[m.index]:
            counts[:, m.index] = burst_sizes(m, top_cfg, low_cfg)
    diverged: list[tuple[Member, str]] = []
    for level, name, sac, cfg, replay_of in ((0, "low", low, low_cfg, lambda m: m.replay_low),
                                             (1, "top", top, top_cfg, lambda m: m.replay_top)):
        for step in range(int(counts[level].max(initial=0))):
            active = counts[level] > step
            if not active.any():  # the members still stepping diverged
                break
            for m in update_once(members, active, sac, cfg, replay_of):
                diverged.append((m, name))
                counts[:, m.index] = 0
    return diverged
