"""The run folder: a self-describing record of one training run of K members.

Layout of ``RUN/``:
- ``config.yaml``: the fully resolved ``RunConfig`` plus library and dependency versions;
- ``metrics.csv``: one row per evaluation and member (columns ``METRIC_COLUMNS`` then ``eps_<j>``;
  ``round`` is the member's own round, its training episodes so far);
- ``learner.csv``: one row per evaluation, member and level: the gradient steps since the
  previous row and their means of α, Q(s, a), the target y, the RMS TD error and log π(ã|s)
  (a run written before this file existed has none);
- ``subgoals/part_<round>.npz``: every ended subgoal of training (member, env step, |Δ| vector,
  achieved flag, ε at the time), appended at each checkpoint;
- ``checkpoints/round_<round>.pt``: full training state; the two newest are kept, and the
  last one written before a member stopped;
- ``starts.jsonl``: one line per trainer start (the first and each resume): the round it started
  from, when, and the versions it trained with (a folder written before starts were recorded
  has none);
- ``summary.json``: final success per member, the paper's metric (mean eval success over the
  last 10 % of training steps), and each member's status (``finished`` or ``stopped``, with why);
- ``DONE``: written atomically when training finished.

Every file is written atomically (write to a temporary file, then rename), so a killed run
never leaves a half-written file behind, and a write that fails (disk full, no permission)
raises ``RunFolderError`` naming the file, with the files written before intact.

The readers check what they read and raise ``RunFolderError`` naming the file for one that is
missing, truncated, garbled or of an unknown format. The format of the files is versioned as a
whole: ``config.yaml`` records ``versions.run_folder_format`` (``RUN_FOLDER_FORMAT``); a folder
without the field was written before it existed and is format 1. A folder of any other format is
refused, whatever the other entries of ``versions`` (asrd, torch, ...) say; those record what
trained the run and are not checked.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import json
import os
import tempfile
import time
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO, Callable, Iterable, Iterator

import numpy as np
import yaml

from asrd import yamlio
from asrd.config import ConfigError, RunConfig, from_dict, same_training
from envs import UnknownEnvError

# learner.csv: per evaluation, member and level, the means over the gradient steps since the previous row
LEARNER_COLUMNS = ("member", "env_steps", "level", "grad_steps", "alpha", "q", "target", "td_rms", "log_prob")

METRIC_COLUMNS = (
    "member", "round", "env_steps", "train_episodes", "eval_success", "train_success",
    "eval_return", "n_subgoals", "mean_subgoal_distance", "steps_per_s", "wall_time_s",
)
SUBGOAL_FIELDS = ("member", "env_step", "delta", "achieved", "epsilon")
FINAL_FRACTION = 0.1
RUN_FOLDER_FORMAT = 1


class RunFolderError(Exception):
    """A file of a run or sweep folder is missing, unreadable, truncated, garbled or of an unknown format.

    ``path`` names the file (or folder), ``what`` says in one line what is wrong with it.
    """

    def __init__(self, path: Path, what: str) -> None:
        self.path, self.what = Path(path), what
        super().__init__(f"{path}: {what}")


def shown(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters, for error messages about garbled content."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _write_failed(path: Path, err: OSError) -> RunFolderError:
    return RunFolderError(path, f"could not write it ({err.strerror or err}); what was written before is intact")


def make_folder(path: Path) -> None:
    """Create a folder of a run (and its parents) if it is missing; ``RunFolderError`` if that fails."""
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise _write_failed(Path(path), err) from err


def atomic_write(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """``write(f)`` into a temporary file beside ``path``, synced, then renamed to ``path``.

    A failed write (disk full, no permission) removes the temporary file, leaves any earlier
    ``path`` as it was and raises ``RunFolderError`` naming it.
    """
    make_folder(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:
        raise _write_failed(path, err) from err
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(err, OSError):
            raise _write_failed(path, err) from err
        raise


def atomic_write_bytes(path: Path, data: bytes) -> None:
    atomic_write(path, lambda f: f.write(data))


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def read_text(path: Path) -> str:
    """The text of a record file; ``RunFolderError`` if it is missing, unreadable or not UTF-8."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RunFolderError(path, "missing") from None
    except UnicodeDecodeError:
        raise RunFolderError(path, "garbled: not UTF-8 text") from None
    except OSError as err:
        raise RunFolderError(path, f"unreadable ({err.strerror or type(err).__name__})") from None


def read_json(path: Path) -> Any:
    """A JSON record file; ``RunFolderError`` if it is missing, unreadable or not valid JSON."""
    try:
        return json.loads(read_text(path))
    except json.JSONDecodeError as err:
        raise RunFolderError(path, f"truncated or garbled: not valid JSON ({err.msg}: line {err.lineno}, "
                                   f"column {err.colno})") from None


def _ended_text(path: Path) -> str:
    """The text of a file whose writer ends it with a newline: one that does not end so was cut short."""
    text = read_text(path)
    if not text.endswith("\n"):
        raise RunFolderError(path, "truncated: " + ("empty" if not text else "its last line is incomplete"))
    return text


def is_run_folder(path: Path) -> bool:
    return (Path(path) / "config.yaml").exists()


RUN_LOCK = ".lock"  # also the name of a sweep's and its process folders' locks (asrd.experiments.sweeps.store.LOCK)


def holds_only_lock(path: Path) -> bool:
    """A folder whose one file is a trainer's lock (a run killed before it wrote ``config.yaml``)."""
    return Path(path).is_dir() and [p.name for p in Path(path).iterdir()] == [RUN_LOCK]


@contextlib.contextmanager
def training_lock(run_dir: Path) -> Iterator[None]:
    """Hold ``run_dir/.lock`` (an exclusive ``flock``, dropped by the kernel if the process dies) while a
    trainer works in the folder; a second trainer on the same folder gets a ``RunFolderError`` at once."""
    make_folder(run_dir)
    path = Path(run_dir) / RUN_LOCK
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "?"
            raise RunFolderError(Path(run_dir), f"another trainer is training this run (pid {holder}); "
                                                "wait for it to end or stop it first") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        yield
    finally:
        os.close(fd)  # closing drops the lock


def write_config(run_dir: Path, config: dict[str, Any]) -> None:
    """``config.yaml``, with ``versions.run_folder_format`` set to the format written here."""
    stamped = {**config, "versions": {**config.get("versions", {}), "run_folder_format": RUN_FOLDER_FORMAT}}
    atomic_write_text(run_dir / "config.yaml", yaml.safe_dump(stamped, sort_keys=False))



def read_config(run_dir: Path) -> dict[str, Any]:
    """``config.yaml`` as a plain dict, checked: valid YAML, a known run-folder format, a valid run config."""
    path = Path(run_dir) / "config.yaml"
    try:
        data = yamlio.load(_ended_text(path))
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise RunFolderError(path, f"truncated or garbled: not valid YAML{where} "
                                   f"({getattr(err, 'problem', None) or 'unreadable'})") from None
    if not isinstance(data, dict):
        raise RunFolderError(path, f"garbled: expected a mapping of configuration keys, got {shown(data)}")
    versions = data.get("versions")
    if not isinstance(versions, dict):
        raise RunFolderError(path, f"versions: expected the mapping of versions asrd writes last, got "
                                   f"{shown(versions)} (the file is truncated or was not written by asrd)")
    fmt = versions.get("run_folder_format", 1)
    if isinstance(fmt, bool) or fmt != RUN_FOLDER_FORMAT:
        raise RunFolderError(path, f"versions.run_folder_format: expected {RUN_FOLDER_FORMAT}, the format this "
                                   f"asrd reads, got {shown(fmt)} (written by asrd {versions.get('asrd', 'unknown')})")
    if data.get("algo") in FLAT_BASELINE_ALGOS:
        _check_flat_baseline_config(path, data)
        return data
    try:
        from_dict(data)
    except (ConfigError, UnknownEnvError) as err:
        raise RunFolderError(path, str(err)) from None
    return data


def check_same_config(run_dir: Path, cfg: RunConfig, advice: str = "use a new --out") -> None:
    """``ConfigError`` where the run folder ``run_dir`` holds a run of another configuration than ``cfg``
    (its ``config.yaml``; the ``versions`` recorded there and how often it checkpoints are not
    compared: ``asrd.config.same_training``); ``advice`` ends the message."""
    if not same_training(from_dict(read_config(run_dir)), cfg):
        raise ConfigError(f"--out: {run_dir} holds a run with another configuration; {advice}")


FLAT_BASELINE_ALGOS = ("sac_her",)  # run folders of benchmarks/flat_baseline.py: no hierarchy, no RunConfig


def _check_flat_baseline_config(path: Path, data: dict[str, Any]) -> None:
    """What readers of a flat-baseline run folder use: env, steps and one mapping with a seed per member."""
    if not isinstance(data.get("env"), str):
        raise RunFolderError(path, f"env: expected an env id, got {shown(data.get('env'))}")
    steps = data.get("steps")
    if not isinstance(steps, int) or isinstance(steps, bool) or steps <= 0:
        raise RunFolderError(path, f"steps: expected a positive integer, got {shown(steps)}")
    members = data.get("members")
    if not isinstance(members, list) or not members or not all(isinstance(m, dict) and "seed" in m for m in members):
        raise RunFolderError(path, f"members: expected a list of mappings with a seed, got {shown(members)}")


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


def _csv_lines(path: Path) -> list[list[str]]:
    text = _ended_text(path)
    try:
        return list(csv.reader(io.StringIO(text)))
    except csv.Error as err:
        raise RunFolderError(path, f"garbled: {err}") from None


def _typed_rows(path: Path, lines: list[list[str]], ints: tuple[str, ...] = ("member", "round"),
                texts: tuple[str, ...] = ()) -> list[dict[str, Any]]:
    """The rows after the header line as dicts: ``texts`` columns as strings, the others as floats,
    ``ints`` among them as non-negative integers."""
    header = lines[0]
    rows = []
    for number, fields in enumerate(lines[1:], start=2):
        if len(fields) != len(header):
            raise RunFolderError(path, f"line {number}: expected {len(header)} fields, got {len(fields)}")
        row: dict[str, Any] = {}
        for key, value in zip(header, fields):
            if key in texts:
                row[key] = value
                continue
            try:
                row[key] = float(value)
            except ValueError:
                raise RunFolderError(path, f"line {number}: {key}: expected a number, got {shown(value)}") from None
        for key in ints:
            if not (row[key] >= 0 and float(row[key]).is_integer()):
                raise RunFolderError(path, f"line {number}: {key}: expected a non-negative integer, got {row[key]:g}")
            row[key] = int(row[key])
        rows.append(row)
    return rows


def read_metrics(run_dir: Path) -> list[dict[str, float]]:
    """All metric rows as dicts of floats (``member`` and ``round`` as ints); none before the first checkpoint."""
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    lines = _csv_lines(path)
    header = lines[0]
    n_eps = len(header) - len(METRIC_COLUMNS)
    if tuple(header[:len(METRIC_COLUMNS)]) != METRIC_COLUMNS or header[len(METRIC_COLUMNS):] != [
            f"eps_{j}" for j in range(max(n_eps, 0))]:
        raise RunFolderError(path, f"line 1: expected the header {','.join(METRIC_COLUMNS)},eps_0,..., "
                                   f"got {shown(','.join(header))}")
    return _typed_rows(path, lines)


def same_rows(mine: list[dict[str, Any]], theirs: list[dict[str, Any]]) -> bool:
    """Rows of ``metrics.csv`` or ``learner.csv`` equal key by key, NaN equal to NaN (a subgoal column
    of the flat baseline, a level that took no gradient step since the previous row)."""
    return len(mine) == len(theirs) and all(
        a.keys() == b.keys() and all(a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]) for k in a)
        for a, b in zip(mine, theirs))


def write_learner(run_dir: Path, rows: list[dict[str, Any]]) -> None:
    """``learner.csv``: one row per evaluation, member and level (``LEARNER_COLUMNS``)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(LEARNER_COLUMNS))
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row[k] for k in LEARNER_COLUMNS})
    atomic_write_text(run_dir / "learner.csv", buf.getvalue())


def read_learner(run_dir: Path) -> list[dict[str, Any]]:
    """All rows of ``learner.csv`` (``level`` a string, ``member``, ``env_steps`` and ``grad_steps``
    ints, the rest floats); none where the run has no such file (written before it existed)."""
    path = Path(run_dir) / "learner.csv"
    if not path.exists():
        return []
    lines = _csv_lines(path)
    if tuple(lines[0]) != LEARNER_COLUMNS:
        raise RunFolderError(path, f"line 1: expected the header {','.join(LEARNER_COLUMNS)}, "
                                   f"got {shown(','.join(lines[0]))}")
    rows = _typed_rows(path, lines, ints=("member", "env_steps", "grad_steps"), texts=("level",))
    for number, row in enumerate(rows, start=2):
        if row["level"] not in ("top", "low"):
            raise RunFolderError(path, f"line {number}: level: expected top or low, got {shown(row['level'])}")
    return rows


def write_subgoal_part(run_dir: Path, round_index: int, records: dict[str, np.ndarray]) -> None:
    """Append one chunk of ended-subgoal records (all arrays share their first axis)."""
    if len(records["member"]) == 0:
        return
    buf = io.BytesIO()
    np.savez_compressed(buf, **records)
    atomic_write_bytes(run_dir / "subgoals" / f"part_{round_index:07d}.npz", buf.getvalue())


def subgoal_parts(run_dir: Path) -> list[tuple[int, Path]]:
    """(round, path) of every subgoal part, in training order."""
    found = []
    for part in (Path(run_dir) / "subgoals").glob("part_*.npz"):
        digits = part.stem[len("part_"):]
        if not digits.isdigit():
            raise RunFolderError(part, "expected a subgoal part named part_<round>.npz")
        found.append((int(digits), part))
    return sorted(found)


def drop_subgoal_parts_after(run_dir: Path, round_index: int) -> None:
    """On resume: parts written after the checkpoint's round will be written again."""
    for part_round, part in subgoal_parts(run_dir):
        if part_round > round_index:
            part.unlink()


_PART_ERRORS = (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error)


def read_subgoal_part(path: Path) -> dict[str, np.ndarray]:
    """One subgoal part, checked: the five arrays, one length, ``delta`` and ``epsilon`` two-dimensional."""
    if path.exists() and not zipfile.is_zipfile(path):  # np.load would read it as some other format
        raise RunFolderError(path, "truncated or garbled: not an npz archive")
    try:
        data = np.load(path, allow_pickle=False)
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise RunFolderError(path, "garbled: not an npz archive")
        with data:
            missing = [k for k in SUBGOAL_FIELDS if k not in data.files]
            if missing:
                raise RunFolderError(path, f"garbled: no {', '.join(missing)} array")
            arrays = {k: data[k] for k in SUBGOAL_FIELDS}
    except _PART_ERRORS as err:
        raise RunFolderError(path, f"truncated or garbled ({type(err).__name__}: "
                                   f"{str(err).splitlines()[0] if str(err) else 'unreadable'})") from None
    n = len(arrays["member"])
    dims = {"member": 1, "env_step": 1, "delta": 2, "achieved": 1, "epsilon": 2}
    if any(arrays[k].ndim != d or len(arrays[k]) != n for k, d in dims.items()):
        shapes = ", ".join(f"{k} {arrays[k].shape}" for k in SUBGOAL_FIELDS)
        raise RunFolderError(path, f"garbled: expected arrays of one length (delta and epsilon 2-d), got {shapes}")
    return arrays


def read_subgoals(run_dir: Path) -> dict[str, np.ndarray]:
    """All ended-subgoal records of a run, in the order written: checkpoint by checkpoint, and within
    one member by member, so each member's records are in its training order.

    Fields: ``member`` (int), ``env_step`` (the member's training env step at the subgoal's end),
    ``delta`` (|achieved − subgoal| per subgoal dimension), ``achieved`` (bool), ``epsilon``
    (the SRD in force when the subgoal ended: one value per norm group, or per dimension with
    ``srd_criterion: box``).
    """
    parts = subgoal_parts(run_dir)
    if not parts:
        return {"member": np.zeros(0, np.int64), "env_step": np.zeros(0, np.int64),
                "delta": np.zeros((0, 0)), "achieved": np.zeros(0, bool), "epsilon": np.zeros((0, 0))}
    loaded = [read_subgoal_part(path) for _, path in parts]
    for (_, path), data in zip(parts, loaded):
        for key in ("delta", "epsilon"):
            if data[key].shape[1] != loaded[0][key].shape[1]:
                raise RunFolderError(path, f"garbled: {key} has {data[key].shape[1]} columns, "
                                           f"{parts[0][1].name} has {loaded[0][key].shape[1]}")
    return {k: np.concatenate([d[k] for d in loaded]) for k in SUBGOAL_FIELDS}


def final_success(rows: list[dict[str, float]], member: int, total_steps: int,
                  fraction: float = FINAL_FRACTION) -> float:
    """The paper's metric: mean eval success over evaluations in the last ``fraction`` of training steps."""
    return window_means(rows, member, (1.0 - fraction) * total_steps, float("inf"), "eval_success")


def write_summary(run_dir: Path, summary: dict[str, Any]) -> None:
    atomic_write_text(run_dir / "summary.json", json.dumps(summary, indent=2))


def read_summary(run_dir: Path) -> dict[str, Any]:
    """``summary.json``, checked: a JSON object whose ``final_success`` holds a number (or null) per member."""
    path = Path(run_dir) / "summary.json"
    data = read_json(path)
    values = data.get("final_success") if isinstance(data, dict) else None
    if not isinstance(values, list) or not all(
            v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
        raise RunFolderError(path, f"final_success: expected a list with a number (or null) per member, "
                                   f"got {shown(values if isinstance(data, dict) else data)}")
    return data


STARTS = "starts.jsonl"


def record_start(run_dir: Path, start: dict[str, Any]) -> None:
    """Add one trainer start to ``starts.jsonl`` (the file is rewritten whole, atomically)."""
    path = Path(run_dir) / STARTS
    before = _ended_text(path) if path.exists() else ""
    atomic_write_text(path, before + json.dumps(start, sort_keys=True) + "\n")


def read_starts(run_dir: Path) -> list[dict[str, Any]]:
    """The trainer starts of a run folder, oldest first; each a JSON object with a ``versions`` object."""
    path = Path(run_dir) / STARTS
    if not path.exists():
        return []
    starts = []
    for number, line in enumerate(_ended_text(path).splitlines(), 1):
        try:
            start = json.loads(line)
        except json.JSONDecodeError:
            raise RunFolderError(path, f"garbled: line {number} is not JSON") from None
        if not isinstance(start, dict) or not isinstance(start.get("versions"), dict):
            raise RunFolderError(path, f"line {number}: expected an object with a versions object, got {shown(start)}")
        starts.append(start)
    return starts


def recorded_versions(run_dir: Path) -> list[dict[str, Any]]:
    """What a run was trained with: ``config.yaml``'s ``versions``, then each recorded start's (a
    resumed run may have started on other hosts)."""
    return [read_config(run_dir).get("versions", {})] + [s["versions"] for s in read_starts(run_dir)]


def trained_with(run_dir: Path) -> list[str]:
    """The asrd commits a run was trained with: ``config.yaml``'s, then each recorded start's, once each."""
    return list(dict.fromkeys(str(v.get("asrd_commit", "unrecorded")) for v in recorded_versions(run_dir)))


def mark_done(run_dir: Path) -> None:
    atomic_write_text(run_dir / "DONE", "done\n")


def is_done(run_dir: Path) -> bool:
    return (Path(run_dir) / "DONE").exists()


# Run folders that passed check_run_folder in this process: resolved path -> the state of their
# files then (``_folder_state``). A folder whose files are all as they were is not read again.
_SOUND_FOLDERS: dict[Path, tuple[tuple[str, int, int, int, int], ...]] = {}
# A passing check is remembered only for a folder whose newest file changed longer ago than this:
# file times are kept at the kernel's clock tick, so a file rewritten at its own size within one
# tick of a check would look unchanged (git's "racy clean" files; it re-reads them the same way).
SETTLED_S = 2.0


def _folder_state(run_dir: Path) -> tuple[tuple[tuple[str, int, int, int, int], ...], bool]:
    """(path, size, inode, mtime, ctime) of every file under ``run_dir`` but its checkpoints
    (which ``check_run_folder`` does not read), and whether every one of them is settled.

    An atomic write (a rename) changes the inode and the times; an in-place write changes the
    ctime, which nothing but the kernel sets. A file that goes while the folder is listed (a live
    run's temporary file, renamed) leaves the folder unsettled.
    """
    entries = []
    vanished = False
    for root, dirs, files in os.walk(run_dir):
        if Path(root) == run_dir:
            dirs[:] = [d for d in dirs if d != "checkpoints"]
        for name in files:
            try:
                st = os.stat(os.path.join(root, name))
            except FileNotFoundError:
                vanished = True
                continue
            entries.append((os.path.relpath(os.path.join(root, name), run_dir), st.st_size, st.st_ino,
                            st.st_mtime_ns, st.st_ctime_ns))
    entries.sort()
    newest = max((max(e[3], e[4]) for e in entries), default=0)
    return tuple(entries), not vanished and newest < time.time_ns() - int(SETTLED_S * 1e9)


def check_run_folder(run_dir: Path) -> None:
    """Read every record of a run folder; ``RunFolderError`` names the first bad file.

    Beyond each file's own checks: the members named in ``metrics.csv`` and in the subgoal parts
    exist in ``config.yaml``, and a finished run (``DONE``) has ``summary.json`` with one value per
    member and, for every member that trained to the end, the evaluation the trainer makes when its
    budget runs out (so a ``metrics.csv`` cut at a line end is found too). ``DONE`` is looked at
    first: it is written last, so a run that is finished then has every file in its final state.

    A folder that passed once in this process, with every file as it was then (same size, inode and
    times) and settled (``SETTLED_S``), passes again without being read: a report or a sweep over
    many budgets meets the same committed folders several times.
    """
    run_dir = Path(run_dir)
    key = run_dir.resolve()
    state, settled = _folder_state(run_dir)
    if _SOUND_FOLDERS.get(key) == state:
        return
    _read_run_folder(run_dir)
    if settled:
        _SOUND_FOLDERS[key] = state


def _read_run_folder(run_dir: Path) -> None:
    """``check_run_folder``'s reading: every record, raising ``RunFolderError`` at the first bad one."""
    done = is_done(run_dir)
    data = read_config(run_dir)
    if data.get("algo") in FLAT_BASELINE_ALGOS:  # read_config checked these two
        n_members, steps = len(data["members"]), int(data["steps"])
    else:
        config = from_dict(data)
        n_members, steps = config.n_members, config.steps
    read_starts(run_dir)
    rows = read_metrics(run_dir)
    for row in rows:
        if row["member"] >= n_members:
            raise RunFolderError(run_dir / "metrics.csv", f"member: expected an index below {n_members} "
                                                          f"(the members of config.yaml), got {row['member']}")
    for row in read_learner(run_dir):
        if row["member"] >= n_members:
            raise RunFolderError(run_dir / "learner.csv", f"member: expected an index below {n_members} "
                                                          f"(the members of config.yaml), got {row['member']}")
    subgoal_members = read_subgoals(run_dir)["member"]
    outside = subgoal_members[(subgoal_members < 0) | (subgoal_members >= n_members)]
    if len(outside):
        raise RunFolderError(run_dir / "subgoals", f"member: expected an index below {n_members} "
                                                   f"(the members of config.yaml), got {outside[0]}")
    statuses: list[Any] = [{"status": "finished"}] * n_members
    if done or (run_dir / "summary.json").exists():
        summary = read_summary(run_dir)
        values = summary["final_success"]
        if len(values) != n_members:
            raise RunFolderError(run_dir / "summary.json", f"final_success: expected {n_members} values "
                                                           f"(one per member), got {len(values)}")
        statuses = summary.get("member_status", statuses)
        if not (isinstance(statuses, list) and len(statuses) == n_members
                and all(isinstance(x, dict) and isinstance(x.get("status"), str) for x in statuses)):
            raise RunFolderError(run_dir / "summary.json", f"member_status: expected a mapping with a status per "
                                                           f"member ({n_members}), got {shown(statuses)}")
    if done:
        for member in range(n_members):
            if statuses[member]["status"] != "finished" or "ended_early_at" in statuses[member]:
                continue  # stopped by a failure or by successive halving: no evaluation at the end
            if not any(r["member"] == member and r["env_steps"] >= steps for r in rows):
                raise RunFolderError(run_dir / "metrics.csv", f"truncated: the run is finished (DONE) but "
                                                              f"member {member} has no evaluation at env step "
                                                              f"{steps:,}")


@dataclass(frozen=True)
class CheckpointRef:
    round_index: int
    path: Path


def list_checkpoints(run_dir: Path) -> list[CheckpointRef]:
    """Checkpoints of a run, newest first."""
    found = []
    for p in (Path(run_dir) / "checkpoints").glob("round_*.pt"):
        try:
            found.append(CheckpointRef(int(p.stem.split("_")[1]), p))
        except ValueError:
            continue
    return sorted(found, key=lambda c: -c.round_index)


def checkpoint_path(run_dir: Path, round_index: int) -> Path:
    return Path(run_dir) / "checkpoints" / f"round_{round_index:07d}.pt"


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
