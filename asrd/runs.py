"""The run folder: a self-describing record of one training run of K members.

Layout of ``RUN/``:
- ``config.yaml``: the fully resolved ``RunConfig`` plus library and dependency versions;
- ``metrics.csv``: one row per evaluation and member (columns ``METRIC_COLUMNS`` then ``eps_<j>``);
- ``subgoals/part_<round>.npz``: every ended subgoal of training (member, env step, |Δ| vector,
  achieved flag, ε at the time), appended at each checkpoint;
- ``checkpoints/round_<round>.pt``: full training state; the two newest are kept, and the
  last one written before a member stopped;
- ``summary.json``: final success per member, the paper's metric (mean eval success over the
  last 10 % of training steps), and each member's status (``finished`` or ``stopped``, with why);
- ``DONE``: written atomically when training finished.

Every file is written atomically (write to a temporary file, then rename), so a killed run
never leaves a half-written file behind, and a write that fails (disk full, no permission)
raises ``RunFolderError`` naming the file, with the files written before intact.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import yaml

METRIC_COLUMNS = (
    "member", "round", "env_steps", "train_episodes", "eval_success", "train_success",
    "eval_return", "n_subgoals", "mean_subgoal_distance", "steps_per_s", "wall_time_s",
)
SUBGOAL_FIELDS = ("member", "env_step", "delta", "achieved", "epsilon")
FINAL_FRACTION = 0.1


class RunFolderError(RuntimeError):
    """A file of a run folder could not be written (disk full, no permission); one line that names it."""


def _write_failed(path: Path, exc: OSError) -> RunFolderError:
    return RunFolderError(f"{path}: could not write it ({exc.strerror or exc}); what was written before is intact")


def make_folder(path: Path) -> None:
    """Create a folder of a run (and its parents) if it is missing."""
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _write_failed(Path(path), exc) from exc


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``path`` whole or not at all: a temporary file beside it, synced, then renamed over it.

    A failed write (disk full, no permission) removes the temporary file, leaves any earlier
    ``path`` as it was and raises ``RunFolderError``.
    """
    make_folder(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise _write_failed(path, exc) from exc
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _write_failed(path, exc) from exc
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def write_config(run_dir: Path, config: dict[str, Any]) -> None:
    atomic_write_text(run_dir / "config.yaml", yaml.safe_dump(config, sort_keys=False))


def read_config(run_dir: Path) -> dict[str, Any]:
    return yaml.safe_load((Path(run_dir) / "config.yaml").read_text())


def metrics_csv_text(rows: Iterable[dict[str, Any]], n_groups: int) -> str:
    columns = list(METRIC_COLUMNS) + [f"eps_{j}" for j in range(n_groups)]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns)
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row[k] for k in columns})
    return buf.getvalue()


def write_metrics(run_dir: Path, rows: list[dict[str, Any]], n_groups: int) -> None:
    atomic_write_text(run_dir / "metrics.csv", metrics_csv_text(rows, n_groups))


def read_metrics(run_dir: Path) -> list[dict[str, float]]:
    """All metric rows as dicts of floats (``member`` and ``round`` as ints)."""
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    rows = []
    with path.open() as f:
        for raw in csv.DictReader(f):
            row: dict[str, float] = {k: float(v) for k, v in raw.items()}
            row["member"] = int(row["member"])
            row["round"] = int(row["round"])
            rows.append(row)
    return rows


def write_subgoal_part(run_dir: Path, round_index: int, records: dict[str, np.ndarray]) -> None:
    """Append one chunk of ended-subgoal records (all arrays share their first axis)."""
    if len(records["member"]) == 0:
        return
    buf = io.BytesIO()
    np.savez_compressed(buf, **records)
    atomic_write_bytes(run_dir / "subgoals" / f"part_{round_index:07d}.npz", buf.getvalue())


def drop_subgoal_parts_after(run_dir: Path, round_index: int) -> None:
    """On resume: parts written after the checkpoint's round will be written again."""
    for part in sorted((run_dir / "subgoals").glob("part_*.npz")):
        if int(part.stem.split("_")[1]) > round_index:
            part.unlink()


def read_subgoals(run_dir: Path) -> dict[str, np.ndarray]:
    """All ended-subgoal records of a run, concatenated in training order.

    Fields: ``member`` (int), ``env_step`` (the member's training env step at the subgoal's end),
    ``delta`` (|achieved − subgoal| per subgoal dimension), ``achieved`` (bool), ``epsilon``
    (the SRD in force when the subgoal ended: one value per norm group, or per dimension with
    ``srd_criterion: box``).
    """
    parts = sorted((Path(run_dir) / "subgoals").glob("part_*.npz"))
    if not parts:
        return {"member": np.zeros(0, np.int64), "env_step": np.zeros(0, np.int64),
                "delta": np.zeros((0, 0)), "achieved": np.zeros(0, bool), "epsilon": np.zeros((0, 0))}
    loaded = [np.load(p) for p in parts]
    return {k: np.concatenate([d[k] for d in loaded]) for k in SUBGOAL_FIELDS}


def final_success(rows: list[dict[str, float]], member: int, total_steps: int,
                  fraction: float = FINAL_FRACTION) -> float:
    """The paper's metric: mean eval success over evaluations in the last ``fraction`` of training steps."""
    return window_means(rows, member, (1.0 - fraction) * total_steps, float("inf"), "eval_success")


def write_summary(run_dir: Path, summary: dict[str, Any]) -> None:
    atomic_write_text(run_dir / "summary.json", json.dumps(summary, indent=2))


def read_summary(run_dir: Path) -> dict[str, Any]:
    return json.loads((Path(run_dir) / "summary.json").read_text())


def mark_done(run_dir: Path) -> None:
    atomic_write_text(run_dir / "DONE", "done\n")


def is_done(run_dir: Path) -> bool:
    return (Path(run_dir) / "DONE").exists()


@dataclass(frozen=True)
class CheckpointRef:
    round_index: int
    path: Path


def checkpoint_path(run_dir: Path, round_index: int) -> Path:
    return Path(run_dir) / "checkpoints" / f"round_{round_index:07d}.pt"


def list_checkpoints(run_dir: Path) -> list[CheckpointRef]:
    """Checkpoints of a run, newest first."""
    found = []
    for p in (Path(run_dir) / "checkpoints").glob("round_*.pt"):
        try:
            found.append(CheckpointRef(int(p.stem.split("_")[1]), p))
        except ValueError:
            continue
    return sorted(found, key=lambda c: -c.round_index)


def prune_checkpoints(run_dir: Path, keep: int = 2, also_keep: Iterable[int] = ()) -> None:
    """Delete all but the ``keep`` newest checkpoints and those of the rounds ``also_keep``."""
    kept = set(also_keep)
    for ref in list_checkpoints(run_dir)[keep:]:
        if ref.round_index not in kept:
            ref.path.unlink(missing_ok=True)


def window_means(rows: list[dict[str, float]], member: int, lo: float, hi: float, key: str) -> float:
    """Mean of ``key`` over a member's evaluation rows with ``lo ≤ env_steps ≤ hi``."""
    values = [r[key] for r in rows if r["member"] == member and lo <= r["env_steps"] <= hi and r[key] == r[key]]
    return float(np.mean(values)) if values else float("nan")
