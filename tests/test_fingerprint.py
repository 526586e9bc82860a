"""Fixed-seed fingerprints: a change that alters training results is seen at once.

Each scenario trains two members (fixed SRD and ASRD with a small window, so the adaptive
threshold acts) for a few thousand env steps with small batches, so both levels learn. Its
fingerprint has two parts:

- ``sha256``: a hash of every byte of the final state (network rows, optimiser moments, α,
  replay contents, ASRD windows, metrics), recorded per CPU kernel family (the capability
  torch reports, e.g. AVX2 or AVX512), torch version and the versions of mujoco, numpy and
  pymunk (``host_key``). Where this host's key is recorded, the run must match it bit for bit.
- ``summary``: a few hundred statistics of the same state (sums, norms and fixed random
  projections per block), compared with a relative tolerance of 1e-3 on every host. Kernels
  that round differently move these by far less than that in runs this short; a change of
  formula, of a hyperparameter or of the order of the random draws moves them by orders of
  magnitude more (``test_the_summary_tells_a_changed_draw_order_apart`` checks it).

After an intended change of results, record the new fingerprints with
``python tests/test_fingerprint.py --record`` and say in the commit which results it invalidates.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from asrd.config import resolve
from asrd.trainer import Trainer, versions

RECORD = Path(__file__).with_name("fingerprints.json")
RTOL = 1e-3
SMALL = {"low.batch_size": 64, "top.batch_size": 32, "low.grad_steps_per_env_step": 0.05,
         "top.grad_steps_per_env_step": 0.05, "test_frequency": 2, "n_test_episodes": 1,
         "low.learning_starts": 0, "top.learning_starts": 0}
SCENARIOS: dict[str, tuple[str, str, int]] = {  # name: (env, algo, env steps)
    "drawbridge-hac": ("drawbridge", "hac", 5000),
    "drawbridge-hits": ("drawbridge", "hits", 3000),
    "pendulum-hac": ("pendulum", "hac", 3000),
    "platforms-hits": ("platforms", "hits", 2000),
    "ur5reacher-hits": ("ur5reacher", "hits", 1800),
}
MEMBERS = [{"seed": 11}, {"seed": 12, "quantile": 0.3, "window": 5}]


BIT_DECIDING = ("mujoco", "numpy", "pymunk")  # libraries besides torch whose releases may round differently


def host_key() -> str:
    """What decides the bits of a run besides our code: torch's kernel family and version, and the versions
    of the libraries the envs and buffers compute with (mujoco 4.1.0 and 4.2.0 train UR5Reacher to states
    that agree to 1e-3 but not bit for bit)."""
    recorded = versions()  # what every run folder's starts.jsonl records
    return "/".join([recorded["torch_cpu_capability"]] + [f"{name}-{recorded[name]}" for name in ("torch", *BIT_DECIDING)])


def trained(name: str, overrides: dict[str, Any] | None = None) -> Trainer:
    env, algo, steps = SCENARIOS[name]
    cfg = resolve(env, algo, {**SMALL, "steps": steps, **(overrides or {})}, MEMBERS)
    trainer = Trainer(cfg)
    trainer.run()
    return trainer


def state_blocks(trainer: Trainer) -> dict[str, np.ndarray]:
    """Every array of the final training state, by name, in a fixed order."""
    out: dict[str, np.ndarray] = {}
    for level_name, sac in (("top", trainer.top), ("low", trainer.low)):
        out[f"{level_name}.actor"] = sac.actor.flat.detach().numpy()
        out[f"{level_name}.critic"] = sac.critic.flat.detach().numpy()
        out[f"{level_name}.critic_target"] = sac.critic_target.numpy()
        out[f"{level_name}.critic_adam_m"] = sac.critic_opt.m.numpy()
        out[f"{level_name}.actor_adam_v"] = sac.actor_opt.v.numpy()
        out[f"{level_name}.log_alpha"] = sac.log_alpha.numpy()
    for m in trainer.members:
        for level_name, replay in (("low", m.replay_low), ("top", m.replay_top)):
            for key, arr in replay.data.items():
                out[f"m{m.index}.replay_{level_name}.{key}"] = np.asarray(arr[: len(replay)])
        out[f"m{m.index}.srd"] = m.srd.window_contents()
        out[f"m{m.index}.epsilon"] = m.srd.epsilon()
    keys = ["env_steps", "eval_success", "train_success", "eval_return", "n_subgoals", "mean_subgoal_distance"]
    out["metrics"] = np.array([[r[k] for k in keys] for r in trainer.metrics], np.float64)
    return out


def sha256(blocks: dict[str, np.ndarray]) -> str:
    h = hashlib.sha256()
    for key, arr in blocks.items():
        h.update(key.encode())
        h.update(np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def summary(blocks: dict[str, np.ndarray]) -> dict[str, list[float]]:
    """Per block: size, sum, sum of |x|, L2 norm, and four fixed random projections.

    Optimiser moments are left out (they are in the hash): they track the latest gradients,
    which rounding moves relatively more than the parameters they produce.
    """
    out = {}
    for key, arr in blocks.items():
        if "_adam_" in key:
            continue
        x = np.nan_to_num(np.asarray(arr, np.float64).ravel(), nan=-7.0)
        proj = np.random.default_rng(0).standard_normal((4, x.size)) @ x if x.size else np.zeros(4)
        out[key] = [float(x.size), float(x.sum()), float(np.abs(x).sum()), float(np.linalg.norm(x)), *map(float, proj)]
    return out


def max_relative_difference(a: dict[str, list[float]], b: dict[str, list[float]]) -> tuple[float, str]:
    """The largest |a − b| / (|b| + scale) over all statistics, with the block where it occurs."""
    if a.keys() != b.keys():
        return float("inf"), f"blocks differ: {sorted(set(a) ^ set(b))}"
    worst, where = 0.0, ""
    for key in b:
        scale = max(abs(v) for v in b[key]) + 1e-12
        for va, vb in zip(a[key], b[key]):
            d = abs(va - vb) / (abs(vb) + 1e-3 * scale)
            if d > worst:
                worst, where = d, key
    return worst, where


def load_record() -> dict[str, Any]:
    return json.loads(RECORD.read_text())


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_fingerprint(name: str) -> None:
    record = load_record()[name]
    blocks = state_blocks(trained(name))
    worst, where = max_relative_difference(summary(blocks), record["summary"])
    assert worst < RTOL, f"{name}: training results changed (relative difference {worst:.3g} in {where})"
    exact = record["sha256"].get(host_key())
    if exact is not None:
        assert sha256(blocks) == exact, f"{name}: training results are no longer bit-identical on {host_key()}"


def test_the_summary_tells_a_changed_draw_order_apart() -> None:
    """One more draw from member 0's stream before training moves the summary far past RTOL."""
    name = "drawbridge-hac"
    env, algo, steps = SCENARIOS[name]
    trainer = Trainer(resolve(env, algo, {**SMALL, "steps": steps}, MEMBERS))
    trainer.members[0].rng.random()
    trainer.run()
    worst, _ = max_relative_difference(summary(state_blocks(trainer)), load_record()[name]["summary"])
    assert worst > 100 * RTOL


def record() -> None:
    """Write the fingerprints of this host (keeping the exact hashes recorded on other hosts)."""
    old = load_record() if RECORD.exists() else {}
    out = {}
    for name in SCENARIOS:
        blocks = state_blocks(trained(name))
        hashes = dict(old.get(name, {}).get("sha256", {}))
        reference = summary(blocks)
        if old.get(name) and max_relative_difference(reference, old[name]["summary"])[0] >= RTOL:
            hashes = {}  # results changed: hashes of other hosts are stale
        elif old.get(name):
            reference = old[name]["summary"]  # the same results: keep the summary the other hashes agree with
        hashes[host_key()] = sha256(blocks)
        out[name] = {"env": SCENARIOS[name][0], "algo": SCENARIOS[name][1], "steps": SCENARIOS[name][2],
                     "sha256": hashes, "summary": reference}
        print(f"{name}: {hashes[host_key()][:16]}")
    RECORD.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    if sys.argv[1:] != ["--record"]:
        sys.exit("usage: python tests/test_fingerprint.py --record")
    torch.set_num_threads(1)
    record()
