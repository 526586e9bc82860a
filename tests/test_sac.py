"""Value tests of asrd.sac and asrd.learner.grad_steps against the SAC the original runs used.

Each gradient of the hand-written backward pass (critics, actor, α, and ``mlp_backward``) is
compared with ``torch.autograd.grad`` on the same inputs. The whole SAC step is compared with the
plain one-member step ``asrd.sac_reference.step`` (autograd, in the original order: critic 1 and 2
on MSE, then the actor with the just-updated critics, then α, then Polyak once per gradient step).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from asrd.config import LevelConfig
from asrd.learner import burst_sizes, grad_steps
from asrd.replay import ReplayBuffer
from asrd.member import Member
from asrd.nets import init_mlp, mlp_backward, mlp_forward_cached
from asrd.sac import LEARNER_STATS, LOG_SIGMA_CAP, BatchedSAC, FlatParams, RowAdam
from asrd.sac_reference import MemberSAC
from asrd.sac_reference import mlp as reference_mlp
from asrd.sac_reference import step as reference_step
from asrd.srd import SubgoalThreshold

OBS_DIM, ACT_DIM, BATCH = 5, 2, 16


def level_cfg(alpha: float | tuple[float, float, float] = 0.1, force_negative: bool = True, **kw) -> LevelConfig:
    base = dict(gamma=0.97, alpha=alpha, tau=0.05, lr=1e-2, hidden=(8, 8), batch_size=4,
                grad_steps_per_env_step=1.0, learning_starts=0, her_strategy="future",
                n_hindsight_goals=3, force_negative=force_negative)
    base.update(kw)
    return LevelConfig(**base)


def gens(*seeds: int) -> list[torch.Generator]:
    return [torch.Generator().manual_seed(s) for s in seeds]


def make_batch(k: int, seed: int) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    batch = {
        "obs": torch.randn(k, BATCH, OBS_DIM, generator=g),
        "act": torch.rand(k, BATCH, ACT_DIM, generator=g) * 2 - 1,
        "rew": -torch.randint(0, 2, (k, BATCH), generator=g).float(),
        "done": torch.randint(0, 2, (k, BATCH), generator=g).float(),
        "obs_next": torch.randn(k, BATCH, OBS_DIM, generator=g),
    }
    return batch, torch.randn(k, BATCH, ACT_DIM, generator=g), torch.randn(k, BATCH, ACT_DIM, generator=g)


def stack_members(parts: list[tuple[dict, torch.Tensor, torch.Tensor]]) -> tuple[dict, torch.Tensor, torch.Tensor]:
    batch = {key: torch.cat([p[0][key] for p in parts]) for key in parts[0][0]}
    return batch, torch.cat([p[1] for p in parts]), torch.cat([p[2] for p in parts])


# =====================================================================================
# RowAdam
# =====================================================================================

def test_row_adam_subset_step_leaves_other_rows_bit_identical() -> None:
    """Rows 0 and 2 step on their own (gathered, stepped, written back); row 1 never changes."""
    g = torch.Generator().manual_seed(0)
    param = torch.randn(3, 7, generator=g)
    opt = RowAdam(param, lr=0.1)
    opt.step(torch.randn(3, 7, generator=g))
    frozen = (param[1].clone(), opt.m[1].clone(), opt.v[1].clone(), opt.step_count[1].clone())
    before_others = param[[0, 2]].clone()
    idx = torch.tensor([0, 2])
    for _ in range(3):
        sub = opt.rows(idx, param[idx])
        sub.step(torch.randn(2, 7, generator=g) * 5)
        opt.set_rows(idx, sub)
    assert torch.equal(param[1], frozen[0])
    assert torch.equal(opt.m[1], frozen[1])
    assert torch.equal(opt.v[1], frozen[2])
    assert torch.equal(opt.step_count[1], frozen[3])
    assert not torch.equal(param[[0, 2]], before_others)
    assert opt.step_count.flatten().tolist() == [4.0, 1.0, 4.0]


def test_row_adam_rows_with_different_step_counts_use_their_own_bias_correction() -> None:
    """A row's first step moves by lr·sign(grad) (up to eps), whatever the other rows' step counts."""
    param = torch.ones(2, 3)
    opt = RowAdam(param, lr=0.1)
    idx = torch.tensor([1])
    sub = opt.rows(idx, param[idx])
    sub.step(torch.full((1, 3), 7.0))
    opt.set_rows(idx, sub)
    opt.step(torch.full((2, 3), 2.0))  # row 0's first step, row 1's second
    torch.testing.assert_close(param[0], torch.full((3,), 0.9), rtol=0, atol=1e-6)
    assert opt.step_count.flatten().tolist() == [1.0, 2.0]


def test_row_adam_matches_torch_adam() -> None:
    """The same trajectory as torch.optim.Adam (default betas, eps)."""
    g = torch.Generator().manual_seed(1)
    start = torch.randn(2, 6, generator=g)
    grads = [torch.randn(2, 6, generator=g) for _ in range(5)]
    mine = start.clone()
    opt = RowAdam(mine, lr=0.03)
    ref = start.clone().requires_grad_(True)
    ref_opt = torch.optim.Adam([ref], lr=0.03)
    for grad in grads:
        opt.step(grad)
        ref.grad = grad.clone()
        ref_opt.step()
    torch.testing.assert_close(mine, ref.detach(), rtol=1e-6, atol=1e-7)


# =====================================================================================
# Member independence of BatchedSAC
# =====================================================================================

def _member_state(sac: BatchedSAC, k: int) -> list[torch.Tensor]:
    return [sac.actor.flat[k].detach(), sac.critic.flat[2 * k].detach(), sac.critic.flat[2 * k + 1].detach(),
            sac.critic_target[2 * k], sac.critic_target[2 * k + 1], sac.log_alpha[k].detach(),
            sac.actor_opt.m[k], sac.actor_opt.v[k], sac.critic_opt.m[2 * k], sac.critic_opt.v[2 * k + 1]]


@pytest.mark.parametrize("alpha", [0.2, (-2.0, 0.0, 3e-3)])
def test_member0_of_k2_equals_k1(alpha) -> None:
    """K = 2 member 0 vs a K = 1 SAC with the same generator, batch and noise: identical updates."""
    cfg = level_cfg(alpha=alpha)
    single = BatchedSAC(1, OBS_DIM, ACT_DIM, cfg, gens(7))
    pair = BatchedSAC(2, OBS_DIM, ACT_DIM, cfg, gens(7, 8))
    for a, b in zip(_member_state(single, 0), _member_state(pair, 0)):
        assert torch.equal(a, b)  # identical initialisation
    for step in range(4):
        b0 = make_batch(1, 100 + step)
        b1 = make_batch(1, 200 + step)
        single.update(*b0, np.array([True]))
        mask = np.array([True, step % 2 == 0])   # member 1 sometimes masked out
        pair.update(*stack_members([b0, b1]), mask)
    for a, b in zip(_member_state(single, 0), _member_state(pair, 0)):
        torch.testing.assert_close(a, b, rtol=0, atol=0)


def test_masked_member_sac_state_unchanged() -> None:
    """A member masked out of an update keeps actor, critics, targets, α and optimiser state exactly."""
    cfg = level_cfg(alpha=(-2.0, 0.0, 3e-3))
    sac = BatchedSAC(2, OBS_DIM, ACT_DIM, cfg, gens(3, 4))
    sac.update(*make_batch(2, 0), np.array([True, True]))
    before = [t.clone() for t in _member_state(sac, 1)]
    before0 = [t.clone() for t in _member_state(sac, 0)]
    for s in range(3):
        sac.update(*make_batch(2, s + 1), np.array([True, False]))
    for a, b in zip(before, _member_state(sac, 1)):
        assert torch.equal(a, b)
    changed = [not torch.equal(a, b) for a, b in zip(before0, _member_state(sac, 0))]
    assert changed[0] and changed[1] and changed[3] and changed[5]


def test_nonfinite_names_the_members_with_a_nan_or_inf_and_clear_members_zeroes_only_theirs() -> None:
    sac = BatchedSAC(3, OBS_DIM, ACT_DIM, level_cfg(alpha=(-2.0, 0.0, 3e-3)), gens(1, 2, 3))
    sac.update(*stack_members([make_batch(1, s) for s in range(3)]), np.ones(3, bool))
    assert sac.nonfinite().tolist() == []
    with torch.no_grad():
        sac.actor.flat[0, 3] = float("nan")
    sac.critic_opt.v[5, 0] = float("inf")  # member 2's second critic: a gradient that overflowed
    assert sac.nonfinite().tolist() == [0, 2]
    member1 = [t.clone() for t in _member_state(sac, 1)]
    sac.clear_members(np.array([0, 2]))
    assert sac.nonfinite().tolist() == []
    for k in (0, 2):
        assert all(torch.count_nonzero(t) == 0 for t in _member_state(sac, k))
    assert all(torch.equal(a, b) for a, b in zip(member1, _member_state(sac, 1)))


# =====================================================================================
# One SAC step against the plain one-member step of asrd.sac_reference
# =====================================================================================



@pytest.mark.parametrize("alpha,force_negative", [(0.2, True), ((-2.0, 0.0, 3e-2), True), (0.05, False)])
def test_sac_step_matches_reference(alpha, force_negative: bool) -> None:
    cfg = level_cfg(alpha=alpha, force_negative=force_negative)
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, cfg, gens(11))
    ref = MemberSAC.from_batched(sac, 0)
    for step in range(3):
        batch, nn_, nw = make_batch(1, 50 + step)
        sac.update(batch, nn_, nw, np.array([True]))
        reference_step(ref, {k: v[0] for k, v in batch.items()}, nn_[0], nw[0])
    tol = dict(rtol=1e-4, atol=1e-5)
    for mine, theirs in zip(sac.actor.views(), ref.actor):
        torch.testing.assert_close(mine[0].detach(), theirs.detach(), **tol)
    for c in (0, 1):
        for mine, theirs in zip(sac.critic.views(), ref.critics[c]):
            torch.testing.assert_close(mine[c].detach(), theirs.detach(), **tol)
        for mine, theirs in zip(sac.critic.views(sac.critic_target), ref.targets[c]):
            torch.testing.assert_close(mine[c], theirs, **tol)
    torch.testing.assert_close(sac.alpha.flatten(), ref.alpha.flatten(), **tol)


@pytest.mark.parametrize("force_negative", [True, False])
def test_every_member_of_the_batched_step_equals_the_reference_step(force_negative: bool) -> None:
    """K = 3 with the clamps acting on some rows (``_clamping_sac``), copied after one step so that the
    Adam moments and step counts are not zero: each member's two further steps equal ``step``'s."""
    sac = _clamping_sac(force_negative)
    sac.update(*_batch_k3(60), np.ones(K3, bool))
    refs = [MemberSAC.from_batched(sac, k) for k in range(K3)]
    for seed in (70, 80):
        batch, noise_next, noise_now = _batch_k3(seed)
        sac.update(batch, noise_next, noise_now, np.ones(K3, bool))
        for k, ref in enumerate(refs):
            reference_step(ref, {key: v[k] for key, v in batch.items()}, noise_next[k], noise_now[k])
    tol = dict(rtol=1e-4, atol=1e-5)
    for k, ref in enumerate(refs):
        assert ref.actor_opt.t == ref.critic_opts[1].t == 3
        for mine, theirs in zip(sac.actor.views(), ref.actor):
            torch.testing.assert_close(mine[k].detach(), theirs.detach(), **tol)
        for c in (0, 1):
            for mine, theirs in zip(sac.critic.views(), ref.critics[c]):
                torch.testing.assert_close(mine[2 * k + c].detach(), theirs.detach(), **tol)
            for mine, theirs in zip(sac.critic.views(sac.critic_target), ref.targets[c]):
                torch.testing.assert_close(mine[2 * k + c], theirs, **tol)
        torch.testing.assert_close(sac.alpha[k], ref.alpha, **tol)


# =====================================================================================
# The hand-written backward pass against autograd on the same inputs (no optimiser step)
# =====================================================================================

K3, HIDDEN3 = 3, (8, 8, 8)


def _clamping_sac(force_negative: bool) -> BatchedSAC:
    """K = 3 members, three hidden layers, α tuned; last-layer biases push some μ beyond ±3 and some
    σ beyond [1e−3, 6], so both clamps act on some rows and not on others."""
    sac = BatchedSAC(K3, OBS_DIM, ACT_DIM, level_cfg(alpha=(-2.0, 0.3, 3e-3), force_negative=force_negative,
                                                     hidden=HIDDEN3), gens(21, 22, 23))
    with torch.no_grad():
        bias = sac.actor.views()[-1]
        bias[0, 0, 0] += 3.5    # member 0: μ_0 mostly above 3
        bias[1, 0, 1] -= 3.5    # member 1: μ_1 mostly below −3
        bias[1, 0, ACT_DIM] -= 7.5   # member 1: σ_0 = exp(s) mostly below 1e−3
        bias[2, 0, ACT_DIM + 1] += 2.2   # member 2: σ_1 mostly above 6
    sac._numpy_actor = None
    return sac


def _batch_k3(seed: int) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor]:
    return stack_members([make_batch(1, seed + i) for i in range(K3)])


def _q_both(params: list[torch.Tensor], obs: torch.Tensor, act: torch.Tensor, force_negative: bool) -> torch.Tensor:
    """Both critics of every member, ``(K, 2, B)``: member k's critics are rows 2k and 2k + 1."""
    z = reference_mlp(params, torch.cat([obs, act], -1).repeat_interleave(2, dim=0)).squeeze(-1)
    q = -F.softplus(-z) if force_negative else z
    return q.view(obs.shape[0], 2, -1)


def _policy(params: list[torch.Tensor], obs: torch.Tensor, noise: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    out = reference_mlp(params, obs)
    mu = out[..., :ACT_DIM].clamp(-3.0, 3.0)
    sigma = out[..., ACT_DIM:].exp().clamp(1e-3, 6.0)
    x = mu + sigma * noise
    a = torch.tanh(x)
    logp = torch.distributions.Normal(mu, sigma).log_prob(x).sum(-1) - torch.log(
        1 - a.pow(2) + np.finfo(np.float32).eps).sum(-1)
    return a.clamp(-1, 1), logp


def _leaves(params: list[torch.Tensor]) -> list[torch.Tensor]:
    return [p.detach().clone().requires_grad_(True) for p in params]


def _assert_grads(flat: FlatParams, mine: torch.Tensor, theirs: list[torch.Tensor]) -> None:
    """Every parameter block of every network (member, or member's critic) equals autograd's within
    float32 rounding: 1e−4 of that network's largest entry of the block. (The measured gap is below
    2e−5 of it; one tolerance for the whole block would let a network whose gradients are ten times
    smaller than another's, as some critics' are here, be off by 1e−3 of its own.)"""
    blocks = flat.views(mine)
    assert len(blocks) == len(theirs)
    for got, expected in zip(blocks, theirs):
        expected = expected.reshape(got.shape)
        for net in range(got.shape[0]):
            scale = float(expected[net].abs().max())
            assert scale > 0, f"network {net}: autograd's gradient is all zero, nothing is compared"
            torch.testing.assert_close(got[net], expected[net], rtol=1e-4, atol=1e-4 * scale)


def _assert_clamps_act_on_some_rows_and_not_on_others(sac: BatchedSAC, obs: torch.Tensor) -> None:
    """μ beyond ±3 and σ outside [1e−3, 6] somewhere in ``obs`` and not everywhere: the gradient tests
    compare both sides of each clamp on the very inputs they use."""
    out = reference_mlp(list(sac.actor.views()), obs)
    mu_raw, sigma_raw = out[..., :ACT_DIM], out[..., ACT_DIM:].exp()
    for name, outside in (("mu > 3", mu_raw > 3), ("mu < -3", mu_raw < -3), ("sigma < 1e-3", sigma_raw < 1e-3),
                          ("sigma > 6", sigma_raw > 6)):
        assert outside.any() and not outside.all(), name


def test_the_clamps_act_on_some_rows_and_not_on_others() -> None:
    """Precondition of the gradient tests below: each clamp is active somewhere and inactive somewhere."""
    sac = _clamping_sac(True)
    _assert_clamps_act_on_some_rows_and_not_on_others(sac, _batch_k3(0)[0]["obs"])


@pytest.mark.parametrize("force_negative", [True, False])
def test_critic_grad_equals_autograd(force_negative: bool) -> None:
    sac = _clamping_sac(force_negative)
    batch, noise_next, _ = _batch_k3(10)
    _assert_clamps_act_on_some_rows_and_not_on_others(sac, batch["obs_next"])  # the target's next actions
    critic = _leaves(sac.critic.views())
    with torch.no_grad():
        a_next, logp_next = _policy(list(sac.actor.views()), batch["obs_next"], noise_next)
        q_next = _q_both(list(sac.critic.views(sac.critic_target)), batch["obs_next"], a_next, force_negative)
        y = batch["rew"] + 0.97 * (1 - batch["done"]) * (q_next.min(dim=1).values - sac.alpha * logp_next)
    q = _q_both(critic, batch["obs"], batch["act"], force_negative)
    loss = ((q - y[:, None]) ** 2).mean(dim=-1).sum()
    _assert_grads(sac.critic, sac.critic_grad(batch, noise_next)[0], list(torch.autograd.grad(loss, critic)))


@pytest.mark.parametrize("force_negative", [True, False])
def test_actor_and_alpha_grads_equal_autograd(force_negative: bool) -> None:
    sac = _clamping_sac(force_negative)
    batch, _, noise_now = _batch_k3(20)
    _assert_clamps_act_on_some_rows_and_not_on_others(sac, batch["obs"])
    actor = _leaves(sac.actor.views())
    log_alpha = sac.log_alpha.detach().clone().requires_grad_(True)
    a, logp = _policy(actor, batch["obs"], noise_now)
    q_min = _q_both(list(sac.critic.views()), batch["obs"], a, force_negative).min(dim=1).values
    actor_loss = (sac.alpha.detach() * logp - q_min).mean(dim=-1).sum()
    alpha_loss = -(log_alpha * (logp.detach() + sac.target_entropy)).mean(dim=-1).sum()
    grad_actor, log_prob = sac.actor_grad(batch["obs"], noise_now)
    _assert_grads(sac.actor, grad_actor, list(torch.autograd.grad(actor_loss, actor)))
    assert log_prob is not None and log_prob.shape == logp.shape == (K3, BATCH)
    torch.testing.assert_close(log_prob, logp.detach(), rtol=1e-5, atol=1e-4)
    (expected_alpha,) = torch.autograd.grad(alpha_loss, log_alpha)
    alpha_grad = sac.alpha_grad(log_prob)
    assert alpha_grad.shape == expected_alpha.shape and bool((expected_alpha != 0).all())  # one per member
    torch.testing.assert_close(alpha_grad, expected_alpha, rtol=1e-5, atol=1e-6)


def test_mlp_backward_equals_autograd() -> None:
    """K = 3 networks, three hidden layers: parameter gradients and the gradient of some input columns."""
    sizes = [7, *HIDDEN3, 4]
    params = init_mlp(gens(1, 2, 3), sizes)
    g = torch.Generator().manual_seed(4)
    x = torch.randn(K3, 16, sizes[0], generator=g)
    grad_out = torch.randn(K3, 16, sizes[-1], generator=g)
    out, inputs = mlp_forward_cached(params, x)
    grads, grad_input = mlp_backward([w.transpose(1, 2) for w in params[0::2]], inputs, grad_out, slice(2, 5))
    leaves, x_leaf = _leaves(params), x.clone().requires_grad_(True)
    expected = torch.autograd.grad((reference_mlp(leaves, x_leaf) * grad_out).sum(), [*leaves, x_leaf])
    assert grads is not None and grad_input is not None
    # every hidden layer of every network has ReLUs off and on, so each layer's mask is compared
    for layer in (1, 2, 3):
        for net in range(K3):
            assert (inputs[layer][net] == 0).any() and (inputs[layer][net] > 0).any(), (layer, net)
    assert len(grads) == len(params) == 2 * len(sizes) - 2  # dW and db of each of the 4 layers
    for got, want in zip(grads, expected[:-1]):
        torch.testing.assert_close(got, want.reshape(K3, -1), rtol=1e-5, atol=1e-6)
    assert grad_input.shape == (K3, 16, 3)
    torch.testing.assert_close(grad_input, expected[-1][..., 2:5], rtol=1e-5, atol=1e-6)


# =====================================================================================
# Actor clamps and critic sign
# =====================================================================================

def _set_actor_output(sac: BatchedSAC, mu: float, log_sigma: float) -> None:
    """Make the actor output a constant: last layer weights 0, bias (mu…, log σ…)."""
    with torch.no_grad():
        params = sac.actor.views()
        params[-2].zero_()
        params[-1][..., :ACT_DIM] = mu
        params[-1][..., ACT_DIM:] = log_sigma
    sac._numpy_actor = None


@pytest.mark.parametrize("mu", [50.0, -50.0, 3.5])
def test_deterministic_action_bounded_by_tanh3(mu: float) -> None:
    """μ beyond ±3 acts as μ = ±3 exactly: the action is ±tanh(3), with the sign of μ."""
    sac = BatchedSAC(2, OBS_DIM, ACT_DIM, level_cfg(), gens(1, 2))
    _set_actor_output(sac, mu, 0.0)
    a = sac.act(np.random.default_rng(0).normal(size=(2, OBS_DIM)).astype(np.float32), None)
    np.testing.assert_allclose(a, np.full_like(a, math.copysign(math.tanh(3.0), mu)), rtol=1e-6)


def test_deterministic_action_unclamped_inside() -> None:
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(1))
    _set_actor_output(sac, 0.5, 0.0)
    np.testing.assert_allclose(sac.act(np.zeros((1, OBS_DIM), np.float32), None), math.tanh(0.5), rtol=1e-6)


@pytest.mark.parametrize("log_sigma,expected", [(50.0, 6.0), (-50.0, 1e-3), (0.0, 1.0)])
def test_sigma_clamped(log_sigma: float, expected: float) -> None:
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(1))
    _set_actor_output(sac, 0.0, log_sigma)
    mu, sigma = sac._actor_dist(torch.zeros(1, 3, OBS_DIM), sac.actor.views())
    torch.testing.assert_close(sigma, torch.full_like(sigma, expected), rtol=1e-6, atol=0)
    # acting uses the same clamped σ: with μ = 0 and noise 40 the action is tanh(40σ)
    a = sac.act(np.zeros((1, OBS_DIM), np.float32), np.full((1, ACT_DIM), 40.0, np.float32))
    np.testing.assert_allclose(a, np.full_like(a, math.tanh(40.0 * expected)), rtol=1e-5)


def test_sigma_exp_equals_exp_below_its_cap_and_stays_finite_where_exp_overflows() -> None:
    """The original computes σ = clamp(exp(s)); ``sigma_exp`` caps s first. Below the cap the bits are
    exp's own; above it, σ is still SIGMA_MAX, and where exp(s) is inf (s > 88.7) the actor's gradient
    stays finite: 0 from the σ head, whose clamp passes nothing, instead of inf · 0 = NaN."""
    s = torch.linspace(-20.0, LOG_SIGMA_CAP, 10001)
    assert torch.equal(BatchedSAC.sigma_exp(s), s.exp())
    above = torch.tensor([LOG_SIGMA_CAP + 1e-3, 10.0, 88.0, 89.0, 1e4])
    assert torch.equal(BatchedSAC.sigma_exp(above).clamp(1e-3, 6.0), above.exp().clamp(1e-3, 6.0))
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(1))
    obs = torch.randn(1, 8, OBS_DIM, generator=torch.Generator().manual_seed(3))
    noise = torch.randn(1, 8, ACT_DIM, generator=torch.Generator().manual_seed(4))
    grads = {}
    for log_sigma in (30.0, 100.0):  # exp(30) is finite, exp(100) overflows float32
        _set_actor_output(sac, 0.2, log_sigma)
        grad, log_prob = sac.actor_grad(obs, noise)
        assert torch.isfinite(grad).all() and torch.isfinite(log_prob).all()
        grads[log_sigma] = grad
    # the σ head is outside its clamp in both: the same gradient, whichever side of the overflow
    assert torch.equal(grads[30.0], grads[100.0])
    a = sac.act(np.zeros((1, OBS_DIM), np.float32), np.full((1, ACT_DIM), 0.01, np.float32))
    np.testing.assert_allclose(a, np.tanh(0.2 + 0.06), rtol=1e-5)


def test_log_prob_matches_tanh_gaussian() -> None:
    """log π = Σ log N(x; μ, σ) − Σ log(1 − tanh²x + ε_f32)."""
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(5))
    g = torch.Generator().manual_seed(9)
    obs, noise = torch.randn(1, 10, OBS_DIM, generator=g), torch.randn(1, 10, ACT_DIM, generator=g)
    a, logp = sac._sample(obs, noise, sac.actor.views())
    mu, sigma = sac._actor_dist(obs, sac.actor.views())
    x = mu + sigma * noise
    expected = torch.distributions.Normal(mu, sigma).log_prob(x).sum(-1) - torch.log(
        1 - torch.tanh(x) ** 2 + 1.1920929e-07).sum(-1)
    torch.testing.assert_close(logp, expected, rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(a, torch.tanh(x))


@pytest.mark.parametrize("bias", [5.0, -5.0, 0.0])
def test_force_negative_critics(bias: float) -> None:
    """force_negative: Q = logsigmoid(z) = −softplus(−z) < 0; without it Q = z (positive here for bias 5)."""
    sacs = {fn: BatchedSAC(2, OBS_DIM, ACT_DIM, level_cfg(force_negative=fn), gens(1, 2)) for fn in (True, False)}
    for sac in sacs.values():
        with torch.no_grad():
            sac.critic.views()[-1].fill_(bias)
    g = torch.Generator().manual_seed(0)
    obs, act = torch.randn(2, 32, OBS_DIM, generator=g), torch.rand(2, 32, ACT_DIM, generator=g) * 2 - 1
    q_neg = sacs[True]._q(obs, act, sacs[True].critic.views())
    z = sacs[False]._q(obs, act, sacs[False].critic.views())
    assert q_neg.shape == (2, 2, 32)
    assert torch.all(q_neg < 0)
    torch.testing.assert_close(q_neg, -torch.log1p(torch.exp(-z)), rtol=1e-5, atol=1e-6)
    if bias == 5.0:
        assert torch.any(z > 0)


# =====================================================================================
# learner.grad_steps: int(g · Δ) at the end of each training episode
# =====================================================================================

def replay_with(n: int) -> ReplayBuffer:
    buf = ReplayBuffer(100, {"x": ((1,), np.float32)})
    buf.add({"x": np.zeros((n, 1), np.float32)})
    assert len(buf) == n
    return buf


@pytest.mark.parametrize("g,total,last,expected", [
    (0.5, 7, 0, 3),          # int(3.5) = 3: truncated
    (0.07, 1100, 1000, 7),   # int(0.07·100) = 7
    (0.07, 1050, 1000, 3),   # int(3.5) = 3
    (0.07, 1010, 1000, 0),   # int(0.7) = 0, not carried over
    (1.0, 523, 500, 23),
    (2.5, 10, 4, 15),
    # first call: Δ = 1 whatever total_step is
    (1.0, 500, None, 1),
    (0.5, 500, None, 0),
    (2.5, 500, None, 2),
])
def test_grad_steps_counts(g: float, total: int, last: int | None, expected: int) -> None:
    lvl = level_cfg(grad_steps_per_env_step=g, batch_size=4, learning_starts=0)
    assert grad_steps(lvl, replay_with(10), total, last) == expected


def test_grad_steps_zero_when_buffer_smaller_than_batch() -> None:
    lvl = level_cfg(grad_steps_per_env_step=1.0, batch_size=10, learning_starts=0)
    assert grad_steps(lvl, replay_with(9), 1000, 500) == 0
    assert grad_steps(lvl, replay_with(10), 1000, 500) == 500   # buffer == batch is enough


def test_grad_steps_zero_until_after_learning_starts() -> None:
    lvl = level_cfg(grad_steps_per_env_step=1.0, batch_size=4, learning_starts=200)
    assert grad_steps(lvl, replay_with(10), 150, 100) == 0
    assert grad_steps(lvl, replay_with(10), 200, 100) == 0      # total_step must exceed learning_starts
    assert grad_steps(lvl, replay_with(10), 201, 100) == 101


def test_skipped_learn_call_is_not_made_up() -> None:
    """burst_sizes() records the learn call even when it is skipped, so the next Δ starts from it."""
    low = level_cfg(batch_size=50)
    top = level_cfg(batch_size=50)
    member = Member(index=0, cfg=None, rng=np.random.default_rng(0), env=None, eval_env=None,  # type: ignore[arg-type]
                    srd=SubgoalThreshold(np.array([0.1])), replay_low=replay_with(5), replay_top=replay_with(5), step_budget=1000)
    member.total_step = 300
    assert burst_sizes(member, top, low) == (0, 0)  # nothing to learn: buffers < batch
    assert member.last_learn_step == 300
    member.total_step = 340
    assert grad_steps(low, replay_with(60), member.total_step, member.last_learn_step) == 40


def test_training_mu_clamped() -> None:
    """The clamp of μ to [−3, 3] also holds in the training (torch) path: zero noise gives tanh(±3)."""
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(1))
    _set_actor_output(sac, 50.0, 0.0)
    mu, _ = sac._actor_dist(torch.zeros(1, 2, OBS_DIM), sac.actor.views())
    assert torch.equal(mu, torch.full_like(mu, 3.0))
    a, _ = sac._sample(torch.zeros(1, 2, OBS_DIM), torch.zeros(1, 2, ACT_DIM), sac.actor.views())
    torch.testing.assert_close(a, torch.full_like(a, math.tanh(3.0)))


def test_log_prob_saturated_action_uses_float32_eps() -> None:
    """μ = 3, σ = 6, noise = 3: x = 21, tanh²x = 1 in float32, so the correction is log(ε_f32) per dim."""
    sac = BatchedSAC(1, OBS_DIM, ACT_DIM, level_cfg(), gens(1))
    _set_actor_output(sac, 3.0, math.log(6.0))
    _, logp = sac._sample(torch.zeros(1, 1, OBS_DIM), torch.full((1, 1, ACT_DIM), 3.0), sac.actor.views())
    per_dim = -0.5 * 9.0 - math.log(6.0) - 0.5 * math.log(2 * math.pi) - math.log(2.0 ** -23)
    assert logp.item() == pytest.approx(ACT_DIM * per_dim, abs=1e-3)


def test_learner_stats_are_the_means_of_the_step_values_for_the_members_that_stepped() -> None:
    """Two steps: all members, then members 0 and 2. Each member's stats are its steps' mean α used,
    Q(s, a) and target y before the step, squared TD error and log π(ã|s) of the actor loss; member 1
    counts one step; taking the stats starts them again."""
    sac = _clamping_sac(True)
    expected: dict[int, list[list[float]]] = {k: [] for k in range(K3)}
    for seed, mask in ((30, [True, True, True]), (40, [True, False, True])):
        batch, noise_next, noise_now = _batch_k3(seed)
        with torch.no_grad():
            a_next, logp_next = _policy(list(sac.actor.views()), batch["obs_next"], noise_next)
            q_next = _q_both(list(sac.critic.views(sac.critic_target)), batch["obs_next"], a_next, True)
            y = batch["rew"] + 0.97 * (1 - batch["done"]) * (q_next.min(dim=1).values - sac.alpha * logp_next)
            q = _q_both(list(sac.critic.views()), batch["obs"], batch["act"], True)
            _, logp = _policy(list(sac.actor.views()), batch["obs"], noise_now)
        for k in np.flatnonzero(mask):
            expected[k].append([float(sac.alpha[k]), float(q[k].mean()), float(y[k].mean()),
                                float(((q[k] - y[k]) ** 2).mean()), float(logp[k].mean())])
        sac.update(batch, noise_next, noise_now, np.array(mask))
    stats = sac.take_stats(range(K3))
    for k in range(K3):
        assert stats[k]["grad_steps"] == len(expected[k]) == (1 if k == 1 else 2)
        want = np.mean(expected[k], axis=0)
        got = [stats[k][name] for name in LEARNER_STATS]
        np.testing.assert_allclose(got, want, rtol=1e-4, atol=1e-5)
    again = sac.take_stats([0])[0]
    assert again["grad_steps"] == 0 and all(math.isnan(again[name]) for name in LEARNER_STATS)
