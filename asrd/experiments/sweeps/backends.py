"""Where trainer processes run: a local process pool here, Slurm job arrays in ``slurm``.

Both call ``run_process(proc_dir, runtime, checkpoints)``, which trains the members listed in
``proc_dir/process.json`` with ``asrd.trainer.train`` on the sweep's runtime (``asrd.device.Runtime``; None:
each process folder's recorded one, else the CPU), checkpointing as ``checkpoints`` says (every so many
rounds, after so many minutes; None: as the configuration does, ``asrd.config.with_checkpoints``; neither
is part of a run's id), under an exclusive ``flock`` on ``proc_dir/.lock`` (so a sweep that was
killed and restarted never has two trainers writing one folder), with its output in
``train.log``, and records an exception in ``FAILED`` instead of raising.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
import signal
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from asrd import config as asrd_config
from asrd import runs as asrd_runs
from asrd.device import Runtime
from asrd.experiments.sweeps import store

Outcome = dict[str, Any]
OnDone = Callable[[str, Outcome], None]


@contextlib.contextmanager
def redirect_output(log: Path) -> Iterator[None]:
    """Send this process's stdout and stderr (file descriptors 1 and 2 too) into ``log``."""
    sys.stdout.flush()
    sys.stderr.flush()
    fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    saved = os.dup(1), os.dup(2)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for f in (*saved, fd):
            os.close(f)


def process_config(manifest: dict[str, Any]) -> asrd_config.RunConfig:
    """The ``RunConfig`` of the members listed in a process manifest."""
    return asrd_config.resolve(manifest["env"], manifest["algo"], manifest["overrides"],
                               [r["member"] for r in manifest["runs"]])


Checkpoints = tuple[int | None, float | None]  # (every so many rounds, after so many minutes); None: the config's


def run_process(proc_dir: str, runtime: Runtime | None = None, checkpoints: Checkpoints = (None, None)) -> Outcome:
    """Train one process folder to completion (or resume it) on ``runtime``, checkpointing as
    ``checkpoints`` says; never raises."""
    path = Path(proc_dir)
    t0 = time.time()
    try:
        with store.locked(path / store.LOCK):
            if asrd_runs.is_done(path):  # e.g. a second job for a folder that another job finished
                return {"status": "done", "seconds": 0.0}
            from asrd import trainer
            from asrd.process import configure_training_process

            configure_training_process()
            manifest = store.read_manifest(path)
            cfg = asrd_config.with_checkpoints(process_config(manifest), *checkpoints)
            with redirect_output(path / store.LOG):
                print(f"[asrd sweep] {time.strftime('%H:%M:%S')} start {manifest['process_id']} pid={os.getpid()}", flush=True)
                trainer.train(cfg, path, runtime=runtime)
                print(f"[asrd sweep] {time.strftime('%H:%M:%S')} end", flush=True)
            if not asrd_runs.is_done(path):
                raise RuntimeError("trainer returned without writing DONE")
            return {"status": "done", "seconds": time.time() - t0}
    except BaseException as err:  # noqa: BLE001 - a failed run must not stop the sweep
        if isinstance(err, KeyboardInterrupt):
            raise
        text = f"{type(err).__name__}: {err}".splitlines()[0] if str(err) else type(err).__name__
        try:
            with (path / store.LOG).open("a") as f:
                f.write(traceback.format_exc())
        except OSError:
            pass
        store.record_failure(path, text)
        return {"status": "failed", "error": text, "log": str(path / store.LOG), "seconds": time.time() - t0}


def die_with_parent() -> None:
    """Pool initializer: SIGKILL this worker when the sweep process dies (Linux prctl)."""
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        pr_set_pdeathsig = 1
        libc.prctl(pr_set_pdeathsig, signal.SIGKILL)
        if os.getppid() == 1:
            os._exit(1)
    except OSError:
        pass


@dataclass
class LocalBackend:
    """A pool of ``jobs`` worker processes, each one trainer at a time, one torch thread each, on ``runtime``,
    checkpointing as ``checkpoints`` says."""

    jobs: int = 1
    runtime: Runtime | None = None
    checkpoints: Checkpoints = (None, None)

    def run(self, proc_dirs: list[str], on_start: Callable[[str], None], on_done: OnDone) -> None:
        if not proc_dirs:
            return
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=max(1, self.jobs), mp_context=ctx,
                                    initializer=die_with_parent) as pool:
            pending: dict[cf.Future[Outcome], str] = {}
            queue = list(proc_dirs)
            while queue or pending:
                while queue and len(pending) < max(1, self.jobs):
                    d = queue.pop(0)
                    pending[pool.submit(run_process, d, self.runtime, self.checkpoints)] = d
                    on_start(d)
                finished, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                for fut in finished:
                    d = pending.pop(fut)
                    try:
                        outcome = fut.result()
                    except Exception as err:  # worker died (e.g. killed, out of memory)
                        outcome = {"status": "failed", "error": f"worker died: {type(err).__name__}: {err}",
                                   "log": str(Path(d) / store.LOG)}
                        store.record_failure(Path(d), outcome["error"])
                    on_done(d, outcome)
