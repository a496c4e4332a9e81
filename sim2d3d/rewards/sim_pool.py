"""SimReward's simulation workers: the sweep's backends (local process pool or Ray), kept for the run.

:class:`EpisodeRunner` starts the backend once (local: `workers` processes, each importing the
pipeline and making its GL context once, see :mod:`sim2d3d.sweep.pool`; ray: the sweep's
:class:`~sim2d3d.sweep.ray_backend.RayBackend`) and runs batches of :class:`RewardJob` on it. The
backend replaces a worker that died or ran past the timeout; the job becomes a :class:`JobOutcome`
without a record and a log line, never an exception. A backend that breaks (its replacement worker
cannot start) is logged, its jobs get no record, and the next batch starts a fresh one.

Jobs go out by prompt group (:class:`GroupQueue`): a worker that finished a completion of a prompt gets
the next completion of the same prompt, so a prompt is rendered (and its model compiled, its config
loaded) once by each worker that runs it (mostly one; `sim_job.SceneCache`), not by every worker in turn. Which worker
runs what never changes a record (a reused prompt gives the records of fresh episodes).
"""

from __future__ import annotations

import logging
import time
from typing import NamedTuple, Sequence

from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.pool import EventKind

log = logging.getLogger("sim2d3d.rewards.sim")

WORKER_IMPORTS = ("sim2d3d.rewards.sim_job",)
"""What every worker imports: registers the reward's job with the sweep's stages."""


def first_line(text, limit: int = 500) -> str:
    """The first line of `text` (any value; "" when it has none), at most `limit` characters, for a log line."""
    lines = str(text if text is not None else "").splitlines()
    return lines[0][:limit] if lines else ""


class JobOutcome(NamedTuple):
    """What became of one job: its record, or None with why (`kind`: ok, timeout, error, died)."""

    record: EpisodeResult | None
    kind: str
    message: str = ""
    worker: str = ""


def prompt_group(job) -> tuple:
    """The group of a reward job: its episode's overrides (scene, seed, settings), the scene cache's key."""
    return tuple(job.spec.overrides)


class GroupQueue:
    """Jobs waiting, by prompt group in their order. `pop(after)`: the next job of `after`'s group (the group
    of the job the now idle worker just finished) while it has one, else of the group with the most jobs left
    (a fresh prompt first; at the end a worker helps with the longest group left, so none waits idle)."""

    def __init__(self, jobs: Sequence):
        self.groups: dict[tuple, list] = {}
        for job in jobs:
            self.groups.setdefault(prompt_group(job), []).append(job)

    def __len__(self) -> int:
        return sum(len(g) for g in self.groups.values())

    def pop(self, after: tuple | None = None):
        """The next job to submit (IndexError when none is left)."""
        if not self.groups:
            raise IndexError("no job left")
        key = after if after in self.groups else max(self.groups, key=lambda k: len(self.groups[k]))
        group = self.groups[key]
        job = group.pop(0)
        if not group:  # only groups with jobs left are kept
            del self.groups[key]
        return job


class EpisodeRunner:
    """A persistent backend for reward episodes: `run(jobs) -> {cache_key: JobOutcome}`."""

    def __init__(self, cfg):  # cfg: SimRewardConfig
        self.cfg = cfg
        self.backend = None
        self.started = 0  # backends started (1 unless one broke)
        self.submitted = 0  # episodes handed to workers: the physics calls

    def start(self) -> None:
        """Starts the backend (local: waits until every worker has its GL context)."""
        if self.backend is not None:
            return
        imports = list(WORKER_IMPORTS) + list(self.cfg.imports)
        if self.cfg.backend == "ray":
            from sim2d3d.sweep.ray_backend import RayBackend

            self.backend = RayBackend(self.cfg.workers, self.cfg.ray_address, self.cfg.ray_num_cpus, imports)
        else:
            from sim2d3d.sweep.pool import LocalPool

            self.backend = LocalPool(self.cfg.workers, imports, self.cfg.start_method)
            deadline = time.monotonic() + max(60.0, self.cfg.timeout_s)
            while self.backend.idle() < self.backend.capacity and time.monotonic() < deadline:
                self.backend.poll(0.2)  # raises RuntimeError when a worker cannot start
        self.started += 1

    def run(self, jobs: Sequence) -> dict[str, JobOutcome]:
        """Runs `jobs` (RewardJobs, distinct cache keys) in parallel; every job gets an outcome."""
        out: dict[str, JobOutcome] = {}
        if not jobs:
            return out
        try:
            self.start()
            self._drive(list(jobs), out)
        except Exception as e:  # noqa: BLE001 - a broken backend never reaches the trainer
            log.error("SimReward: simulation backend failed (%s: %s); %d episode(s) get no record, "
                      "a fresh backend starts with the next call", type(e).__name__, e, len(jobs) - len(out))
            self._drop_backend()
        for job in jobs:
            out.setdefault(job.cache_key, JobOutcome(None, "error", "simulation backend failed"))
        return out

    def _drive(self, todo: list, out: dict) -> None:
        queue, pending = GroupQueue(todo), len(todo)
        finished: list[tuple] = []  # groups of the jobs just done, in order: their workers are the idle ones
        while pending:
            while queue and self.backend.idle() > 0:
                self.backend.submit(queue.pop(finished.pop(0) if finished else None), self.cfg.timeout_s)
                self.submitted += 1
            finished.clear()
            for ev in self.backend.poll(0.5):
                pending -= 1
                out[ev.job.cache_key] = self._outcome(ev)
                finished.append(prompt_group(ev.job))

    @staticmethod
    def _outcome(ev) -> JobOutcome:
        kind = EventKind(ev.kind)
        if kind is EventKind.OK:
            return JobOutcome(ev.value.record, kind.value, "", ev.worker)
        job = ev.job
        log.warning("SimReward: episode %s/%d (asks=%s) on %s: %s: %s; it gets the error reward", job.spec.scene,
                    job.spec.seed, job.asks, ev.worker, kind.value, first_line(ev.value))
        return JobOutcome(None, kind.value, str(ev.value), ev.worker)

    def _drop_backend(self) -> None:
        backend, self.backend = self.backend, None
        if backend is not None:
            try:
                backend.close()
            except Exception:  # noqa: BLE001
                pass

    def close(self) -> None:
        self._drop_backend()
