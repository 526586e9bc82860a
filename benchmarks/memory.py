"""Peak memory of real trainer processes beside the estimate of ``asrd.experiments.sweeps.memory``.

1. **Overhead**: for each env x algorithm, ``asrd train`` with K = 1 and K = ``--members`` members
   for ``--steps`` steps with learning (its replay is a few MINIMUM-size chunks). With the
   estimator's replay term taken off, the peak RSS of K = 1 is BASE + PER_MEMBER, and the growth
   from 1 to K members gives PER_MEMBER; the largest values over the rows are what
   ``memory.BASE_BYTES`` and ``memory.PER_MEMBER_BYTES`` should be at least.
2. **Check**: a run whose buffers grow measurably (``--check-steps`` steps of Platforms HiTS with
   ``--members`` members, collecting without learning so that it stays short) against the
   estimate.

Each run is a fresh process (its ``summary.json`` records ``peak_rss_mb``). It writes a Markdown
report (``--out``, default ``results/benchmarks/memory.md``). A benchmark, not a test:

    python benchmarks/memory.py [--envs drawbridge ...] [--members 4] [--steps 1000] [--check-steps 60000]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from asrd import config as asrd_config
from asrd.experiments.sweeps import memory

ROOT = Path(__file__).resolve().parents[1]
LEARN = {"low.learning_starts": 100, "top.learning_starts": 100, "test_frequency": 10**6, "n_test_episodes": 1}


def peak_rss_mb(env: str, algo: str, members: int, steps: int, overrides: dict) -> float:
    """Train in a fresh process; the peak RSS it recorded."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        cmd = [sys.executable, "-m", "asrd_cli.main", "train", "--env", env, "--algo", algo,
               "--seeds", f"0-{members - 1}", "--steps", str(steps), "--out", str(out)]
        for key, value in overrides.items():
            cmd += ["--set", f"{key}={value}"]
        subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
        return json.loads((out / "summary.json").read_text())["peak_rss_mb"]


def estimate(env: str, algo: str, members: int, steps: int, overrides: dict) -> memory.ProcessMemory:
    return memory.estimate(asrd_config.resolve(env, algo, {**overrides, "steps": steps},
                                               [{"seed": s} for s in range(members)]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", nargs="+", default=["drawbridge", "platforms", "pendulum", "ur5reacher"])
    ap.add_argument("--algos", nargs="+", default=["hac", "hits"])
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--check-steps", type=int, default=60000)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "memory.md")
    args = ap.parse_args()
    mb = memory.MB
    k = args.members
    lines = ["# Peak memory per trainer process", "",
             f"Rebuilt by `python benchmarks/memory.py --members {k} --steps {args.steps} "
             f"--check-steps {args.check_steps}`; every row is a fresh process (peak RSS from its `summary.json`).",
             "", "## Overhead beside the replay", "",
             f"| env | algo | peak RSS K=1 (MB) | peak RSS K={k} (MB) | replay estimate K={k} (MB) | "
             "BASE (MB) | PER_MEMBER (MB) |", "|---|---|---|---|---|---|---|"]
    bases, pers = [], []
    for env in args.envs:
        for algo in args.algos:
            rss = {n: peak_rss_mb(env, algo, n, args.steps, LEARN) for n in (1, k)}
            replay = {n: n * (estimate(env, algo, n, args.steps, LEARN).member_bytes - memory.PER_MEMBER_BYTES) / mb
                      for n in (1, k)}
            per = ((rss[k] - replay[k]) - (rss[1] - replay[1])) / (k - 1)
            base = rss[1] - replay[1] - per
            bases.append(base)
            pers.append(per)
            lines.append(f"| {env} | {algo} | {rss[1]:.0f} | {rss[k]:.0f} | {replay[k]:.0f} | {base:.0f} | {per:.1f} |")
            print(lines[-1], flush=True)
    lines += ["", f"Largest: BASE {max(bases):.0f} MB, PER_MEMBER {max(pers):.1f} MB; the estimator uses "
              f"BASE {memory.BASE_BYTES // mb} MB and PER_MEMBER {memory.PER_MEMBER_BYTES // mb} MB.", "",
              "## Estimate against a run whose buffers grow", ""]
    collect = {"low.learning_starts": 10**9, "top.learning_starts": 10**9, "test_frequency": 10**6,
               "n_test_episodes": 1}
    rss = peak_rss_mb("platforms", "hits", k, args.check_steps, collect)
    est = estimate("platforms", "hits", k, args.check_steps, collect)
    lines += [f"Platforms HiTS, {k} members, {args.check_steps:,} steps each, collecting without learning "
              "(checkpoints every 20 rounds and at the end):", "",
              f"- estimated peak {est.peak_bytes / mb:.0f} MB (replay {k} x {est.replay_bytes / mb:.1f} MB allocated, "
              f"resume term {k} x {est.resume_bytes / mb:.1f} MB, overhead "
              f"{(memory.BASE_BYTES + k * memory.PER_MEMBER_BYTES) / mb:.0f} MB);",
              f"- measured peak RSS {rss:.0f} MB: the estimate is {est.peak_bytes / mb / rss:.2f} x the measurement."]
    print("\n".join(lines[-3:]))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
