"""Members' envs in worker processes: ``EnvPool`` and the ``RemoteEnv`` proxies the members hold.

With many members in one process, stepping their envs one after another in Python limits the
process. A pool of N worker processes holds the envs instead: member k's training and evaluation
envs live in worker k mod N, each its own instance, built there with the constructor arguments the
trainer would use in-process. ``step_all`` sends the actions of every running member at once, one
message per worker, and the workers step their envs side by side. Every random draw of a member
stays in the member's own stream in the training process, and every env gets exactly the calls it
would get in-process, in the same order, so a member's run is bit-identical with or without the
pool and for any N.

An exception raised by an env in a worker is raised again in the training process. A worker ends
when its pool closes (``close``; also at the exit of the training process) or when the training
process dies (its end of the pipe closes).
"""

from __future__ import annotations

import atexit
import multiprocessing
import pickle
import signal
import traceback
import weakref
from typing import Any, Sequence

from envs.external import EnvSettings


class EnvWorkerError(RuntimeError):
    """An env in a worker raised an exception that could not be sent back; the message holds its traceback."""


def _serve(conn: Any, env: str, settings: EnvSettings | None) -> None:
    """A worker's loop: build, step and call the envs it holds, as the training process asks.

    It ignores SIGINT: an interrupt is the training process's to handle (it closes the pool)."""
    import envs

    signal.signal(signal.SIGINT, signal.SIG_IGN)

    env_cls = envs.env_class(env, settings)
    held: dict[int, Any] = {}
    while True:
        try:
            op, payload = conn.recv()
        except (EOFError, OSError):  # the training process is gone
            return
        try:
            if op == "make":
                key, kwargs = payload
                held[key] = env_cls(**kwargs)
                reply: Any = None
            elif op == "step":
                reply = [held[key].step(action) for key, action in payload]
            elif op == "call":
                key, method, args, kwargs = payload
                reply = getattr(held[key], method)(*args, **kwargs)
            elif op == "close":
                for item in held.values():
                    item.close()
                conn.send(("ok", None))
                return
            else:
                raise ValueError(f"env worker: unknown request {op!r}")
        except Exception as exc:  # noqa: BLE001 - raised again in the training process
            conn.send(("error", _portable(exc)))
            continue
        conn.send(("ok", reply))


def _portable(exc: Exception) -> Exception:
    """``exc`` where it survives pickling, else an ``EnvWorkerError`` with its traceback."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001
        return EnvWorkerError("".join(traceback.format_exception(exc)).strip())


class RemoteEnv:
    """A member's env that lives in a worker of ``pool``: the calls the trainer makes of an env,
    forwarded (``reset``, ``step``, ``get_state``, ``set_state``, ``compute_reward``, ``close``)."""

    def __init__(self, pool: "EnvPool", worker: int, key: int) -> None:
        self.pool, self.worker, self.key = pool, worker, key

    def reset(self, **kwargs: Any) -> Any:
        return self.pool.call(self, "reset", **kwargs)

    def step(self, action: Any) -> Any:
        return self.pool.call(self, "step", action)

    def get_state(self) -> Any:
        return self.pool.call(self, "get_state")

    def set_state(self, state: Any) -> None:
        self.pool.call(self, "set_state", state)

    def compute_reward(self, achieved: Any, desired: Any, info: Any) -> Any:
        return self.pool.call(self, "compute_reward", achieved, desired, info)

    def close(self) -> None:
        """Nothing: the pool closes its envs when it closes."""


class EnvPool:
    """``n_workers`` worker processes holding envs of ``env`` (with an external env's ``settings``)."""

    def __init__(self, n_workers: int, env: str, settings: EnvSettings | None = None) -> None:
        if n_workers < 1:
            raise ValueError(f"env workers: expected at least 1, got {n_workers}")
        ctx = multiprocessing.get_context("spawn")
        daemon = not multiprocessing.current_process().daemon  # a daemonic process may not start children
        self._conns: list[Any] = []
        self._procs: list[Any] = []
        for i in range(n_workers):
            parent, child = ctx.Pipe()
            proc = ctx.Process(target=_serve, args=(child, env, settings), name=f"asrd-env-worker-{i}", daemon=daemon)
            proc.start()
            child.close()
            self._conns.append(parent)
            self._procs.append(proc)
        self._keys = 0
        self._finalizer = weakref.finalize(self, EnvPool._shut, self._conns, self._procs)
        atexit.register(self._finalizer)

    @property
    def n_workers(self) -> int:
        return len(self._conns)

    def make(self, worker: int, **kwargs: Any) -> RemoteEnv:
        """A new env in worker ``worker`` (modulo the worker count), built as ``env_cls(**kwargs)``."""
        worker %= self.n_workers
        key = self._keys
        self._keys += 1
        self._request(worker, "make", (key, kwargs))
        return RemoteEnv(self, worker, key)

    def call(self, env: RemoteEnv, method: str, *args: Any, **kwargs: Any) -> Any:
        """``env.method(*args, **kwargs)`` in its worker; its result."""
        return self._request(env.worker, "call", (env.key, method, args, kwargs))

    def step_all(self, envs: Sequence[RemoteEnv], actions: Sequence[Any]) -> list[Any]:
        """``env.step(action)`` of every env with its action, the workers side by side; the results in
        the order of ``envs`` (each worker steps its envs in that order)."""
        by_worker: dict[int, list[int]] = {}
        for i, env in enumerate(envs):
            by_worker.setdefault(env.worker, []).append(i)
        for worker, items in by_worker.items():
            self._conns[worker].send(("step", [(envs[i].key, actions[i]) for i in items]))
        out: list[Any] = [None] * len(envs)
        failure: Exception | None = None
        for worker, items in by_worker.items():  # every reply is read, so the pipes stay in step
            try:
                for i, result in zip(items, self._reply(worker)):
                    out[i] = result
            except Exception as exc:  # noqa: BLE001 - raised once every worker answered
                failure = failure or exc
        if failure is not None:
            raise failure
        return out

    def _request(self, worker: int, op: str, payload: Any) -> Any:
        self._conns[worker].send((op, payload))
        return self._reply(worker)

    def _reply(self, worker: int) -> Any:
        try:
            status, value = self._conns[worker].recv()
        except (EOFError, OSError):
            raise EnvWorkerError(f"env worker {worker} died (exit code {self._procs[worker].exitcode})") from None
        if status == "error":
            raise value
        return value

    def close(self) -> None:
        """Close every env and end the workers."""
        self._finalizer()

    @staticmethod
    def _shut(conns: list[Any], procs: list[Any]) -> None:
        for conn, proc in zip(conns, procs):
            try:
                if proc.is_alive():
                    conn.send(("close", None))
                    conn.recv()
            except (EOFError, OSError, BrokenPipeError):
                pass
            conn.close()
        for proc in procs:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=5)
