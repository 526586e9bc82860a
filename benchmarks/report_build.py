"""How long ``asrd report`` takes to build REPORT.md from the committed results, with and without the
per-process memory of sound run folders (``asrd.runs.check_run_folder``).

Each variant runs ``--runs`` times, each in a fresh interpreter: it builds the report text from
``paper/claims.yaml`` and ``results/`` of the tree at ``--root`` (default: this repository) and
writes nothing. "remembered" is the library as it is. "read every time" sets ``runs.SETTLED_S`` to
10¹² s, so no folder ever counts as settled and every check reads the whole folder again, as
before the memory existed. The table gives, per variant, the median wall and CPU time, how many
times a run folder was read in full, whether the text equals the committed REPORT.md, and the
load average before and after (other work on the machine slows every run). It writes a Markdown
table:

    python benchmarks/report_build.py [--runs 1] [--root .] [--out results/benchmarks/report_build.md]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Run in a fresh interpreter at the tree's root; prints one JSON object.
PROBE = """
import json, sys, time
from pathlib import Path
from asrd import runs
from asrd.experiments import reproduce
from asrd.experiments.report import build
if sys.argv[1] == "read every time":
    runs.SETTLED_S = 1e12  # no file is that old: nothing is remembered
reads = 0
read = runs._read_run_folder
def counted(run_dir):
    global reads
    reads += 1
    read(run_dir)
runs._read_run_folder = counted
wall, cpu = time.perf_counter(), time.process_time()
text = build.build_report(Path("paper/claims.yaml"), reproduce.paper_dir(), Path("results"))
print(json.dumps({"wall_s": time.perf_counter() - wall, "cpu_s": time.process_time() - cpu, "reads": reads,
                  "identical": text == Path("results/REPORT.md").read_text()}))
"""

VARIANTS = ("remembered", "read every time")


def measure(root: Path, variant: str) -> dict[str, float]:
    out = subprocess.run([sys.executable, "-c", PROBE, variant], cwd=root, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(root)})
    if out.returncode != 0:
        raise SystemExit(f"{variant}: the probe failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--root", type=Path, default=ROOT)
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "report_build.md")
    args = parser.parse_args()
    rows = []
    for variant in VARIANTS:
        load_before = os.getloadavg()[0]
        found = [measure(args.root, variant) for _ in range(args.runs)]
        rows.append((variant, found, load_before, os.getloadavg()[0]))
    lines = [f"# `asrd report`: building REPORT.md from the committed results ({time.strftime('%Y-%m-%d')})", "",
             f"`python benchmarks/report_build.py --runs {args.runs}` on {platform.node() or 'this host'} "
             f"({os.cpu_count()} cores, Python {platform.python_version()}); median of {args.runs} run(s) "
             "per variant, each in a fresh interpreter.", "",
             "| variant | wall s | CPU s | run folders read in full | text = REPORT.md | load before / after |",
             "|---|---|---|---|---|---|"]
    for variant, found, before, after in rows:
        med = lambda k: statistics.median(f[k] for f in found)  # noqa: E731
        lines.append(f"| {variant} | {med('wall_s'):.1f} | {med('cpu_s'):.1f} | {int(med('reads'))} | "
                     f"{'yes' if all(f['identical'] for f in found) else 'no'} | {before:.2f} / {after:.2f} |")
    text = "\n".join(lines) + "\n"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
