"""Adaptive, or just tighter? ASRD against a fixed SRD at the threshold ASRD settled on.

ASRD changes ε over training and usually ends below ε0. The control of one ASRD member is a
fixed-SRD member with the same env, algorithm, seed and hyperparameters whose ε is, from step 0,
the ASRD member's *final ε*: per norm group, the median of the ε in force when its subgoals ended
during the last 10 % of its training steps (its subgoal record; the record keeps ε as float32,
and the control uses exactly the recorded value).

Controls are ordinary runs (``srd_epsilon`` set, ``quantile`` null) with content-addressed run
ids (``asrd.experiments.sweeps.grid.run_id``), packed into trainer processes of a sweep folder like any
sweep, so a control that exists is found again from its source run alone, by any command.

The comparison per cell (env, algorithm and member axes of the ASRD runs), over seeds: ASRD, the
fixed SRD at ε0 × multiplier (the same cell with quantile null, where the source holds it), and
the fixed SRD at ASRD's final ε, each as the paper's final success with a 95 % bootstrap CI, and
a one-sided exact permutation test over seeds that ASRD's mean exceeds its control's.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from asrd import config as asrd_config
from asrd import runs as asrd_runs
from asrd.experiments.sweeps import grid, store
from asrd.experiments.results.aggregate import CellResult, MemberRef, Stats, discover, summarise
from asrd.experiments.sweeps.backends import LocalBackend, Outcome
from asrd.experiments.sweeps.budgets import AXES, MEMBER_AXES, Budget
from asrd.experiments.results.significance import permutation_p
from asrd.experiments.results.tables import show
from asrd.runs import RunFolderError

CELL_AXES = AXES  # a control is matched to its ASRD cell on every grid axis
BUDGET = Budget(name="final-eps", description="fixed-SRD controls at ASRD's final ε")
TABLE_MD, TABLE_CSV, SWEEP = "final_eps.md", "final_eps.csv", "sweep"


def default_out(source: Path) -> Path:
    """``results/final-eps/<name>``: the source's path below ``results/`` without ``sweep``/``procs``, joined by '-'."""
    parts = [p for p in source.resolve().parts if p not in ("sweep", "procs")]
    below = parts[len(parts) - parts[::-1].index("results"):] if "results" in parts else parts[-1:]
    return Path("results") / "final-eps" / "-".join(below or ["run"])


def is_ablation_folder(path: Path) -> bool:
    """Whether ``path`` is a final-eps folder: it holds the controls' sweep folder or their table."""
    return (path / SWEEP).is_dir() or (path / TABLE_MD).exists()


def final_epsilon(subgoals: dict[str, np.ndarray], steps: int,
                  fraction: float = asrd_runs.FINAL_FRACTION) -> tuple[float, ...] | None:
    """Per group, the median ε of the subgoals that ended in the last ``fraction`` of ``steps``; None if none did."""
    last = subgoals["env_step"] >= (1.0 - fraction) * steps
    if not np.any(last):
        return None
    return tuple(float(v) for v in np.median(subgoals["epsilon"][last], axis=0))


def is_asrd(member: dict[str, Any]) -> bool:
    return member.get("quantile") is not None


def is_fixed_at_eps0(member: dict[str, Any]) -> bool:
    return member.get("quantile") is None and member.get("srd_epsilon") is None


def source_overrides(ref: MemberRef) -> dict[str, Any]:
    """The overrides of a member's run: its sweep manifest's, else what its config changes in the preset."""
    if (ref.run_dir / store.MANIFEST).exists():
        return dict(store.read_manifest(ref.run_dir)["overrides"])
    cfg = asrd_runs.read_config(ref.run_dir)
    preset = asrd_config.load_preset(ref.env, ref.algo)
    out: dict[str, Any] = {}

    def walk(node: dict[str, Any], base: dict[str, Any], prefix: str) -> None:
        for key, value in node.items():
            if prefix == "" and key in ("env", "algo", "members", "versions"):
                continue
            if isinstance(value, dict):
                walk(value, base.get(key, {}), f"{prefix}{key}.")
            elif key not in base or base[key] != value:
                out[prefix + key] = value

    walk(cfg, preset, "")
    return out


def cell_of(ref: MemberRef) -> dict[str, Any]:
    fields = grid.member_fields(asrd_config.member(dict(ref.member)))
    return {"env": ref.env, "algo": ref.algo, **{a: fields[a] for a in MEMBER_AXES}}


def _freeze(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


def axes_key(cell: dict[str, Any]) -> tuple[Any, ...]:
    """The values of a cell's axes (env, algorithm, member axes) as a hashable tuple."""
    return tuple(_freeze(cell[a]) for a in CELL_AXES)


def control_run(ref: MemberRef, epsilon: Sequence[float], steps: int | None = None) -> grid.Run:
    """The fixed-SRD control of an ASRD member at ``epsilon`` (``steps``: its own, else the source's)."""
    overrides = {**source_overrides(ref), "steps": int(steps or ref.steps)}
    raw = {k: v for k, v in ref.member.items() if k != "srd_epsilon"}
    member = grid.member_fields(asrd_config.member({**raw, "quantile": None, "srd_epsilon": list(epsilon)}))
    return grid.Run(run_id=grid.run_id(ref.env, ref.algo, overrides, member), env=ref.env, algo=ref.algo,
                    seed=int(member["seed"]), member=member, cell=cell_of(ref), overrides=overrides,
                    steps=overrides["steps"], group_key=grid.digest([ref.env, ref.algo, overrides]))


@dataclass(frozen=True)
class Source:
    """An ASRD member, its final ε, and the run of its control."""

    ref: MemberRef
    epsilon: tuple[float, ...]
    control: grid.Run


def sources(refs: Iterable[MemberRef], steps: int | None = None, strict: bool = True) -> list[Source]:
    """The finished ASRD members among ``refs`` with their controls (unfinished ones are left out).

    A member without subgoals in its last 10 % raises ``RunFolderError`` (``strict``) or is left out.
    """
    out = []
    for ref in refs:
        if not (is_asrd(ref.member) and ref.done):
            continue
        eps = final_epsilon(ref.subgoals(), ref.steps)
        if eps is None and not strict:
            continue
        if eps is None:
            raise RunFolderError(ref.run_dir / "subgoals", f"member {ref.index}: expected subgoals that ended in "
                                 f"the last 10 % of its {ref.steps} steps, got none")
        out.append(Source(ref, eps, control_run(ref, eps, steps)))
    return out


def sources_of(paths: Path | Sequence[Path], steps: int | None = None,
               where: dict[str, Sequence[Any]] | None = None) -> tuple[list[Source], list[MemberRef]]:
    """The ASRD sources of run or sweep folders, and all their members (for the fixed-SRD baselines: a
    fixed-SRD member at ε0 may sit in another folder than the ASRD members it is the baseline of).

    ``where`` keeps the ASRD members whose cell has, for each given axis, one of the given values.
    """
    folders = [Path(paths)] if isinstance(paths, (str, Path)) else [Path(p) for p in paths]
    refs = discover(folders)
    path = folders[0] if len(folders) == 1 else Path(" ".join(map(str, folders)))  # what errors name
    if not any(is_asrd(r.member) for r in refs):
        raise RunFolderError(path, "expected a run or sweep folder with ASRD members, got only fixed-SRD "
                                   "members (quantile null)")
    wanted = [r for r in refs if not is_asrd(r.member) or all(
        cell_of(r)[axis] in values for axis, values in (where or {}).items())]
    found = sources(wanted, steps)
    if not found:
        raise RunFolderError(path, "expected a finished ASRD member" + (f" with {where}" if where else "")
                             + ", got none that is DONE yet")
    return found, refs


# ----------------------------------------------------------------------------- training

def missing_processes(found: Sequence[Source], sweep_dir: Path) -> tuple[list[grid.Process], list[store.ProcRecord]]:
    """New processes for the controls the sweep folder lacks, and its unfinished ones that hold controls."""
    index = store.scan(sweep_dir) if store.procs_dir(sweep_dir).is_dir() else {}
    wanted = {s.control.run_id: s.control for s in found}
    fresh = [run for rid, run in wanted.items() if rid not in index]
    unfinished = {loc.proc.process_id: loc.proc for rid, loc in index.items()
                  if rid in wanted and not loc.proc.finished}
    return grid.group(fresh, BUDGET), list(unfinished.values())


@dataclass(frozen=True)
class ControlsToTrain:
    """The controls still to train: how many, in how many processes, and the agent-env-steps of the new processes."""

    runs: int
    processes: int
    new_agent_env_steps: int


def controls_to_train(found: Sequence[Source], sweep_dir: Path) -> ControlsToTrain:
    """What ``train_controls`` would train into ``sweep_dir``: the controls of new and of unfinished processes."""
    new, unfinished = missing_processes(found, sweep_dir)
    return ControlsToTrain(sum(len(p.runs) for p in new) + sum(len(r.run_ids) for r in unfinished),
                           len(new) + len(unfinished), sum(r.steps for p in new for r in p.runs))


def train_controls(found: Sequence[Source], sweep_dir: Path, jobs: int = 1,
                   on_done: Callable[[str, Outcome], None] | None = None) -> list[Outcome]:
    """Bring every control to DONE in ``sweep_dir`` (resumable, like a sweep); returns the failures."""
    sweep_dir.mkdir(parents=True, exist_ok=True)
    with store.locked(sweep_dir / store.LOCK):
        new, unfinished = missing_processes(found, sweep_dir)
        records = unfinished + [store.write_manifest(sweep_dir, p, BUDGET.name) for p in new]
        for rec in records:
            store.clear_failure(rec.path)
    failures: list[Outcome] = []

    def done(d: str, outcome: Outcome) -> None:
        if outcome["status"] != "done":
            failures.append({"process": Path(d).name, **outcome})
        if on_done is not None:
            on_done(d, outcome)

    LocalBackend(jobs).run([str(r.path) for r in records], lambda d: None, done)
    return failures


def finished_controls(sweep_dirs: Sequence[Path]) -> dict[str, MemberRef]:
    """Run id -> member, for every finished run in the given sweep folders (controls or others)."""
    out = {}
    for rid, loc in store.scan_all([d for d in sweep_dirs if store.procs_dir(d).is_dir()]).items():
        if loc.proc.finished:
            m = loc.proc.manifest
            out[rid] = MemberRef(loc.proc.path, loc.index, m["env"], m["algo"], m["steps"],
                                 m["runs"][loc.index]["member"], rid)
    return out


# ----------------------------------------------------------------------------- the comparison

@dataclass(frozen=True)
class Row:
    """One ASRD cell against its two fixed-SRD baselines (final success in percent)."""

    cell: dict[str, Any]
    asrd: Stats
    fixed: Stats | None  # fixed SRD at ε0 × multiplier; None: not run
    control: Stats
    final_epsilon: tuple[float, ...]  # the mean over seeds of the ASRD members' final ε
    p: float  # one-sided permutation p that ASRD's mean exceeds the control's


def _percent(refs: Sequence[MemberRef]) -> Stats:
    return summarise([100.0 * r.final_success() for r in refs], [int(r.member["seed"]) for r in refs])


def _baseline_key(ref: MemberRef) -> str:
    """What a fixed-SRD run at ε0 × multiplier shares with an ASRD run it is the baseline of."""
    overrides = source_overrides(ref)
    m = ref.member
    return grid.digest([ref.env, ref.algo, overrides, int(m["seed"]), float(m.get("srd_multiplier", 1.0)),
                        float(m.get("goal_tolerance_scale", 1.0))])


def compare(found: Sequence[Source], baselines: Iterable[MemberRef], controls: dict[str, MemberRef]) -> list[Row]:
    """One row per ASRD cell of ``found``: ASRD, fixed at ε0 (from ``baselines``), fixed at final ε (``controls``)."""
    fixed_by_key = {_baseline_key(r): r for r in baselines  # a flat agent's member (no SRD) is no baseline
                    if r.algo in asrd_config.ALGOS and is_fixed_at_eps0(r.member) and r.done}
    by_cell: dict[tuple[Any, ...], list[Source]] = {}
    for s in found:
        by_cell.setdefault(axes_key(s.control.cell), []).append(s)
    rows = []
    for group in by_cell.values():
        asrd = _percent([s.ref for s in group])
        fixed_refs = [fixed_by_key[k] for k in (_baseline_key(s.ref) for s in group) if k in fixed_by_key]
        control = _percent([controls[s.control.run_id] for s in group if s.control.run_id in controls])
        p = permutation_p(np.array(asrd.values), np.array(control.values))
        rows.append(Row(cell=group[0].control.cell, asrd=asrd, fixed=_percent(fixed_refs) if fixed_refs else None,
                        control=control, final_epsilon=tuple(np.mean([s.epsilon for s in group], axis=0)), p=p))
    return rows


def _fmt(x: float, digits: int = 1) -> str:
    return "—" if math.isnan(x) else f"{x:.{digits}f}"


def stats_text(stats: Stats | None, n_planned: int) -> str:
    if stats is None or stats.n == 0:
        return "not run"
    n = "" if stats.n == n_planned else f" [n={stats.n}/{n_planned}]"
    return f"{_fmt(stats.mean)} ± {_fmt(stats.std)} [{_fmt(stats.ci_low)}, {_fmt(stats.ci_high)}]{n}"


def markdown(rows: Sequence[Row], title: str) -> str:
    head = ["Env", "Method", "Q order", "SRD multiplier", "Window", "Goal tolerance scale", "final ε",
            "ASRD", "fixed at ε0 × multiplier", "fixed at ASRD's final ε", "p (ASRD > final ε)"]
    out = [f"# {title}", "",
           "Final success in % (mean eval success over the last 10% of training steps): mean ± std over seeds "
           "[95% bootstrap CI of the mean]. final ε: per norm group, the median ε of the ASRD member's subgoals "
           "that ended in its last 10% of steps, averaged over seeds. p: one-sided exact permutation test over "
           "seeds that ASRD's mean exceeds the fixed SRD at its own final ε.", "",
           "| " + " | ".join(head) + " |", "|" + "|".join(["---"] * len(head)) + "|"]
    for r in rows:
        c = r.cell
        eps = ", ".join(f"{e:.4g}" for e in r.final_epsilon)
        axes = [str(c[a]) if isinstance(c[a], list) else show(a, c[a]) for a in CELL_AXES]
        out.append("| " + " | ".join(axes + [eps, stats_text(r.asrd, r.asrd.n), stats_text(r.fixed, r.asrd.n),
                                             stats_text(r.control, r.asrd.n), _fmt(r.p, 3)]) + " |")
    return "\n".join(out) + "\n"


def table_csv(rows: Sequence[Row]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(list(CELL_AXES) + ["final_epsilon", "variant", "n", "seeds", "mean", "std", "ci_low", "ci_high",
                                  "p_asrd_beats_final_eps"])
    for r in rows:
        for variant, s in (("asrd", r.asrd), ("fixed_eps0", r.fixed), ("fixed_final_eps", r.control)):
            values = [None] * 6 if s is None else [s.n, " ".join(map(str, s.seeds)), s.mean, s.std, s.ci_low, s.ci_high]
            w.writerow([json.dumps(r.cell[a]) if isinstance(r.cell[a], list) else r.cell[a] for a in CELL_AXES]
                       + [" ".join(f"{e:.6g}" for e in r.final_epsilon), variant] + values + [r.p])
    return buf.getvalue()


def write_table(rows: Sequence[Row], out_dir: Path, title: str) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / TABLE_MD, out_dir / TABLE_CSV]
    asrd_runs.atomic_write_text(paths[0], markdown(rows, title))
    asrd_runs.atomic_write_text(paths[1], table_csv(rows))
    return paths


# ----------------------------------------------------------------------------- in a rendered artefact

def spec_rows(results: Sequence[CellResult], sweep_dirs: Sequence[Path]) -> list[Row]:
    """The comparison for the ASRD cells of a rendered table, with controls found in ``sweep_dirs``."""
    refs = [m for r in results for m in r.members]
    return compare(sources(refs, strict=False), refs, finished_controls(sweep_dirs))
