"""Raw env speed: steps per second of ``env.unwrapped.step`` with random actions on one core.

Actions are sampled up front (so sampling is not timed); the env is reset whenever an episode ends
(the resets are timed, as they are part of every training run). Envs whose module does not import
(e.g. not written yet) are skipped with a message.

    python benchmarks/env_speed.py [--steps 100000] [--envs drawbridge platforms] [--out results/envs/speed.md]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import envs  # noqa: E402


def pin_to_one_core() -> str:
    """Restrict this process to a single CPU (Linux); returns a description."""
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        return f"pinned to CPU {cpu}"
    return "not pinned (no sched_setaffinity)"


def measure(name: str, n_steps: int, seed: int = 0) -> dict:
    """Time ``n_steps`` random-action steps of one env; returns a result row."""
    env = envs.env_class(name)().unwrapped
    env.reset(seed=seed)
    space = env.action_space
    rng = np.random.default_rng(seed)
    actions = rng.uniform(space.low, space.high, size=(n_steps,) + space.shape).astype(space.dtype)
    step, reset = env.step, env.reset
    for a in actions[: min(1000, n_steps)]:  # warm-up
        _, _, terminated, truncated, _ = step(a)
        if terminated or truncated:
            reset()
    reset()
    episodes = 0
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = step(a)
        if terminated or truncated:
            reset()
            episodes += 1
    elapsed = time.perf_counter() - start
    env.close()
    return {"env": name, "steps": n_steps, "seconds": elapsed, "steps_per_s": n_steps / elapsed,
            "us_per_step": 1e6 * elapsed / n_steps, "episodes": episodes}


def markdown(rows: list[dict], skipped: list[tuple[str, str]], note: str) -> str:
    lines = [
        f"Raw env speed (random actions, `env.unwrapped.step`, one core, {note}; "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}).",
        "",
        "| env | steps | seconds | steps/s | µs/step | episodes ended |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['env']} | {r['steps']} | {r['seconds']:.2f} | {r['steps_per_s']:,.0f} | "
                     f"{r['us_per_step']:.1f} | {r['episodes']} |")
    for name, why in skipped:
        lines.append(f"| {name} | skipped: {why} | | | | |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="timed steps per env")
    parser.add_argument("--envs", nargs="*", default=list(envs.ENV_TABLE), help="env names (default: all)")
    parser.add_argument("--out", type=Path, default=None, help="also write the table as Markdown here")
    parser.add_argument("--no-pin", action="store_true", help="do not pin the process to one CPU")
    args = parser.parse_args(argv)
    note = "not pinned" if args.no_pin else pin_to_one_core()
    rows, skipped = [], []
    for name in args.envs:
        try:
            envs.env_class(name)
        except envs.UnknownEnvError:
            raise
        except Exception as exc:  # module missing or broken: skip it
            msg = f"{type(exc).__name__}: {exc}".splitlines()[0]
            print(f"skipping {name}: {msg}", file=sys.stderr)
            skipped.append((name, msg))
            continue
        row = measure(name, args.steps)
        rows.append(row)
        print(f"{name:12s} {row['steps_per_s']:12,.0f} steps/s  ({row['us_per_step']:.1f} µs/step)", flush=True)
    table = markdown(rows, skipped, note)
    print()
    print(table)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(table)
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
