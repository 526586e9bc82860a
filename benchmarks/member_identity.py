"""Member independence on real runs: the same member trained in different processes gives the same numbers.

    python benchmarks/member_identity.py RUN_DIR OTHER [OTHER ...]

RUN_DIR is a trainer run folder (e.g. a tune-q folder's ``run/``); each OTHER is a run folder or a
sweep folder. For every member of RUN_DIR, every member of an OTHER run with the same run
configuration (all but the member list and how often it checkpoints: ``asrd.config.same_training``)
and the same member fields is compared with it: the rows of ``metrics.csv`` (all columns but the
timing ones) and of ``learner.csv`` over the evaluations both have, and the ended-subgoal records
over the env steps both reached. A member of another process, at another position and beside other
members, must give identical values: members share no data and no random stream.

That holds where the libraries that compute the floats are the same. Other versions can round
differently, and the runs then part where they first do: MuJoCo 4.1.0 and 4.2.0 train UR5Reacher to
other bits (``tests/fingerprints.json``). torch's AVX2 and AVX512 kernels have so far given the same
training bits (the fingerprints; fixed-SRD Platforms HiTS over 4.3 M env steps, 2026-12-25). The last column names what
differs in the two runs' ``versions`` records, so a verdict of DIFFERENT is not read as a broken
member where the hosts differ; the column before it says where each record first parts (the column,
the env step and the relative difference), so a difference in the last bits of a logged float is told
apart from runs that trained differently. The five ASRD members of a Pendulum HiTS process (window 50)
trained on an AVX2 host and on an AVX512 host log an ε or a mean subgoal distance that differs in its
last bits (relative 2e-16 to 5e-15) from 2 k-25 k env steps on, while their learner rows and
ended-subgoal records stay identical (100 evaluations each, 2026-12-25); trained on two AVX2 hosts,
the same process is identical in every column, those two included.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

from asrd import runs
from asrd.config import same_training
from asrd.experiments.sweeps import store
from asrd.trainer import read_run_config

TIMING = {"steps_per_s", "wall_time_s", "member", "round"}
# the versions fields that can change float results (not asrd_commit: refactors keep results bit-identical)
HOST_FIELDS = ("cpu", "torch_cpu_capability", "torch", "numpy", "mujoco", "pymunk", "gymnasium", "gymnasium-robotics")


def run_folders(path: Path) -> list[Path]:
    """``path`` if it is a run folder, else the run folders of the sweep folder ``path`` (none: an empty list)."""
    if runs.is_run_folder(path):
        return [path]
    procs = store.procs_dir(path)
    return sorted(p for p in procs.iterdir() if runs.is_run_folder(p)) if procs.is_dir() else []


def rows_of(run_dir: Path, member: int) -> list[dict[str, float]]:
    return [{k: v for k, v in r.items() if k not in TIMING} for r in runs.read_metrics(run_dir) if r["member"] == member]


def learner_of(run_dir: Path, member: int, up_to: float) -> list[dict[str, float]] | None:
    """The member's ``learner.csv`` rows to env step ``up_to``; None for a run written before the file existed."""
    if not (run_dir / "learner.csv").exists():
        return None
    return [{k: v for k, v in r.items() if k != "member"} for r in runs.read_learner(run_dir)
            if r["member"] == member and r["env_steps"] <= up_to]


def subgoals_of(run_dir: Path, member: int, up_to: float) -> dict[str, np.ndarray]:
    record = runs.read_subgoals(run_dir)
    keep = (record["member"] == member) & (record["env_step"] <= up_to)
    return {k: v[keep] for k, v in record.items() if k != "member"}


def _differs(a: float, b: float) -> bool:
    return a != b and not (a != a and b != b)  # NaN equals NaN (runs.same_rows)


def first_row_difference(name: str, mine: list[dict[str, float]], theirs: list[dict[str, float]]) -> str | None:
    """Where two members' rows of one record first differ: ``NAME COLUMN at env step N (relative R)``;
    None where they agree over the rows both have."""
    for a, b in zip(mine, theirs):
        for key in a:
            if key in b and _differs(a[key], b[key]):
                scale = max(abs(a[key]), abs(b[key]))
                relative = f"relative {abs(a[key] - b[key]) / scale:.1g}" if scale and math.isfinite(scale) else "NaN on one side"
                return f"{name} {key} at env step {a['env_steps']:,.0f} ({relative})"
    return None


def first_subgoal_difference(mine: dict[str, np.ndarray], theirs: dict[str, np.ndarray]) -> str | None:
    """The first ended subgoal whose record differs: ``subgoals FIELD of ended subgoal K (env step N)``."""
    n = min(len(mine["env_step"]), len(theirs["env_step"]))
    firsts = []
    for key in mine:
        rows = np.flatnonzero(np.any((mine[key][:n] != theirs[key][:n]).reshape(n, -1), axis=1))
        if len(rows):
            firsts.append((int(rows[0]), key))
    if not firsts:
        return None if len(mine["env_step"]) == len(theirs["env_step"]) else "subgoals: not as many ended subgoals"
    k, key = min(firsts)
    return f"subgoals {key} of ended subgoal {k + 1:,} (env step {mine['env_step'][k]:,})"


def host_values(run_dir: Path) -> dict[str, str]:
    """Per field of HOST_FIELDS, the values over the run's recorded starts (``a + b`` where a resume
    ran on another host); a field no start recorded is left out."""
    recorded = runs.recorded_versions(run_dir)
    values = {k: list(dict.fromkeys(str(v[k]) for v in recorded if k in v)) for k in HOST_FIELDS}
    return {k: " + ".join(vs) for k, vs in values.items() if vs}


def host_difference(mine: dict[str, str], theirs: dict[str, str]) -> str:
    """The fields of two runs' ``host_values`` that both record and on which they differ, e.g.
    ``torch_cpu_capability AVX512 / AVX2`` (a run written before a field existed does not record it)."""
    both = [k for k in HOST_FIELDS if k in mine and k in theirs]
    if "torch_cpu_capability" not in both:
        return "host not recorded"
    return ", ".join(f"{k} {mine[k]} / {theirs[k]}" for k in both if mine[k] != theirs[k]) or "none"


def compare(run_dir: Path, others: list[Path]) -> list[str]:
    cfg = read_run_config(run_dir)
    mine_host = host_values(run_dir)
    same_run = [(other, other_cfg, host_difference(mine_host, host_values(other)))
                for other, other_cfg in ((o, read_run_config(o)) for o in others)
                if same_training(dataclasses.replace(other_cfg, members=()), dataclasses.replace(cfg, members=()))]
    lines = []
    for i, member in enumerate(cfg.members):
        mine = rows_of(run_dir, i)
        for other, other_cfg, host in same_run:
            for j, theirs_cfg in enumerate(other_cfg.members):
                if theirs_cfg != member:
                    continue
                theirs = rows_of(other, j)
                n = min(len(mine), len(theirs))
                up_to = min(mine[n - 1]["env_steps"], theirs[n - 1]["env_steps"]) if n else 0
                same_rows = n > 0 and runs.same_rows(mine[:n], theirs[:n])
                a, b = subgoals_of(run_dir, i, up_to), subgoals_of(other, j, up_to)
                same_subgoals = all(np.array_equal(a[k], b[k]) for k in a)
                mine_learner, theirs_learner = learner_of(run_dir, i, up_to), learner_of(other, j, up_to)
                same_learner = _same_learner(mine_learner, theirs_learner)
                verdict = "identical" if same_rows and same_subgoals and same_learner else "DIFFERENT"
                parts = [first_row_difference("metrics.csv", mine[:n], theirs[:n]),
                         None if same_learner else first_row_difference("learner.csv", mine_learner, theirs_learner)
                         or "learner.csv: not as many rows",
                         None if same_subgoals else first_subgoal_difference(a, b)]
                where = "; ".join(p for p in parts if p) or "—"
                lines.append(f"| {member.quantile} | {member.seed} | {i} | {other.name} member {j} | {n} evaluations "
                             f"to env step {up_to:,.0f}, {len(a['env_step']):,} ended subgoals | {verdict} | {where} | {host} |")
    return lines


def _same_learner(mine: list[dict[str, float]] | None, theirs: list[dict[str, float]] | None) -> bool:
    """Equal rows (``runs.same_rows``); a run written before ``learner.csv`` existed is compared on
    the other records only."""
    return mine is None or theirs is None or runs.same_rows(mine, theirs)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("others", type=Path, nargs="+")
    args = parser.parse_args(argv)
    if not runs.is_run_folder(args.run_dir):
        print(f"run_dir: {args.run_dir} is not a run folder (no config.yaml); a sweep folder's are under procs/",
              file=sys.stderr)
        return 2
    others = []
    for path in args.others:
        found = run_folders(path)
        if not found:
            print(f"others: {path} is neither a run folder nor a sweep folder with run folders under procs/",
                  file=sys.stderr)
            return 2
        others += found
    lines = compare(args.run_dir, others)
    print("| q | seed | member | the same member elsewhere | compared | result | where they first part "
          "| host or versions that differ |\n|---|---|---|---|---|---|---|---|")
    print("\n".join(lines) if lines else "| no member of the other folders has the same configuration | | | | | | | |")
    return 0 if lines and all("| identical |" in line for line in lines) else 1


if __name__ == "__main__":
    sys.exit(main())
