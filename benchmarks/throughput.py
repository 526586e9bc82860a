"""Training throughput: env steps per second while training, per env x algorithm and member count.

For each env x algorithm (original hyperparameters) and each K in ``--members``, in a fresh
process with one torch thread:
1. warm up by collecting training episodes without learning until every member's buffers can feed
   a batch and ``learning_starts`` has passed (the Platforms presets wait 20 000 steps;
   ``--max-learning-starts`` caps that wait), then count learning from there: the cost of a step
   once learning runs is what is measured;
2. time ``--window-episodes`` training rounds with their learning bursts (no evaluation);
3. profile one more round with cProfile to split the time into env stepping, acting, replay + HER,
   sampling and gradient updates;
4. report the peak RSS of the process.

It writes a Markdown table (``--out``, default ``results/benchmarks/throughput.md``) with machine
information and versions. It is a benchmark, not a test:

    python benchmarks/throughput.py [--envs drawbridge ...] [--algos hac hits] [--members 1 5 25]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import pstats  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from reference import ORIGINAL, ORIGINAL_CPU, vs_original, where_measured  # noqa: E402  (benchmarks/reference.py)

# a key with a colon names one function exactly (file:function); a key without one, a file or folder
CATEGORIES = {
    "env": ("envs/",),
    "acting": ("sac.py:act", "sac.py:_act_on_device", "nets.py:mlp_forward_numpy"),
    "replay+HER": ("her.py", "replay.py:add", "replay.py:add_episode"),
    "sampling": ("learner.py:_batch",),
    "updates": ("sac.py:update", "sac.py:update_members"),
}


def _in_category(filename: str, func: str, keys: tuple[str, ...]) -> bool:
    """Whether the function ``func`` of ``filename`` is one of ``keys`` (``file:function`` matches that
    function only: ``sac.py:act`` is not ``actor_grad``, an update)."""
    return any(f"{filename}:{func}".endswith(f"/{k}") if ":" in k else k in filename for k in keys)


def _category_times(stats: pstats.Stats) -> dict[str, float]:
    """Cumulative time of the outermost functions of each category (no double counting)."""
    out = {k: 0.0 for k in CATEGORIES}
    for (filename, _line, func), (_cc, _nc, _tt, ct, callers) in stats.stats.items():  # type: ignore[attr-defined]
        for cat, keys in CATEGORIES.items():
            if _in_category(filename, func, keys):
                caller_in_cat = any(_in_category(cf, cfn, keys) for (cf, _cl, cfn) in callers)
                if not caller_in_cat:
                    out[cat] += ct
                break
    return out


def measure(env: str, algo: str, k: int, window_rounds: int, max_ls: int) -> dict:
    from asrd.config import resolve
    from asrd.process import configure_training_process
    from asrd.provenance import peak_rss_mb
    from asrd.trainer import Trainer

    configure_training_process()
    probe = resolve(env, algo)
    overrides = {"steps": 10**9, "test_frequency": 10**9,
                 "low.learning_starts": min(probe.low.learning_starts, max_ls),
                 "top.learning_starts": min(probe.top.learning_starts, max_ls)}
    cfg = resolve(env, algo, overrides, [{"seed": s} for s in range(k)])
    trainer = Trainer(cfg)

    def learning_everywhere() -> bool:
        return all(len(m.replay_low) >= cfg.low.batch_size and len(m.replay_top) >= cfg.top.batch_size
                   and m.total_step > max(cfg.low.learning_starts, cfg.top.learning_starts) for m in trainer.members)

    warm_start = time.perf_counter()
    while not learning_everywhere():
        trainer.collector.run(trainer.members, training=True)
    for m in trainer.members:
        m.last_learn_step = m.total_step
    trainer.train_round()  # one full round with its bursts, after learning started
    warmup_s = time.perf_counter() - warm_start
    steps0 = sum(m.total_step for m in trainer.members)
    start = time.perf_counter()
    for _ in range(window_rounds):
        trainer.train_round()
    elapsed = time.perf_counter() - start
    steps = sum(m.total_step for m in trainer.members) - steps0
    profiler = cProfile.Profile()
    profiler.enable()
    trainer.train_round()
    profiler.disable()
    stats = pstats.Stats(profiler)
    cats = _category_times(stats)
    total = stats.total_tt  # type: ignore[attr-defined]
    shares = {c: t / total for c, t in cats.items()}
    shares["other"] = max(0.0, 1.0 - sum(shares.values()))
    rss_gb = peak_rss_mb() / 1024
    return {"env": env, "algo": algo, "members": k, "aggregate_steps_per_s": steps / elapsed,
            "per_member_steps_per_s": steps / elapsed / k, "window_s": elapsed, "window_steps": steps,
            "warmup_s": warmup_s, "shares": shares, "peak_rss_gb": rss_gb}


def cpu_name() -> str:
    """The CPU's model name from /proc/cpuinfo (``unknown`` where there is none)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def machine_info() -> str:
    import numpy
    import torch

    return (f"- CPU: {cpu_name()}, {os.cpu_count()} cores; Python {platform.python_version()}, torch {torch.__version__}, "
            f"numpy {numpy.__version__}; one torch thread per process")


def markdown(rows: list[dict], args: argparse.Namespace) -> str:
    cpu = cpu_name()
    lines = [
        "# Training throughput", "",
        "Rebuilt by `python benchmarks/throughput.py` "
        f"(`--members {' '.join(map(str, args.members))} --window-episodes {args.window_episodes}`).", "",
        machine_info(),
        "- Each row: a fresh process with one torch thread, original hyperparameters, no evaluation, measured over "
        f"{args.window_episodes} training rounds (episodes of every member, with their learning bursts) "
        "after learning has started.",
        f"- Platforms' 20 000-step `learning_starts` is capped at {args.max_learning_starts} for the warm-up.",
        ("- 'vs original': aggregate agent-env-steps/s over the original implementation's steps/s on this machine."
         if cpu == ORIGINAL_CPU else
         f"- 'vs original': not shown: the original implementation was measured on another CPU ({ORIGINAL_CPU})."), "",
        "| env | algo | K | steps/s per member | aggregate steps/s | vs original | peak RSS (GB) | env | acting | replay+HER | sampling | updates | other |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ratio = vs_original(r["aggregate_steps_per_s"], r["env"], r["algo"], cpu)
        s = r["shares"]
        lines.append(
            f"| {r['env']} | {r['algo']} | {r['members']} | {r['per_member_steps_per_s']:.0f} | "
            f"{r['aggregate_steps_per_s']:.0f} | {ratio} | {r['peak_rss_gb']:.2f} | "
            + " | ".join(f"{100 * s[c]:.0f}%" for c in ("env", "acting", "replay+HER", "sampling", "updates", "other"))
            + " |")
    lines += ["", f"Reference (the original code on {where_measured(cpu)}, one process, "
              "after learning started): "
              + "; ".join(f"{e} {a}: {v[0]} steps/s, {v[1]} GB" for (e, a), v in ORIGINAL.items()), ""]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--envs", nargs="+", default=["drawbridge", "platforms", "pendulum", "ur5reacher"])
    parser.add_argument("--algos", nargs="+", default=["hac", "hits"])
    parser.add_argument("--members", nargs="+", type=int, default=[1, 5, 25])
    parser.add_argument("--window-episodes", type=int, default=3)
    parser.add_argument("--max-learning-starts", type=int, default=2000)
    parser.add_argument("--out", type=Path, default=Path("results/benchmarks/throughput.md"))
    parser.add_argument("--one", nargs=3, metavar=("ENV", "ALGO", "K"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:  # child process: one measurement, printed as JSON
        env, algo, k = args.one
        print(json.dumps(measure(env, algo, int(k), args.window_episodes, args.max_learning_starts)))
        return
    rows = []
    for env in args.envs:
        for algo in args.algos:
            for k in args.members:
                cmd = [sys.executable, __file__, "--one", env, algo, str(k), "--window-episodes",
                       str(args.window_episodes), "--max-learning-starts", str(args.max_learning_starts)]
                result = subprocess.run(cmd, capture_output=True, text=True, check=True)
                row = json.loads(result.stdout.strip().splitlines()[-1])
                rows.append(row)
                print(f"{env:11s} {algo:4s} K={k:<3d} {row['per_member_steps_per_s']:8.0f} steps/s/member "
                      f"{row['aggregate_steps_per_s']:8.0f} aggregate  RSS {row['peak_rss_gb']:.2f} GB", flush=True)
                args.out.parent.mkdir(parents=True, exist_ok=True)
                args.out.write_text(markdown(rows, args))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
