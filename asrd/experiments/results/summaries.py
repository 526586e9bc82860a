"""The Markdown of ``asrd summarize``: per member of each run folder, its success over a window of
env steps, or its training in equal phases.

``window_table`` gives one row per member: the evaluations in the window and the mean eval and
train success over them (the window is, unless given, the paper's final one: the last
``runs.FINAL_FRACTION`` of the run's steps). ``phase_tables`` gives one table per member of its
training in N equal phases (``diagnose.member_phases``), followed by its learner's where the run
has ``learner.csv``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from asrd import runs

WINDOW_HEADER = ["| run | member | seed | quantile | window (env steps) | evaluations | mean eval success | mean train success |",
                 "|---|---|---|---|---|---|---|---|"]


def window_table(run_dirs: Sequence[Path], from_step: int | None = None, to_step: int | None = None) -> str:
    """One row per member of the run folders: its mean eval and train success between ``from_step``
    (default: the start of the final window) and ``to_step`` (default: the run's steps)."""
    lines = list(WINDOW_HEADER)
    for run_dir in run_dirs:
        config = runs.read_config(run_dir)
        rows = runs.read_metrics(run_dir)
        hi = to_step if to_step is not None else config["steps"]
        lo = from_step if from_step is not None else (1 - runs.FINAL_FRACTION) * config["steps"]
        for i, member in enumerate(config["members"]):
            n = sum(1 for r in rows if r["member"] == i and lo <= r["env_steps"] <= hi)
            ev = runs.window_means(rows, i, lo, hi, "eval_success")
            tr = runs.window_means(rows, i, lo, hi, "train_success")
            lines.append(f"| {run_dir.name} | {i} | {member['seed']} | {member['quantile']} | {lo:,.0f}–{hi:,.0f} | "
                         f"{n} | {ev:.3f} | {tr:.3f} |")
    return "\n".join(lines) + "\n"


def phase_tables(run_dirs: Sequence[Path], phases: int) -> str:
    """One Markdown table per member of the run folders: its training in ``phases`` equal phases."""
    from asrd.experiments.results import diagnose  # matplotlib and scipy: only this table needs them
    from asrd.experiments.results.aggregate import MemberRef

    lines: list[str] = []
    for run_dir in run_dirs:
        config = runs.read_config(run_dir)
        for i, member in enumerate(config["members"]):
            ref = MemberRef(run_dir, i, config["env"], config["algo"], int(config["steps"]), member)
            lines += [f"{run_dir.name}, member {i} (seed {member['seed']}, quantile {member['quantile']}, "
                      f"SRD multiplier {member.get('srd_multiplier', 1.0)}):", ""]
            lines += diagnose.PHASE_TABLE_HEADER + diagnose.phase_table(diagnose.member_phases(ref, phases)) + [""]
            learner = diagnose.learner_phases(ref, phases)
            if learner:
                lines += (["Its learner (learner.csv):", ""] + diagnose.LEARNER_TABLE_HEADER
                          + diagnose.learner_table(learner) + [""])
    return "\n".join(lines) + "\n"
