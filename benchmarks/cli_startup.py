"""Start-up of the command line: the wall time of ``asrd --help`` and ``asrd envs``, and what they import.

Each command runs ``--runs`` times in a fresh interpreter, output discarded; the table gives the
median and the fastest run, and the load average of the machine before and after (other work on
the machine slows every run; the fastest is the least disturbed). One more run of each under
``python -X importtime`` gives the modules it imports after the interpreter's own start-up, how
many, whether scipy, matplotlib, torch or an env package (gymnasium, MuJoCo, pymunk) is among
them, and its slowest top-level imports. The commands are those of the tree at ``--root`` (default:
this repository), run as ``python -m asrd_cli.main`` there, which imports what the ``asrd`` script
imports. It writes a Markdown table:

    python benchmarks/cli_startup.py [--runs 10] [--root .] [--out results/benchmarks/cli_startup.md]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = (("--help",), ("envs",))
WATCHED = ("scipy", "matplotlib", "torch", "gymnasium", "mujoco", "pymunk")
SLOWEST = 5


@dataclass(frozen=True)
class Imports:
    """What one run of a command imported: module names in import order, and each top-level
    import's cumulative time in seconds."""

    modules: tuple[str, ...]
    top_level: dict[str, float]

    def has(self, package: str) -> bool:
        return any(m == package or m.startswith(package + ".") for m in self.modules)


def command(args: tuple[str, ...]) -> list[str]:
    return [sys.executable, "-m", "asrd_cli.main", *args]


def environment(root: Path) -> dict[str, str]:
    """This process's environment with ``root`` first on the import path."""
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "PYTHONPATH": str(root) if not path else f"{root}{os.pathsep}{path}"}


def wall_times(args: tuple[str, ...], runs: int, root: Path) -> list[float]:
    """Seconds of ``runs`` runs of ``asrd ARGS``, each in a fresh interpreter."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command(args), cwd=root, env=environment(root), check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return times


def imports(args: tuple[str, ...], root: Path) -> Imports:
    """The modules ``asrd ARGS`` imports, from ``python -X importtime`` (its lines: self and cumulative
    microseconds, then the module name indented by its depth)."""
    done = subprocess.run([sys.executable, "-X", "importtime", *command(args)[1:]], cwd=root, env=environment(root),
                          check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    modules, top = [], {}
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "[us]" in line:
            continue
        _, cumulative, name = line[len("import time:"):].split("|")
        modules.append(name.strip())
        if not name.startswith("  "):  # one space after the bar: a top-level import
            top[name.strip()] = int(cumulative) / 1e6
    return Imports(tuple(modules), top)


def commit(root: Path) -> str:
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "asrd", "asrd_cli", "envs"], cwd=root,
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{head} with uncommitted changes to asrd/, asrd_cli/ or envs/" if dirty else head


def machine_info() -> str:
    from asrd.device import cpu_model  # this process only: the commands it times run in fresh ones

    return f"- CPU: {cpu_model()}, {os.cpu_count()} cores; Python {platform.python_version()}"


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def markdown(rows: list[tuple[tuple[str, ...], list[float], Imports]], args: argparse.Namespace, loads: tuple[str, str],
             root: Path) -> str:
    lines = [
        "# Start-up of the command line",
        "",
        f"Rebuilt by `python benchmarks/cli_startup.py --runs {args.runs}`. Wall time of each command in a fresh "
        "interpreter (`python -m asrd_cli.main`, output discarded), from start to exit; the modules are those it "
        "imports after the interpreter's own start-up (`python -X importtime`), top-level imports with their "
        "cumulative time.",
        "",
        machine_info(),
        f"- This file: measured at commit {commit(root)}; load average (1, 5, 15 min) {loads[0]} before, {loads[1]} "
        "after: other processes shared the cores, so the fastest run is the least disturbed one.",
        "",
        "| command | runs | median (s) | fastest (s) | modules imported | " + " | ".join(WATCHED) + " |",
        "|---|---|---|---|---|" + "---|" * len(WATCHED),
    ]
    for cmd, times, found in rows:
        flags = " | ".join("yes" if found.has(p) else "no" for p in WATCHED)
        lines.append(f"| `asrd {' '.join(cmd)}` | {len(times)} | {statistics.median(times):.2f} | {min(times):.2f} | "
                     f"{len(found.modules)} | {flags} |")
    lines.append("")
    for cmd, _, found in rows:
        slowest = sorted(found.top_level.items(), key=lambda item: -item[1])[:SLOWEST]
        lines.append(f"Slowest top-level imports of `asrd {' '.join(cmd)}`: "
                     + ", ".join(f"{name} {seconds:.3f} s" for name, seconds in slowest) + ".")
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="Runs of each command.")
    parser.add_argument("--root", type=Path, default=ROOT, help="The tree whose command line is measured.")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "cli_startup.md")
    args = parser.parse_args()
    root = args.root.resolve()
    before = load()
    rows = [(cmd, wall_times(cmd, args.runs, root), imports(cmd, root)) for cmd in COMMANDS]
    text = markdown(rows, args, (before, load()), root)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
