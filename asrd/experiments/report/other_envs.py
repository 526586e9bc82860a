"""REPORT.md's section on envs outside the paper: asrd through ``--env-id`` beside a flat agent.

The runs are those of ``benchmarks/external_campaign.sh``, committed (without checkpoints) as
``results/external/runs/<name>`` run folders: HAC and HiTS with fixed SRD and ASRD, and the flat
baseline (SB3's SAC + HER, ``algo: sac_her``), on the same env steps, seeds and evaluation schedule.
Per env: the methods' final success and speed (``methods.markdown``), ASRD against fixed SRD of the
same algorithm (one-sided permutation test over seeds, as the paper's claims are tested), each
hierarchical method against the flat agent (the same test, either side higher), ASRD against its
own final ε where ``asrd ablate final-eps`` controls of these runs are committed under
``results/ablate/``, the curves written beside the runs, and what is still unfinished.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from asrd import runs
from asrd.experiments.studies import ablate
from asrd.experiments.results import aggregate
from asrd.experiments.results import methods as methods_mod
from asrd.experiments.results.significance import permutation_p

FOLDER = "external"
ABLATE = "ablate"  # results/ablate/<name>/sweep: controls of ``asrd ablate final-eps``, of any source
FLAT_ALGO = "sac_her"


def run_folders(results_dir: Path) -> dict[str, tuple[list[Path], list[Path]]]:
    """env -> (finished, unfinished) run folders under ``results/external/runs``, envs in name order."""
    out: dict[str, tuple[list[Path], list[Path]]] = {}
    for run_dir in sorted((Path(results_dir) / FOLDER / "runs").glob("*/config.yaml")):
        folder = run_dir.parent
        env = str(runs.read_config(folder)["env"])
        done, unfinished = out.setdefault(env, ([], []))
        (done if runs.is_done(folder) else unfinished).append(folder)
    return dict(sorted(out.items()))


def means_cell(a: np.ndarray, b: np.ndarray) -> str:
    """The 'final success (mean over seeds)' cell of a comparison row: both means and seed counts."""
    return f"{a.mean():.1f} vs {b.mean():.1f} (n = {len(a)}, {len(b)})"


def asrd_vs_fixed(methods: list[methods_mod.Method]) -> list[str]:
    """Rows of each ASRD method against fixed SRD with the same algorithm, multiplier and tolerance."""
    rows = []
    for m in methods:
        quantile, multiplier, _, tolerance = m.fields
        if m.algo == FLAT_ALGO or quantile is None or not m.finals:
            continue
        fixed = next((f for f in methods if f.algo == m.algo and f.fields[0] is None and f.finals
                      and (f.fields[1], f.fields[3]) == (multiplier, tolerance)), None)
        if fixed is None:
            continue
        a, b = np.array(m.finals), np.array(fixed.finals)
        rows.append(f"| {m.label()} vs {fixed.label()} | {means_cell(a, b)} | {permutation_p(a, b):.3f} |")
    return rows


def hierarchies_vs_flat(methods: list[methods_mod.Method]) -> list[str]:
    """Rows of each hierarchical method against the flat agent, with the one-sided p of either side higher.

    Two one-sided tests, not one two-sided: the question is both whether the hierarchy buys success over
    the flat agent a user would run instead, and whether it costs any.
    """
    flat = next((m for m in methods if m.algo == FLAT_ALGO and m.finals), None)
    if flat is None:
        return []
    b = np.array(flat.finals)
    rows = []
    for m in methods:
        if m.algo == FLAT_ALGO or not m.finals:
            continue
        a = np.array(m.finals)
        rows.append(f"| {m.label()} vs {flat.label()} | {means_cell(a, b)} | "
                    f"{permutation_p(a, b):.3f} | {permutation_p(b, a):.3f} |")
    return rows


def section(results_dir: Path, findings: str | None = None) -> list[str]:
    """The section's Markdown lines; every env without committed runs says so."""
    lines = ["## ASRD on envs outside the paper", "",
             "Beyond the paper. Gymnasium-Robotics' mazes through `asrd train --env-id`: HAC and HiTS with fixed "
             "SRD and ASRD, beside the flat agent a user would run instead (Stable-Baselines3's SAC with HER, "
             "`benchmarks/flat_baseline.py`), on the same env steps, seeds and evaluation schedule. Trained by "
             "`benchmarks/external_campaign.sh`; the run folders are in `results/external/runs/`, and "
             "`asrd summarize results/external/runs/<env>-* --by-method` rebuilds each table. Where "
             "`asrd ablate final-eps` controls of these runs are committed (`results/ablate/`), each ASRD method "
             "also meets fixed SRD at the final ε it settled on (per norm group, the median ε over its last 10 % "
             "of steps): adaptive, or just tighter?", ""]
    sweeps = sorted((Path(results_dir) / ABLATE).glob("*/sweep"))
    found = run_folders(results_dir)
    if not found:
        return lines + ["Not run yet: no run folder is committed under `results/external/runs/`.", ""]
    for env, (done, unfinished) in found.items():
        steps = sorted({int(runs.read_config(d)["steps"]) for d in done + unfinished})
        cpu_h = sum(float(runs.read_summary(d).get("cpu_time_s") or 0.0) for d in done) / 3600
        lines += [f"### {env}", "",
                  f"{len(done)} finished run folders ({cpu_h:.1f} CPU hours), env steps per seed: "
                  f"{', '.join(f'{s:,}' for s in steps)}.", ""]
        if unfinished:
            lines += [f"Unfinished, not in the table: {', '.join(d.name for d in unfinished)}.", ""]
        if not done:
            continue
        methods = methods_mod.collect(done)
        lines += methods_mod.markdown(methods).rstrip("\n").splitlines() + [""]
        rows = asrd_vs_fixed(methods)
        if rows:
            lines += ["| ASRD vs fixed SRD | final success (mean over seeds) | one-sided p (ASRD higher) |",
                      "|---|---|---|", *rows, ""]
        rows = hierarchies_vs_flat(methods)
        if rows:
            lines += ["| hierarchy vs the flat agent | final success (mean over seeds) | one-sided p (hierarchy higher) "
                      "| one-sided p (flat higher) |", "|---|---|---|---|", *rows, ""]
        rows = final_eps_rows(done, sweeps)
        if rows:
            lines += ["| ASRD vs fixed SRD at its final ε | final ε (mean over seeds) | ASRD | fixed at ε0 | "
                      "fixed at ASRD's final ε | one-sided p (ASRD higher) |", "|---|---|---|---|---|---|", *rows, ""]
    curves = sorted((Path(results_dir) / FOLDER).glob("*curves*.png"))
    if curves:
        lines += ["Curves of eval success against env steps and wall-clock seconds: "
                  + ", ".join(f"`{FOLDER}/{c.name}`" for c in curves) + ". The wall-clock axis is each run "
                  "folder's own training time on one core: an asrd folder trains all its seeds together, as the "
                  "members of one process, and a flat-baseline folder one seed alone (the speed columns count the "
                  "env steps of every agent).", ""]
    if findings:
        lines += ["*What we found* (written after the results came in; not a criterion):", "", findings, ""]
    return lines


def final_eps_rows(done: list[Path], sweep_dirs: list[Path]) -> list[str]:
    """Rows of each ASRD method of these run folders with committed final-ε controls in ``sweep_dirs``."""
    refs = aggregate.discover(done)
    found = ablate.sources(refs, strict=False)
    if not found or not sweep_dirs:
        return []
    rows = []
    for row in ablate.compare(found, refs, ablate.finished_controls(sweep_dirs)):
        if row.control.n == 0:
            continue
        ref = next(s.ref for s in found if ablate.axes_key(s.control.cell) == ablate.axes_key(row.cell))
        label = methods_mod.Method(ref.env, ref.algo, methods_mod.fields_of(ref.member)).label()
        n = row.asrd.n
        rows.append(f"| {label} | {', '.join(f'{e:.3g}' for e in row.final_epsilon)} | "
                    f"{ablate.stats_text(row.asrd, n)} | {ablate.stats_text(row.fixed, n)} | "
                    f"{ablate.stats_text(row.control, n)} | {row.p:.3f} |")
    return rows
