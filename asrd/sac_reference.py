"""One SAC gradient step for one member, written plainly with torch autograd: what ``BatchedSAC`` must equal.

``asrd.sac.BatchedSAC`` steps K members at once with hand-written gradients. This module is the same
step for a single member, in the order ``BatchedSAC._step`` takes it, with the same clamps and the
same noise, so that the batched step equals ``step`` member by member within float32 rounding
(``tests/test_sac.py`` checks it). Shapes: ``obs`` ``(B, obs_dim)``, actions and noise
``(B, act_dim)``, ``rew`` and ``done`` ``(B,)``.

The losses (B = batch size, ε and ε′ standard normal, Q̄ the target critics):

- critics: Σ_j mean_b (Q_j(s, a) − y)², y = r + γ(1 − d)(min_j Q̄_j(s′, ã′) − α log π(ã′|s′)),
  ã′ = tanh(μ(s′) + σ(s′)ε′) from the *current* actor, y held constant;
- actor, with the just-updated critics: mean_b (α log π(ã|s) − min_j Q_j(s, ã)), ã = tanh(μ(s) + σ(s)ε);
- temperature, if α is tuned: SAC's −α(log π + H̄) with log α for α, −mean_b log α · (log π(ã|s) + H̄),
  log π held constant, and α = exp(log α).

The original implementation's choices, kept here: there is no target actor; the critic loss is an
MSE without ½; the temperature loss is the log α form above, and α₀ = exp(log α₀); μ is clamped to
[−3, 3] and σ = exp(s) to [1e−3, 6]; log π subtracts Σ log(1 − tanh²x + ε_f32); with
``force_negative`` a critic is Q = log sigmoid(z) = −softplus(−z) < 0; Adam has PyTorch's default
betas and eps; the target critics follow θ̄ ← θ̄ + τ(θ − θ̄) once per gradient step. σ's
pre-activation is first capped at ``LOG_SIGMA_CAP`` (log 6 + 1), as ``BatchedSAC.sigma_exp`` does:
the clamped σ is the original's, and its gradient stays finite where exp(s) overflows float32.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
import torch.nn.functional as F

from asrd.config import LevelConfig
from asrd.sac import LOG_SIGMA_CAP, MU_CLAMP, SIGMA_MAX, SIGMA_MIN, TANH_EPS, BatchedSAC, FlatParams, RowAdam

ADAM_BETAS, ADAM_EPS = (0.9, 0.999), 1e-8  # torch.optim.Adam's defaults, as RowAdam's


def mlp(params: list[torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    """ReLU MLP with weights stored ``(in, out)`` and biases ``(1, out)``: x W + b per layer, no last activation."""
    n = len(params) // 2
    for i in range(n):
        x = x @ params[2 * i] + params[2 * i + 1]
        if i < n - 1:
            x = torch.relu(x)
    return x


@dataclass
class Adam:
    """Adam on a list of tensors, the formula RowAdam applies to a member's row, with t counted per member:
    m ← β1 m + (1 − β1) g, v ← β2 v + (1 − β2) g², θ ← θ − lr/(1 − β1ᵗ) · m / (√v / √(1 − β2ᵗ) + eps)."""

    params: list[torch.Tensor]
    lr: float
    m: list[torch.Tensor]
    v: list[torch.Tensor]
    t: int

    @torch.no_grad()
    def step(self, grads: list[torch.Tensor]) -> None:
        (b1, b2), self.t = ADAM_BETAS, self.t + 1
        step_size, bc2_sqrt = self.lr / (1 - b1 ** self.t), math.sqrt(1 - b2 ** self.t)
        for p, g, m, v in zip(self.params, grads, self.m, self.v):
            m.lerp_(g, 1 - b1)
            v.mul_(b2).addcmul_(g, g, value=1 - b2)
            p.addcdiv_(m * step_size, v.sqrt() / bc2_sqrt + ADAM_EPS, value=-1.0)


@dataclass
class MemberSAC:
    """One member's SAC state: actor, two critics, their targets, α, and the Adam state of each."""

    cfg: LevelConfig
    actor: list[torch.Tensor]
    critics: list[list[torch.Tensor]]
    targets: list[list[torch.Tensor]]
    log_alpha: torch.Tensor  # (1,)
    alpha: torch.Tensor  # (1,), exp(log α) when α is tuned, else the fixed α
    actor_opt: Adam
    critic_opts: list[Adam]
    alpha_opt: Adam | None

    @classmethod
    def from_batched(cls, sac: BatchedSAC, k: int = 0) -> "MemberSAC":
        """A copy of member ``k`` of ``sac``, parameters and optimiser state (its critics: rows 2k and 2k + 1)."""
        def row(flat: FlatParams, source: torch.Tensor, r: int) -> list[torch.Tensor]:
            return [p[r].detach().clone() for p in flat.views(source)]

        def adam(opt: RowAdam, flat: FlatParams, params: list[torch.Tensor], r: int) -> Adam:
            return Adam(params, opt.lr, row(flat, opt.m, r), row(flat, opt.v, r), int(opt.step_count[r]))

        actor = [p.requires_grad_(True) for p in row(sac.actor, sac.actor.flat, k)]
        critics = [[p.requires_grad_(True) for p in row(sac.critic, sac.critic.flat, 2 * k + j)] for j in (0, 1)]
        log_alpha = sac.log_alpha[k].detach().clone().requires_grad_(sac.alpha_opt is not None)
        alpha_opt = None if sac.alpha_opt is None else Adam(
            [log_alpha], sac.alpha_opt.lr, [sac.alpha_opt.m[k].clone()], [sac.alpha_opt.v[k].clone()],
            int(sac.alpha_opt.step_count[k]))
        return cls(cfg=sac.cfg, actor=actor, critics=critics,
                   targets=[row(sac.critic, sac.critic_target, 2 * k + j) for j in (0, 1)],
                   log_alpha=log_alpha, alpha=sac.alpha[k].detach().clone(),
                   actor_opt=adam(sac.actor_opt, sac.actor, actor, k),
                   critic_opts=[adam(sac.critic_opt, sac.critic, critics[j], 2 * k + j) for j in (0, 1)],
                   alpha_opt=alpha_opt)

    def policy(self, obs: torch.Tensor, noise: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """ã = tanh(x), x = μ + σ·noise, and log π(ã|s) = Σ log N(x; μ, σ) − Σ log(1 − tanh²x + ε_f32)."""
        out = mlp(self.actor, obs)
        n_act = out.shape[-1] // 2
        mu = out[:, :n_act].clamp(-MU_CLAMP, MU_CLAMP)
        sigma = out[:, n_act:].clamp(max=LOG_SIGMA_CAP).exp().clamp(SIGMA_MIN, SIGMA_MAX)
        x = mu + sigma * noise
        a = torch.tanh(x)
        log_prob = torch.distributions.Normal(mu, sigma).log_prob(x).sum(-1) - torch.log(1 - a * a + TANH_EPS).sum(-1)
        return a.clamp(-1.0, 1.0), log_prob

    def q(self, params: list[torch.Tensor], obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        """Q(s, a) ``(B,)`` of one critic: its MLP on concat(s, a), in log sigmoid with ``force_negative``."""
        z = mlp(params, torch.cat([obs, act], dim=-1)).squeeze(-1)
        return F.logsigmoid(z) if self.cfg.force_negative else z


def step(sac: MemberSAC, batch: dict[str, torch.Tensor], noise_next: torch.Tensor, noise_now: torch.Tensor) -> None:
    """One SAC gradient step of one member, in ``BatchedSAC._step``'s order (see the module docstring)."""
    cfg = sac.cfg
    obs, act, rew, done, obs_next = batch["obs"], batch["act"], batch["rew"], batch["done"], batch["obs_next"]

    # 1. the critics, towards the target y from the current actor and the target critics
    with torch.no_grad():
        a_next, logp_next = sac.policy(obs_next, noise_next)
        q_next = torch.stack([sac.q(sac.targets[j], obs_next, a_next) for j in (0, 1)]).min(dim=0).values
        y = rew + cfg.gamma * (1.0 - done) * (q_next - sac.alpha * logp_next)
    critic_loss = sum(((sac.q(sac.critics[j], obs, act) - y) ** 2).mean() for j in (0, 1))
    grads = torch.autograd.grad(critic_loss, sac.critics[0] + sac.critics[1])
    n = len(sac.critics[0])
    for j in (0, 1):
        sac.critic_opts[j].step(list(grads[j * n:(j + 1) * n]))

    # 2. the actor, against the just-updated critics; the min passes gradient to the smaller, the first on a tie
    a, log_prob = sac.policy(obs, noise_now)
    q0, q1 = (sac.q(sac.critics[j], obs, a) for j in (0, 1))
    q_min = torch.where(q0 <= q1, q0, q1)
    actor_loss = (sac.alpha * log_prob - q_min).mean()
    sac.actor_opt.step(list(torch.autograd.grad(actor_loss, sac.actor)))

    # 3. the temperature, from the log π of the actor loss's actions
    if sac.alpha_opt is not None:
        target_entropy = float(cfg.alpha[0])  # type: ignore[index]
        alpha_loss = -(sac.log_alpha * (log_prob.detach() + target_entropy)).mean()
        sac.alpha_opt.step(list(torch.autograd.grad(alpha_loss, [sac.log_alpha])))
        sac.alpha = sac.log_alpha.detach().exp()

    # 4. Polyak averaging of the target critics: θ̄ ← θ̄ + τ(θ − θ̄)
    with torch.no_grad():
        for j in (0, 1):
            for target, param in zip(sac.targets[j], sac.critics[j]):
                target.lerp_(param, cfg.tau)
