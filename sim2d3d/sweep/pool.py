"""Local backend: a pool of worker processes (spawn / forkserver), one GL context each.

Each worker has its own pipe, so the parent knows which job runs where: a job past its wall-clock
limit gets its worker SIGKILLed and replaced (the job becomes a `timeout` event), a worker that
dies becomes a `died` event. Each worker is single-threaded (:data:`WORKER_ENV`). Workers ignore SIGINT (the parent handles Ctrl-C) and exit when the
parent goes away (EOF on the pipe).

A process that runs many short sweeps one after another (the RLVR experiment: ~30 of them) wraps them
in `keep_pools()`: a sweep then takes its pool from `local_pool` and hands it back with `release`, and
the next sweep of the same size, imports and start method gets the same warm workers instead of
spawning new ones (~1.5-2.5 s a worker: imports, the GL context, the first draw). A worker holds no
episode state between jobs (each job builds its scene from its spec), so records do not change.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import signal
import time
from enum import Enum
from multiprocessing.connection import wait
from typing import Any, NamedTuple, Sequence


class EventKind(str, Enum):
    """How a submitted job ended."""

    OK = "ok"  # the stage returned: value is its result (EpisodeDone or PromptsReady)
    TIMEOUT = "timeout"  # past its wall-clock limit; the worker was killed and replaced
    ERROR = "error"  # the stage raised (outside its own guard): value is the message
    DIED = "died"  # the worker process ended during the stage (killed, crashed); it was replaced


class Event(NamedTuple):
    """What became of a submitted job (a :mod:`sim2d3d.sweep.jobs` job); `worker` names where it ran."""

    job: Any
    kind: EventKind
    value: Any
    worker: str


def _worker_main(conn, imports: Sequence[str]) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import traceback

    try:
        from sim2d3d.sweep import stages

        stages.import_plugins(imports)
        stages.warm_up()
        conn.send(("ready", os.getpid()))
    except Exception:  # noqa: BLE001
        conn.send(("dead", traceback.format_exc()))
        return
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        try:
            out = (EventKind.OK, stages.run_job(job))
        except Exception as e:  # noqa: BLE001
            out = (EventKind.ERROR, f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=8)}")
        try:
            conn.send(out)
        except (EOFError, OSError, BrokenPipeError):
            return


WORKER_ENV = {
    "LP_NUM_THREADS": "0",  # llvmpipe rasterises in the calling thread: no render threads competing
    "OMP_NUM_THREADS": "1",  # one core per worker; parallelism comes from the workers
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}
"""Set in worker processes unless already set in the environment."""


def worker_env() -> dict:
    return {k: v for k, v in WORKER_ENV.items() if k not in os.environ}


@contextlib.contextmanager
def _environ(extra: dict):
    """`extra` in os.environ while a spawned child copies it (restored right after)."""
    os.environ.update(extra)
    try:
        yield
    finally:
        for k in extra:
            os.environ.pop(k, None)


class _Worker:
    def __init__(self, ctx, imports, index: int):
        self.index = index
        self.conn, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(target=_worker_main, args=(child, list(imports)), daemon=True,
                                name=f"sim2d3d-sweep-{index}")
        with _environ(worker_env()):
            self.proc.start()
        child.close()
        self.ready = False
        self.job = None
        self.deadline = None
        self.started = None

    @property
    def name(self) -> str:
        return f"local-{self.index}:{self.proc.pid}"

    def kill(self) -> None:
        try:
            self.proc.kill()
        except Exception:  # noqa: BLE001
            pass
        self.proc.join(5)
        self.conn.close()


class LocalPool:
    """`submit(job, timeout_s)` / `poll(timeout) -> [Event]`; a job is sent to its worker as it is."""

    def __init__(self, n_workers: int, imports: Sequence[str] = (), start_method: str = "spawn"):
        self.ctx = mp.get_context(start_method)
        self.imports = list(imports)
        self._next = 0
        self.workers = [self._spawn() for _ in range(max(1, int(n_workers)))]
        self.respawns = 0
        self.start_failures = 0

    def _spawn(self) -> _Worker:
        self._next += 1
        return _Worker(self.ctx, self.imports, self._next - 1)

    @property
    def capacity(self) -> int:
        return len(self.workers)

    def idle(self) -> int:
        return sum(1 for w in self.workers if w.ready and w.job is None)

    def busy(self) -> int:
        return sum(1 for w in self.workers if w.job is not None)

    def submit(self, job, timeout_s: float) -> None:
        for w in self.workers:
            if w.ready and w.job is None:
                w.conn.send(job)
                w.job, w.started = job, time.monotonic()
                w.deadline = w.started + float(timeout_s)
                return
        raise RuntimeError("no idle worker")

    def _replace(self, w: _Worker) -> None:
        w.kill()
        self.workers[self.workers.index(w)] = self._spawn()
        self.respawns += 1

    def poll(self, timeout: float) -> list[Event]:
        events: list[Event] = []
        now = time.monotonic()
        deadlines = [w.deadline for w in self.workers if w.job is not None]
        if deadlines:
            timeout = max(0.0, min(timeout, min(deadlines) - now))
        waitables = {}
        for w in self.workers:
            waitables[w.conn] = w
            waitables[w.proc.sentinel] = w
        ready = wait(list(waitables), timeout)
        handled = set()
        for obj in ready:
            w = waitables[obj]
            if id(w) in handled:
                continue
            handled.add(id(w))
            msg = None
            try:
                if w.conn.poll():
                    msg = w.conn.recv()
            except (EOFError, OSError):
                msg = None
            if msg is not None and msg[0] == "ready":
                w.ready = True
                continue
            if msg is not None and msg[0] in (EventKind.OK, EventKind.ERROR):
                events.append(Event(w.job, EventKind(msg[0]), msg[1], w.name))
                w.job = w.deadline = None
                continue
            # the worker died (or failed to start)
            if not w.ready:
                self.start_failures += 1
                if (msg is not None and msg[0] == "dead") or self.start_failures > 3:
                    why = msg[1] if msg is not None else f"exit code {w.proc.exitcode}"
                    self.close()
                    raise RuntimeError(f"sweep worker failed to start:\n{why}")
            w.proc.join(1)
            if w.job is not None:
                events.append(Event(w.job, EventKind.DIED, f"worker died (exit code {w.proc.exitcode})", w.name))
            self._replace(w)
        now = time.monotonic()
        for w in list(self.workers):
            if w.job is not None and w.deadline is not None and now >= w.deadline:
                events.append(Event(w.job, EventKind.TIMEOUT, f"exceeded {w.deadline - w.started:.0f} s wall clock", w.name))
                self._replace(w)
        return events

    def release(self) -> None:
        """Done with the pool: kept for the next `local_pool` of its kind inside `keep_pools()` when
        every worker is alive and idle; closed otherwise."""
        key = getattr(self, "_keep_key", None)
        if _kept is not None and key is not None and key not in _kept and self.busy() == 0 and all(
                w.proc.is_alive() for w in self.workers):
            _kept[key] = self
            return
        self.close()

    def close(self) -> None:
        for w in self.workers:
            try:
                if w.job is None and w.ready:
                    w.conn.send(None)
            except Exception:  # noqa: BLE001
                pass
        t_end = time.monotonic() + 2.0
        for w in self.workers:
            if w.job is not None:
                w.kill()
            else:
                w.proc.join(max(0.0, t_end - time.monotonic()))
                if w.proc.is_alive():
                    w.kill()
        self.workers = []


_kept: dict | None = None
"""Inside `keep_pools()`: idle pools by (workers, imports, start method); None outside."""


@contextlib.contextmanager
def keep_pools():
    """Within the block, pools handed back with `LocalPool.release` are kept for the next `local_pool`
    of their kind; all are closed when the outermost block ends."""
    global _kept
    outer = _kept is None
    if outer:
        _kept = {}
    try:
        yield
    finally:
        if outer:
            pools, _kept = _kept, None
            for pool in pools.values():
                pool.close()


def local_pool(n_workers: int, imports: Sequence[str] = (), start_method: str = "spawn") -> LocalPool:
    """A pool of `n_workers`: inside `keep_pools()` the one an earlier sweep released (its counters
    reset), else a new one. Hand it back with `release()`."""
    key = (max(1, int(n_workers)), tuple(imports), str(start_method))
    pool = _kept.pop(key, None) if _kept is not None else None
    if pool is None:
        pool = LocalPool(n_workers, imports, start_method)
    pool.respawns = pool.start_failures = 0
    pool._keep_key = key
    return pool
