"""The cost of one batched SAC gradient step, and the training speed it allows.

Training is bound by gradient updates: the original schedule fixes how many steps of which batch
size each env step buys (``grad_steps_per_env_step`` per level, every level on the env-step
count). For each env x algorithm this measures, in one process with one torch thread, the time of
one ``BatchedSAC`` step of each level (original network and batch sizes, real observation and
action sizes) at K members, and from it

    ceiling = 1 / Σ_levels g_level · (step time at K) / K        [agent-env-steps/s, aggregate]

the steps per second a K-member process could reach if env stepping, acting, relabeling and
sampling cost nothing and every gradient step were batched over all K members. The matmul work of a step (forward-pass equivalents: 4 actor, 12 critic) gives the
arithmetic rate achieved. It writes a Markdown table:

    python benchmarks/update_cost.py [--members 1 5 25] [--out results/benchmarks/update_cost.md]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import torch  # noqa: E402

from asrd.config import LevelConfig, resolve  # noqa: E402
from asrd.process import configure_training_process  # noqa: E402
from asrd.sac import BatchedSAC  # noqa: E402
from asrd.trainer import Trainer  # noqa: E402
from reference import ORIGINAL, vs_original, where_measured  # noqa: E402  (benchmarks/reference.py)
from throughput import cpu_name, machine_info  # noqa: E402  (benchmarks/throughput.py)


def step_seconds(k: int, obs_dim: int, act_dim: int, level: LevelConfig, repeats: int = 5) -> float:
    """Best-of-``repeats`` mean time of one batched step of k members on random data, with the
    non-finite check that follows every step in training."""
    g = torch.Generator().manual_seed(0)
    sac = BatchedSAC(k, obs_dim, act_dim, level, [torch.Generator().manual_seed(i) for i in range(k)])
    b = level.batch_size
    batch = {"obs": torch.randn(k, b, obs_dim, generator=g), "act": torch.rand(k, b, act_dim, generator=g) * 2 - 1,
             "rew": -torch.rand(k, b, generator=g), "done": (torch.rand(k, b, generator=g) < 0.1).float(),
             "obs_next": torch.randn(k, b, obs_dim, generator=g)}
    noise = (torch.randn(k, b, act_dim, generator=g), torch.randn(k, b, act_dim, generator=g))
    for _ in range(5):
        sac._step(batch, *noise)
    n = max(5, int(2000 / (k * b / 256)))  # about the same work per repeat for every size
    n = min(n, 200)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            sac._step(batch, *noise)
            sac.nonfinite()  # training checks every step
        best = min(best, (time.perf_counter() - start) / n)
    return best


def matmul_flops(obs_dim: int, act_dim: int, level: LevelConfig) -> float:
    """Multiply-adds ×2 of one member's step: 4 actor and 12 critic forward-pass equivalents."""
    def macs(sizes: list[int]) -> int:
        return sum(a * b for a, b in zip(sizes[:-1], sizes[1:]))
    hidden = list(level.hidden)
    actor = macs([obs_dim, *hidden, 2 * act_dim])
    critic = macs([obs_dim + act_dim, *hidden, 1])
    return 2.0 * level.batch_size * (4 * actor + 12 * critic)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--envs", nargs="+", default=["drawbridge", "platforms", "pendulum", "ur5reacher"])
    parser.add_argument("--algos", nargs="+", default=["hac", "hits"])
    parser.add_argument("--members", nargs="+", type=int, default=[1, 5, 25])
    parser.add_argument("--out", type=Path, default=Path("results/benchmarks/update_cost.md"))
    args = parser.parse_args()
    configure_training_process()
    lines = ["# Cost of one batched SAC step, and the speed it allows", "",
             f"Rebuilt by `python benchmarks/update_cost.py --members {' '.join(map(str, args.members))}`. "
             "One process, one torch thread, original network and batch sizes. 'step' is one gradient "
             "step of one level for K members; 'ceiling' is 1 / Σ g · step / K, the aggregate "
             "agent-env-steps/s a K-member process could reach if everything but the gradient steps "
             "were free and every step were batched over all K members; 'vs original' is that "
             "ceiling over the original's steps/s. GFLOP/s counts the matmul work only.", "",
             machine_info(), "",
             "| env | algo | K | low: batch, g, step (ms) | top: batch, g, step (ms) | ms per member-env-step | "
             "ceiling per member | aggregate ceiling | vs original | GFLOP/s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for env in args.envs:
        for algo in args.algos:
            cfg = resolve(env, algo, {"steps": 10_000}, [{"seed": 0}])
            lv = Trainer(cfg).levels
            dims = {"low": (lv.low_obs_dim, lv.low_act_dim, cfg.low), "top": (lv.top_obs_dim, lv.top_act_dim, cfg.top)}
            for k in args.members:
                cells, per_env_step, flops = [], 0.0, 0.0
                for name in ("low", "top"):
                    obs_dim, act_dim, level = dims[name]
                    t = step_seconds(k, obs_dim, act_dim, level)
                    g = level.grad_steps_per_env_step
                    per_env_step += g * t / k
                    flops += g * matmul_flops(obs_dim, act_dim, level)
                    cells.append(f"{level.batch_size}, {g:g}, {1e3 * t:.2f}")
                ceiling = 1.0 / per_env_step
                ratio = vs_original(ceiling, env, algo, cpu_name())
                lines.append(f"| {env} | {algo} | {k} | {cells[0]} | {cells[1]} | {1e3 * per_env_step:.3f} | "
                             f"{ceiling / k:.0f} | {ceiling:.0f} | {ratio} | {flops / per_env_step / 1e9:.0f} |")
                print(lines[-1], flush=True)
    lines += ["", f"Original (one process, {where_measured(cpu_name())}): "
              + "; ".join(f"{e} {a}: {v[0]} steps/s" for (e, a), v in ORIGINAL.items()), ""]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
