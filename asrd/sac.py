"""Batched SAC over members: acting and the gradient step, with a per-member Adam.

It reproduces the SAC the original runs used:
- twin critics on concat(obs, normalised action), a ReLU MLP each, optionally wrapped in
  LogSigmoid (``force_negative``: Q = −softplus(−z) < 0, no lower bound);
- an actor with the same body and two heads: μ clamped to [−3, 3], σ = exp(·) clamped to
  [1e−3, 6] (``sigma_of``: the pre-activation is first capped a little above log 6, which leaves
  every σ the original computes bit for bit and keeps σ and its gradient finite where the
  original's exp overflows float32 and its gradient turns NaN); a = tanh(x), x ~ N(μ, σ), log π = Σ log N(x; μ, σ) − Σ log(1 − tanh²x + ε_f32);
- one gradient step: target y = r + γ(1 − done)(min Q′(s′, a′) − α log π(a′|s′)) with a sampled
  a′ from the current actor (there is no target actor); critic MSE (no ½); actor loss
  α log π − min Q with the just-updated critics; then the α loss if α is tuned (α₀ = exp(log α₀));
  then a Polyak update of the target critics with τ, once per gradient step;
- evaluation acts with tanh(μ).

The batched step must equal ``asrd.sac_reference.step``, the same SAC step for one member written
plainly with autograd, member by member within float32 rounding; tests/test_sac.py checks it, and
checks the hand-written gradients here against autograd gradient by gradient.

All networks of all members live in flat ``(M, P)`` parameter tensors (critics: M = 2K, the two
critics of member k in rows 2k and 2k+1), and Adam runs on them row by row. Each member's loss is
its own batch mean and its gradient involves only its own rows, so members stay independent. A
step for a subset of the members gathers their rows, steps them and writes them back: the others'
parameters *and* optimiser state are never touched, and the step costs only what the active
members need. After each step, ``nonfinite`` names the members whose values are no longer finite
(the learner stops them).

All tensors live on one torch device (``asrd.device``; the CPU by default). The parameters are
drawn on the CPU from each member's generator and then moved, so a member starts from the same
parameters on every device, and a checkpoint (``state_dict``) holds CPU tensors, so a run resumes
on any device. On the CPU every operation is the one it was before devices existed.

Each step also adds, per member, what the learner diagnostics report (``LEARNER_STATS``): the α it
used, the mean Q(s, a) of both critics on the batch, the mean target y, the mean squared TD error
and the mean log π(ã|s) of the actor-loss actions. ``take_stats`` returns their means over the
steps since the last call. They are read from values the step computes anyway and change nothing
it computes.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F

from asrd.config import LevelConfig
from asrd.nets import init_mlp, mlp_backward, mlp_forward, mlp_forward_cached, mlp_forward_numpy

MU_CLAMP = 3.0
SIGMA_MIN, SIGMA_MAX = 1e-3, 6.0
# σ's pre-activation is capped here before exp: e^LOG_SIGMA_CAP ≈ 16.3 > SIGMA_MAX, so the clamp that
# follows gives SIGMA_MAX wherever the cap acts, as it does after an uncapped exp
LOG_SIGMA_CAP = math.log(SIGMA_MAX) + 1.0
TANH_EPS = float(np.finfo(np.float32).eps)
LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)
# per member, summed over gradient steps: α used, mean Q(s, a), mean target y, mean (Q − y)², mean log π(ã|s)
LEARNER_STATS = ("alpha", "q", "target", "td_sq", "log_prob")


ROW_ALIGN = 64


class FlatParams:
    """The parameters of M batched networks as one tensor ``(M, P)`` and shaped views of it.

    P is padded with zeros to a multiple of ``ROW_ALIGN`` floats. Elementwise CPU kernels treat
    the last partial vector of a tensor differently (a scalar tail loop, without fused multiply-add),
    so without the padding a member's last parameters would round differently depending on how many
    members share the tensor. With it, every member's row is computed the same way for any K.

    The views (and the transposed weights the backward pass needs) are made once per tensor: a
    gradient step then spends no operations on slicing.
    """

    def __init__(self, tensors: Sequence[torch.Tensor], device: torch.device | None = None) -> None:
        self.shapes = [tuple(t.shape[1:]) for t in tensors]
        self.sizes = [int(np.prod(s)) for s in self.shapes]
        m = tensors[0].shape[0]
        self.pad = -sum(self.sizes) % ROW_ALIGN
        parts = [t.reshape(m, -1) for t in tensors] + [torch.zeros(m, self.pad)]
        self.flat = torch.cat(parts, dim=1).contiguous()
        if device is not None:
            self.flat = self.flat.to(device)  # the same tensor where it is there already
        self._cache: dict[int, tuple[torch.Tensor, list[torch.Tensor], list[torch.Tensor]]] = {}

    def flatten_grads(self, grads: Sequence[torch.Tensor]) -> torch.Tensor:
        """Per-parameter gradients ``(M, size_i)`` -> one ``(M, P)`` gradient, zero on the padding."""
        return torch.cat([*grads, grads[0].new_zeros(grads[0].shape[0], self.pad)], dim=1)

    def with_flat(self, flat: torch.Tensor) -> "FlatParams":
        """The same layout over another ``(M', P)`` tensor (e.g. a subset of the members)."""
        other = object.__new__(FlatParams)
        other.shapes, other.sizes, other.pad, other.flat = self.shapes, self.sizes, self.pad, flat
        other._cache = {}
        return other

    def _views_of(self, src: torch.Tensor) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        hit = self._cache.get(id(src))
        if hit is not None and hit[0] is src:
            return hit[1], hit[2]
        views, start = [], 0
        for shape, size in zip(self.shapes, self.sizes):
            views.append(src[:, start:start + size].view(src.shape[0], *shape))
            start += size
        weights_t = [w.transpose(1, 2) for w in views[0::2]]
        if len(self._cache) > 4:
            self._cache.clear()
        self._cache[id(src)] = (src, views, weights_t)
        return views, weights_t

    def views(self, source: torch.Tensor | None = None) -> list[torch.Tensor]:
        """``[W0, b0, W1, b1, ...]`` as views of ``source`` (default: this object's own tensor)."""
        return self._views_of(self.flat if source is None else source)[0]

    def transposed_weights(self, source: torch.Tensor | None = None) -> list[torch.Tensor]:
        """``[W0ᵀ, W1ᵀ, ...]`` as views of ``source`` (default: this object's own tensor)."""
        return self._views_of(self.flat if source is None else source)[1]


class RowAdam:
    """Adam (PyTorch's formula, default betas and eps) on a ``(M, P)`` tensor, with a step count per row.

    Every row is one member's network. A step updates all rows; ``rows`` and ``set_rows`` let a
    subset of the members step on its own (their state is gathered, stepped and written back), so
    the rows of the other members, parameters and moments alike, are never touched.
    """

    def __init__(self, param: torch.Tensor, lr: float, betas: tuple[float, float] = (0.9, 0.999),
                 eps: float = 1e-8) -> None:
        self.param = param
        self.lr, self.b1, self.b2, self.eps = lr, betas[0], betas[1], eps
        self.m = torch.zeros_like(param)
        self.v = torch.zeros_like(param)
        self.step_count = torch.zeros(param.shape[0], 1, dtype=torch.float64, device=param.device)

    @torch.no_grad()
    def step(self, grad: torch.Tensor) -> None:
        """θ ← θ − lr/(1 − β1ᵗ) · m / (√v / √(1 − β2ᵗ) + ε), with t counted per row."""
        self.step_count += 1.0
        step_size = (self.lr / (1 - self.b1 ** self.step_count)).float()
        bc2_sqrt = (1 - self.b2 ** self.step_count).sqrt_().float()
        self.m.lerp_(grad, 1 - self.b1)
        self.v.mul_(self.b2).addcmul_(grad, grad, value=1 - self.b2)
        denom = self.v.sqrt().div_(bc2_sqrt).add_(self.eps)
        self.param.addcdiv_(self.m * step_size, denom, value=-1.0)

    def rows(self, idx: torch.Tensor, param: torch.Tensor) -> "RowAdam":
        """An optimiser over ``param`` (the rows ``idx`` of this one's parameter) with those rows' state."""
        other = RowAdam.__new__(RowAdam)
        other.param, other.lr, other.b1, other.b2, other.eps = param, self.lr, self.b1, self.b2, self.eps
        other.m, other.v, other.step_count = self.m[idx], self.v[idx], self.step_count[idx]
        return other

    def set_rows(self, idx: torch.Tensor, other: "RowAdam") -> None:
        self.param[idx] = other.param
        self.m[idx], self.v[idx], self.step_count[idx] = other.m, other.v, other.step_count

    def state_dict(self) -> dict:
        """The moments and step counts as CPU tensors."""
        return {"m": self.m.clone().cpu(), "v": self.v.clone().cpu(), "step": self.step_count.clone().cpu()}

    def load_state_dict(self, state: dict) -> None:
        device = self.param.device
        self.m, self.v = state["m"].clone().to(device), state["v"].clone().to(device)
        self.step_count = state["step"].clone().to(device)


ACTING = ("host", "device")


class BatchedSAC:
    """SAC for one level of K members. Inputs are ``(K, B, ·)`` float32 tensors on ``device``.

    ``device`` is where every tensor lives (default: the CPU). ``acting`` is how ``act`` computes:
    ``host`` from a numpy copy of the actors, ``device`` in one torch forward pass of all members on
    the device (see ``asrd.device`` for which is the default and why).
    """

    def __init__(self, n_members: int, obs_dim: int, act_dim: int, cfg: LevelConfig,
                 generators: Sequence[torch.Generator], device: torch.device | None = None,
                 acting: str = "host") -> None:
        if acting not in ACTING:
            raise ValueError(f"acting: expected one of {ACTING}, got {acting!r}")
        self.k, self.obs_dim, self.act_dim, self.cfg = n_members, obs_dim, act_dim, cfg
        self.device = torch.device("cpu") if device is None else torch.device(device)
        self.acting = acting
        dev = self.device
        hidden = list(cfg.hidden)
        self.actor = FlatParams(init_mlp(generators, [obs_dim, *hidden, 2 * act_dim]), dev)
        critic_gens = [g for g in generators for _ in range(2)]
        self.critic = FlatParams(init_mlp(critic_gens, [obs_dim + act_dim, *hidden, 1]), dev)
        self.critic_target = self.critic.flat.detach().clone()
        self.actor_opt = RowAdam(self.actor.flat, cfg.lr)
        self.critic_opt = RowAdam(self.critic.flat, cfg.lr)
        if isinstance(cfg.alpha, tuple):
            target, log_alpha0, alpha_lr = cfg.alpha  # type: ignore[misc]
            self.target_entropy = float(target)
            self.log_alpha = torch.full((n_members, 1), float(log_alpha0), device=dev)
            self.alpha_opt: RowAdam | None = RowAdam(self.log_alpha, float(alpha_lr))
            self.alpha = self.log_alpha.exp()
        else:
            self.log_alpha = torch.full((n_members, 1), math.log(max(float(cfg.alpha), 1e-300)), device=dev)
            self.alpha_opt = None
            self.alpha = torch.full((n_members, 1), float(cfg.alpha), device=dev)
        self.stat_sums = torch.zeros(n_members, len(LEARNER_STATS), dtype=torch.float64, device=dev)
        self.stat_steps = torch.zeros(n_members, dtype=torch.int64, device=dev)
        self._numpy_actor: list[np.ndarray] | None = None

    # ----- forward passes -----

    @staticmethod
    def sigma_exp(s: torch.Tensor) -> torch.Tensor:
        """exp(s) with s capped at ``LOG_SIGMA_CAP``: equal to exp(s) bit for bit where s ≤ the cap; above
        it, a finite number above SIGMA_MAX where exp(s) may be inf (from s > 88.7 in float32)."""
        return s.clamp(max=LOG_SIGMA_CAP).exp()

    def _actor_dist(self, obs: torch.Tensor, params: list[torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        out = mlp_forward(params, obs)
        mu, s = out[..., : self.act_dim], out[..., self.act_dim:]
        return mu.clamp(-MU_CLAMP, MU_CLAMP), self.sigma_exp(s).clamp(SIGMA_MIN, SIGMA_MAX)

    def _sample(self, obs: torch.Tensor, noise: torch.Tensor, params: list[torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        mu, sigma = self._actor_dist(obs, params)
        x = mu + sigma * noise
        a = torch.tanh(x)
        log_prob = (-0.5 * noise * noise - sigma.log() - LOG_SQRT_2PI).sum(-1)
        log_prob = log_prob - torch.log(1 - a * a + TANH_EPS).sum(-1)
        return a.clamp(-1.0, 1.0), log_prob

    def _critic_input(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        """concat(obs, action) for both critics of every member: ``(K, B, ·)`` -> ``(2K, B, ·)``."""
        x = torch.cat([obs, act], dim=-1)
        return x.unsqueeze(1).expand(self.k, 2, *x.shape[1:]).reshape(2 * self.k, *x.shape[1:])

    def _q(self, obs: torch.Tensor, act: torch.Tensor, params: list[torch.Tensor]) -> torch.Tensor:
        """Both critics: ``(K, B, ·)`` -> ``(K, 2, B)``."""
        q = mlp_forward(params, self._critic_input(obs, act)).squeeze(-1)
        if self.cfg.force_negative:
            q = F.logsigmoid(q)
        return q.view(self.k, 2, -1)

    # ----- acting -----

    def numpy_actor(self) -> list[np.ndarray]:
        """The actors' parameters as numpy arrays on the host, copied once after each change."""
        if self._numpy_actor is None:
            self._numpy_actor = [p.detach().cpu().numpy().copy() for p in self.actor.views()]
        return self._numpy_actor

    def act(self, obs: np.ndarray, noise: np.ndarray | None) -> np.ndarray:
        """Normalised actions ``(K, act_dim)`` for observations ``(K, obs_dim)``.

        ``noise`` is standard normal ``(K, act_dim)`` for the stochastic policy, or None for the
        deterministic tanh(μ). Rows of members that do not act may hold anything.
        """
        if self.acting == "device":
            return self._act_on_device(obs, noise)
        out = mlp_forward_numpy(self.numpy_actor(), np.asarray(obs, np.float32)[:, None, :])[:, 0, :]
        mu = np.clip(out[:, : self.act_dim], -MU_CLAMP, MU_CLAMP)
        if noise is None:
            return np.tanh(mu)
        sigma = np.clip(np.exp(np.minimum(out[:, self.act_dim:], np.float32(LOG_SIGMA_CAP))), SIGMA_MIN, SIGMA_MAX)
        return np.clip(np.tanh(mu + sigma * np.asarray(noise, np.float32)), -1.0, 1.0)

    @torch.no_grad()
    def _act_on_device(self, obs: np.ndarray, noise: np.ndarray | None) -> np.ndarray:
        """``act`` as one torch forward pass of all members on the device, with the same clamps."""
        x = torch.from_numpy(np.ascontiguousarray(obs, np.float32)).to(self.device)[:, None, :]
        out = mlp_forward(self.actor.views(), x)[:, 0, :]
        mu = out[:, : self.act_dim].clamp(-MU_CLAMP, MU_CLAMP)
        if noise is None:
            return torch.tanh(mu).cpu().numpy()
        sigma = self.sigma_exp(out[:, self.act_dim:]).clamp(SIGMA_MIN, SIGMA_MAX)
        eps = torch.from_numpy(np.ascontiguousarray(noise, np.float32)).to(self.device)
        return torch.tanh(mu + sigma * eps).clamp(-1.0, 1.0).cpu().numpy()

    # ----- learning -----

    def update(self, batch: dict[str, torch.Tensor], noise_next: torch.Tensor, noise_now: torch.Tensor,
               mask: np.ndarray) -> None:
        """One SAC gradient step for the members where ``mask`` is true.

        ``batch`` holds ``obs``, ``act``, ``rew``, ``done``, ``obs_next`` as ``(K, B, ·)`` tensors;
        the two noise tensors are standard normal ``(K, B, act_dim)``. When only some members take
        part, their rows are gathered, stepped as a smaller batch and written back, so the step
        costs what the active members need and the others' state is never touched.
        """
        mask = np.asarray(mask, bool)
        if mask.all():
            self._step(batch, noise_next, noise_now)
            return
        idx = np.flatnonzero(mask)
        self.update_members(idx, {k: v[idx] for k, v in batch.items()}, noise_next[idx], noise_now[idx])

    def update_members(self, members: np.ndarray, batch: dict[str, torch.Tensor], noise_next: torch.Tensor,
                       noise_now: torch.Tensor) -> np.ndarray:
        """``update`` for the members ``members`` (sorted indices), with batch rows for those members only.

        Returns the members among ``members`` that hold a non-finite value after the step (see
        ``nonfinite``).
        """
        if len(members) == 0:
            return np.zeros(0, np.int64)
        if len(members) == self.k:
            self._step(batch, noise_next, noise_now)
            return members[self.nonfinite()]
        idx = torch.as_tensor(members).to(self.device)
        sub = self.rows(idx)
        sub._step(batch, noise_next, noise_now)
        self.set_rows(idx, sub)
        self._numpy_actor = None
        return members[sub.nonfinite()]

    def nonfinite(self) -> np.ndarray:
        """The members (rows of this batch) whose actor, critics, log α or Adam second moments hold a NaN or ±inf.

        A non-finite loss shows here at the step where it appears: its gradient makes the second
        moments, and through them the parameters, non-finite. The common case costs one sum per
        tensor (a sum is finite only if every term is, or where finite terms overflow, which only
        a diverged member's do); the members are told apart only when a sum is not finite.
        """
        tensors = (self.actor.flat, self.actor_opt.v, self.critic.flat, self.critic_opt.v, self.log_alpha)
        if self.device.type == "cpu":
            if math.isfinite(sum(float(np.add.reduce(t.numpy(), axis=None)) for t in tensors)):
                return np.zeros(0, np.int64)
        elif bool(torch.isfinite(torch.stack([t.sum() for t in tensors]).sum()).item()):  # one synchronisation
            return np.zeros(0, np.int64)
        rows = torch.cat([t.reshape(self.k, -1) for t in tensors], dim=1)  # critic rows 2k, 2k + 1: member k
        return np.flatnonzero(~torch.isfinite(rows.sum(dim=1)).cpu().numpy())

    def clear_members(self, members: np.ndarray) -> None:
        """Set the network rows and optimiser state of ``members`` to zero (a stopped member's)."""
        idx = torch.as_tensor(members, dtype=torch.int64).to(self.device)
        idx2 = self._critic_rows(idx)
        with torch.no_grad():
            for tensor, rows in ((self.actor.flat, idx), (self.critic.flat, idx2), (self.critic_target, idx2),
                                 (self.log_alpha, idx)):
                tensor[rows] = 0.0
        for opt, rows in ((self.actor_opt, idx), (self.critic_opt, idx2), (self.alpha_opt, idx)):
            if opt is not None:
                opt.m[rows], opt.v[rows], opt.step_count[rows] = 0.0, 0.0, 0.0
        if self.alpha_opt is not None:
            self.alpha = self.log_alpha.exp()
        self.stat_sums[idx], self.stat_steps[idx] = 0.0, 0
        self._numpy_actor = None

    @staticmethod
    def _critic_rows(idx: torch.Tensor) -> torch.Tensor:
        """The critic rows (2k, 2k + 1) of the members ``idx``."""
        return torch.stack([2 * idx, 2 * idx + 1], dim=1).reshape(-1)

    def rows(self, idx: torch.Tensor) -> "BatchedSAC":
        """A BatchedSAC over the members ``idx`` (copies of their parameters and optimiser state)."""
        idx2 = self._critic_rows(idx)
        sub = object.__new__(BatchedSAC)
        sub.__dict__.update(self.__dict__)
        sub.k = len(idx)
        sub.actor = self.actor.with_flat(self.actor.flat[idx])
        sub.critic = self.critic.with_flat(self.critic.flat[idx2])
        sub.critic_target = self.critic_target[idx2]
        sub.actor_opt = self.actor_opt.rows(idx, sub.actor.flat)
        sub.critic_opt = self.critic_opt.rows(idx2, sub.critic.flat)
        sub.log_alpha = self.log_alpha[idx]
        sub.alpha = self.alpha[idx]
        sub.alpha_opt = None if self.alpha_opt is None else self.alpha_opt.rows(idx, sub.log_alpha)
        sub.stat_sums, sub.stat_steps = self.stat_sums[idx], self.stat_steps[idx]
        sub._numpy_actor = None
        return sub

    def set_rows(self, idx: torch.Tensor, sub: "BatchedSAC") -> None:
        """Write the state of ``sub`` (made by ``rows(idx)``) back into the rows ``idx``."""
        idx2 = self._critic_rows(idx)
        self.actor_opt.set_rows(idx, sub.actor_opt)
        self.critic_opt.set_rows(idx2, sub.critic_opt)
        self.critic_target[idx2] = sub.critic_target
        if self.alpha_opt is not None and sub.alpha_opt is not None:
            self.alpha_opt.set_rows(idx, sub.alpha_opt)
            self.alpha = self.log_alpha.exp()
        self.stat_sums[idx], self.stat_steps[idx] = sub.stat_sums, sub.stat_steps

    def _step(self, batch: dict[str, torch.Tensor], noise_next: torch.Tensor, noise_now: torch.Tensor) -> None:
        """The gradient step of every member of this batch (see ``update``), in the original order:
        the critics, the actor with the just-updated critics, α, then the Polyak update of the
        target critics."""
        alpha_used = self.alpha
        grad_critic, q, target = self.critic_grad(batch, noise_next)
        self.critic_opt.step(grad_critic)
        grad_actor, log_prob = self.actor_grad(batch["obs"], noise_now)
        self.actor_opt.step(grad_actor)
        self._numpy_actor = None
        if self.alpha_opt is not None:
            self.alpha_opt.step(self.alpha_grad(log_prob))
            self.alpha = self.log_alpha.exp()
        self.critic_target.lerp_(self.critic.flat, self.cfg.tau)
        self._add_stats(alpha_used, q, target, log_prob)

    def _add_stats(self, alpha: torch.Tensor, q: torch.Tensor, target: torch.Tensor, log_prob: torch.Tensor) -> None:
        """Add one step's ``LEARNER_STATS`` per member: ``q`` is ``(2K, B)``, ``target`` and ``log_prob`` ``(K, B)``."""
        with torch.no_grad():
            qk = q.view(self.k, 2, -1).double()
            td = qk - target.double().unsqueeze(1)
            self.stat_sums += torch.stack([alpha.double().view(self.k), qk.mean(dim=(1, 2)), target.double().mean(dim=1),
                                           (td * td).mean(dim=(1, 2)), log_prob.double().mean(dim=1)], dim=1)
        self.stat_steps += 1

    def take_stats(self, members: Sequence[int]) -> list[dict[str, float]]:
        """For each of ``members``: ``grad_steps`` since the last call and the mean of each of
        ``LEARNER_STATS`` over them (NaN where it took none); their sums start again from zero."""
        out = []
        for i in members:
            n = int(self.stat_steps[i])
            means = (self.stat_sums[i] / n).tolist() if n else [math.nan] * len(LEARNER_STATS)
            out.append({"grad_steps": n, **dict(zip(LEARNER_STATS, means))})
            self.stat_sums[i], self.stat_steps[i] = 0.0, 0
        return out

    # The three gradients, by a hand-written backward pass (``nets.mlp_backward``) that gives the
    # same values as autograd on these losses with far fewer operations. Each loss is a sum over
    # members of the member's own batch mean, so each member's rows get only its own gradient.

    def td_target(self, batch: dict[str, torch.Tensor], noise_next: torch.Tensor) -> torch.Tensor:
        """The critic's target y = r + γ(1 − done)(min_c Q′_c(s′, a′) − α log π(a′|s′)), ``(K, B)``,
        with a′ = tanh(μ + σ · ``noise_next``) from the current actor and Q′ the target critics."""
        obs_next = batch["obs_next"]
        a_next, logp_next = self._sample(obs_next, noise_next, self.actor.views())
        q_next = self._q(obs_next, a_next, self.critic.views(self.critic_target)).min(dim=1).values
        return batch["rew"] + self.cfg.gamma * (1.0 - batch["done"]) * (q_next - self.alpha * logp_next)

    def q_min(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        """min_c Q_c(s, a) of the two critics, ``(K, B)``: the value the actor maximises."""
        return self._q(obs, act, self.critic.views()).min(dim=1).values

    def critic_grad(self, batch: dict[str, torch.Tensor], noise_next: torch.Tensor
                    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """∂/∂θ of Σ_c mean_b (Q_c(s, a) − y)² for both critics of every member, ``(2K, P)``, with
        the Q values ``(2K, B)`` and the targets y ``(K, B)`` it came from.

        The target y (``td_target``) is a constant. ∂L/∂Q_c = 2(Q_c − y)/B; with ``force_negative``,
        Q = log sigmoid(z) and ∂Q/∂z = sigmoid(−z).
        """
        cfg = self.cfg
        obs, act = batch["obs"], batch["act"]
        target = self.td_target(batch, noise_next)
        z, inputs = mlp_forward_cached(self.critic.views(), self._critic_input(obs, act))
        z = z.squeeze(-1)
        q = F.logsigmoid(z) if cfg.force_negative else z
        dz = (2.0 / obs.shape[1]) * (q - target.repeat_interleave(2, dim=0))
        if cfg.force_negative:
            dz = dz * torch.sigmoid(-z)
        grad = self.critic.flatten_grads(mlp_backward(self.critic.transposed_weights(), inputs, dz.unsqueeze(-1))[0])
        return grad, q, target

    def actor_grad(self, obs: torch.Tensor, noise_now: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """∂/∂φ of mean_b(α log π(ã|s) − min_c Q_c(s, ã)) for every member's actor, ``(K, P)``, and
        log π(ã|s) ``(K, B)``.

        ã = tanh(x) with x = μ + σ·ε, ε the given noise (reparameterised). With t = tanh(x):
        ∂L/∂t = −∂Q_min/∂a / B + (α/B) · 2t / (1 − t² + ε_f32), the second term from
        −log(1 − t² + ε_f32); ∂t/∂x = 1 − t². ∂x/∂μ = 1; ∂x/∂σ = ε, and −log σ adds −α/(Bσ);
        σ = exp(s) gives ∂σ/∂s = exp(s). The clamps of μ and σ pass gradient only inside their
        ranges (bounds included); outside σ's, the factor exp(s) is that of the capped s
        (``sigma_exp``), so the gradient is 0 there rather than inf · 0 = NaN where exp(s) overflows, and the min passes it to the smaller critic (the first on a tie).
        """
        k, n_act, batch_size = self.k, self.act_dim, obs.shape[1]
        critic_p, critic_t = self.critic.views(), self.critic.transposed_weights()
        out, actor_inputs = mlp_forward_cached(self.actor.views(), obs)
        mu_raw, s_raw = out[..., :n_act], out[..., n_act:]
        mu = mu_raw.clamp(-MU_CLAMP, MU_CLAMP)
        s_exp = self.sigma_exp(s_raw)
        sigma = s_exp.clamp(SIGMA_MIN, SIGMA_MAX)
        tanh_x = torch.tanh(mu + sigma * noise_now)
        one_minus = 1 - tanh_x * tanh_x + TANH_EPS
        zq, q_inputs = mlp_forward_cached(critic_p, self._critic_input(obs, tanh_x.clamp(-1.0, 1.0)))
        zq = zq.squeeze(-1)
        qa = (F.logsigmoid(zq) if self.cfg.force_negative else zq).view(k, 2, batch_size)
        first = qa[:, 0] <= qa[:, 1]
        dq = torch.stack([first, ~first], dim=1).to(zq.dtype).mul_(-1.0 / batch_size).view(2 * k, batch_size)
        if self.cfg.force_negative:
            dq = dq * torch.sigmoid(-zq)
        _, d_action = mlp_backward(critic_t, q_inputs, dq.unsqueeze(-1), slice(self.obs_dim, self.obs_dim + n_act),
                                   param_grads=False)
        alpha_b = (self.alpha / batch_size).unsqueeze(-1)
        d_tanh = d_action.view(k, 2, batch_size, n_act).sum(dim=1) + alpha_b * 2.0 * tanh_x / one_minus
        d_x = d_tanh * (1 - tanh_x * tanh_x)
        d_mu = d_x * ((mu_raw >= -MU_CLAMP) & (mu_raw <= MU_CLAMP))
        d_sigma = d_x * noise_now - alpha_b / sigma
        d_s = d_sigma * s_exp * ((s_exp >= SIGMA_MIN) & (s_exp <= SIGMA_MAX))
        grad = self.actor.flatten_grads(mlp_backward(self.actor.transposed_weights(), actor_inputs,
                                                      torch.cat([d_mu, d_s], dim=-1))[0])
        log_prob = (-0.5 * noise_now * noise_now - sigma.log() - LOG_SQRT_2PI).sum(-1) - one_minus.log().sum(-1)
        return grad, log_prob

    def alpha_grad(self, log_prob: torch.Tensor) -> torch.Tensor:
        """∂/∂log α of −mean_b(log α · (log π + H_target)), log π held constant, ``(K, 1)``."""
        return -(log_prob + self.target_entropy).mean(dim=-1, keepdim=True)

    # ----- checkpointing -----

    def state_dict(self) -> dict:
        """Every tensor of the state, as CPU tensors (a checkpoint resumes on any device)."""
        state = {
            "actor": self.actor.flat.detach().clone().cpu(),
            "critic": self.critic.flat.detach().clone().cpu(),
            "critic_target": self.critic_target.clone().cpu(),
            "actor_opt": self.actor_opt.state_dict(),
            "critic_opt": self.critic_opt.state_dict(),
            "log_alpha": self.log_alpha.detach().clone().cpu(),
            "stat_sums": self.stat_sums.clone().cpu(), "stat_steps": self.stat_steps.clone().cpu(),
        }
        if self.alpha_opt is not None:
            state["alpha_opt"] = self.alpha_opt.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        with torch.no_grad():
            self.actor.flat.copy_(state["actor"])
            self.critic.flat.copy_(state["critic"])
        self.critic_target = state["critic_target"].clone().to(self.device)
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        if self.alpha_opt is not None:
            with torch.no_grad():
                self.log_alpha.copy_(state["log_alpha"])
            self.alpha_opt.load_state_dict(state["alpha_opt"])
            self.alpha = self.log_alpha.exp()
        # a checkpoint written before the learner statistics existed starts them from zero
        self.stat_sums = state.get("stat_sums", torch.zeros_like(self.stat_sums)).clone().to(self.device)
        self.stat_steps = state.get("stat_steps", torch.zeros_like(self.stat_steps)).clone().to(self.device)
        self._numpy_actor = None
