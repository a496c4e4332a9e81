"""The sweep's event loop: typed jobs to the backend, one handler per event kind, records to the store.

:class:`_Scheduler` holds the queues (episodes to start, answered episodes waiting for phase B, and
how many are in between) and says which job goes to the next idle worker. :class:`EventLoop`
submits, waits for backend events (a stage's record, phase A's prompts, a timeout, a worker error)
and inference events (answers, an inference error), and hands each to its handler; every record
ends in :meth:`EventLoop._finish` (sample files, `run` fields with the try count, append, progress).
A stage that gave no record because its worker died or hung gets one marked lost
(:mod:`sim2d3d.sweep.attempts`: a rerun tries it again).
"""

from __future__ import annotations

import signal
import sys
import time
from collections import deque

from sim2d3d.results import EpisodeId, EpisodeResult, Failure
from sim2d3d.sweep import attempts, stages
from sim2d3d.sweep.config import SweepPlan, default_workers
from sim2d3d.sweep.jobs import AnswerJob, EpisodeDone, FullJob, Job, PromptJob, PromptsReady
from sim2d3d.sweep.pool import Event, EventKind
from sim2d3d.sweep.sample_dir import key_dir
from sim2d3d.sweep.store import EpisodeStore


def _make_backend(plan: SweepPlan, n_jobs: int):
    cfg = plan.cfg
    imports = list(cfg.imports)
    if cfg.backend == "ray":
        from sim2d3d.sweep.ray_backend import RayBackend

        return RayBackend(int(cfg.workers), cfg.ray.address, cfg.ray.num_cpus, imports)
    from sim2d3d.sweep.pool import local_pool

    n = int(cfg.workers) if int(cfg.workers) > 0 else default_workers(n_jobs)
    return local_pool(min(n, max(n_jobs, 1)), imports, str(cfg.start_method))


class _Scheduler:
    """Which job goes to the next idle worker: phase B first, then new episodes.

    In `main` mode at most `max_between` episodes are between their phase A submission and their
    phase B submission (rendered prompts waiting for answers hold memory).
    """

    def __init__(self, todo, mode: str, config_hash: str, max_between: int):
        self.todo = deque(todo)  # EpisodeSpecs not yet submitted
        self.ready: deque[AnswerJob] = deque()  # answered, waiting for a worker
        self.between = 0
        self.mode, self.config_hash, self.max_between = mode, config_hash, max_between

    def next_job(self) -> Job | None:
        if self.ready:
            self.between -= 1
            return self.ready.popleft()
        if not self.todo:
            return None
        if self.mode == "worker":
            return FullJob(self.todo.popleft(), self.config_hash)
        if self.between < self.max_between:
            self.between += 1
            return PromptJob(self.todo.popleft(), self.config_hash)
        return None

    def answered(self, job: AnswerJob) -> None:
        self.ready.append(job)

    def dropped(self) -> None:
        """An episode left the in-between stretch with a record (phase A or its inference failed)."""
        self.between -= 1

    def pending(self) -> bool:
        return bool(self.todo or self.ready)

    def saturated(self) -> bool:
        return self.between >= self.max_between


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


class EventLoop:
    """Submits jobs while workers are idle, handles backend and inference events, appends records."""

    def __init__(self, plan: SweepPlan, store: EpisodeStore, infer, run_cfgs: dict, result, t_start: float):
        """`infer`: the InferenceQueue; `run_cfgs`: key -> RunConfig; `result`: the SweepResult it fills."""
        self.plan, self.store, self.infer, self.run_cfgs = plan, store, infer, run_cfgs
        self.result, self.t_start = result, t_start
        self.mode = result.mode
        self.timeout_s = float(plan.cfg.episode_timeout_s)
        self.backend = self.sched = self.progress = None

    def run(self, todo) -> None:
        """Runs every job of `todo`; Ctrl-C / SIGTERM stop it cleanly (`result.interrupted`)."""
        self.backend = _make_backend(self.plan, len(todo))
        self.result.workers = self.backend.capacity
        max_between = 2 * self.backend.capacity + max(self.infer.batch_size, 1) * max(self.infer.concurrency, 1)
        self.sched = _Scheduler(todo, self.mode, self.plan.base_hash, max_between)
        prev_term = signal.signal(signal.SIGTERM, _raise_interrupt)
        self.progress = _Progress(self.plan, self.store, {s.key for s in todo}, enabled=bool(self.plan.cfg.progress))
        try:
            while self._step():
                pass
        except KeyboardInterrupt:
            self.result.interrupted = True
        finally:
            signal.signal(signal.SIGTERM, prev_term)
            self.result.respawns = getattr(self.backend, "respawns", 0)
            getattr(self.backend, "release", self.backend.close)()  # a local pool may be kept (keep_pools)
            self.infer.close()
            self.progress.close()
        self.result.inference = {"max_in_flight": self.infer.max_in_flight_seen,
                                 "batch_sizes": list(self.infer.batch_sizes)}

    def _step(self) -> bool:
        """One turn: submit, wait for events, handle them; False once nothing is left anywhere."""
        while self.backend.idle() > 0:
            job = self.sched.next_job()
            if job is None:
                break
            self.backend.submit(job, self.timeout_s)
        if not (self.sched.pending() or self.backend.busy() or self.infer.queued() or self.infer.in_flight()):
            return False
        events = self.backend.poll(0.02 if self.mode == "main" else 0.5)
        for ev in events:
            self._HANDLERS[ev.kind](self, ev)
        if self.mode == "main":
            self._pump_inference(wait_s=0.0 if events else 0.005)
        return True

    # -- backend events
    def _on_ok(self, ev: Event) -> None:
        if isinstance(ev.value, PromptsReady):
            self._on_prompts(ev.job, ev.value)
        else:
            self._on_record(ev.job, ev.value, ev.worker)

    def _on_record(self, job: Job, done: EpisodeDone, worker: str) -> None:
        if isinstance(job, PromptJob):  # phase A ended in a record
            self.sched.dropped()
        record, dt = done.record, getattr(job, "inference_s", 0.0)
        if dt:
            record = record.replace(timings_s={**record.timings_s, "policy": round(dt, 4)})
        self._finish(job, record, done.files, worker, job.stage, dt)

    def _on_prompts(self, job: PromptJob, ready: PromptsReady) -> None:
        from sim2d3d.policies import PolicyRequest

        eid = EpisodeId(job.spec.scene, job.spec.seed)
        requests = [PolicyRequest(p, ready.ground_truth, eid) for p in ready.prompts]
        self.infer.put((job, ready._replace(prompts=())), self.run_cfgs[job.spec.key].policy, requests)

    def _on_timeout(self, ev: Event) -> None:
        self._on_lost(ev, Failure.TIMEOUT, attempts.HUNG)

    def _on_worker_died(self, ev: Event) -> None:
        self._on_lost(ev, Failure.ERROR, attempts.DIED)

    def _on_worker_error(self, ev: Event) -> None:
        self._on_lost(ev, Failure.ERROR, None)

    def _on_lost(self, ev: Event, failure: Failure, lost: str | None) -> None:
        """The stage gave no record (hung, died or raised): a `failure` record in its place; one
        whose worker was `lost` (died / hung) says whether a rerun retries it."""
        if isinstance(ev.job, PromptJob):
            self.sched.dropped()
        detail = f"{ev.job.stage} stage: {ev.value}"
        if lost:
            detail += attempts.lost_note(self._attempt(ev.job.spec.key), int(self.plan.cfg.max_attempts))
        record = stages.failure_result(ev.job.spec, failure, detail)
        self._finish(ev.job, record, {}, ev.worker, ev.job.stage, lost=lost)

    _HANDLERS = {EventKind.OK: _on_ok, EventKind.TIMEOUT: _on_timeout, EventKind.DIED: _on_worker_died,
                 EventKind.ERROR: _on_worker_error}

    # -- inference events (main mode)
    def _pump_inference(self, wait_s: float) -> None:
        self.infer.dispatch(flush=not self.sched.todo or self.backend.idle() > 0 or self.sched.saturated())
        for (job, ready), answers, err, dt in self.infer.collect(wait_s):
            if err is None:
                self._on_answers(job, ready, answers, dt)
            else:
                self._on_inference_error(job, ready, err, dt)

    def _on_answers(self, job: PromptJob, ready: PromptsReady, answers: list, dt: float) -> None:
        options = self.infer.parse_options(self.run_cfgs[job.spec.key].policy)
        self.sched.answered(AnswerJob(job.spec, job.config_hash, tuple(answers), ready.digests, options, dt))

    def _on_inference_error(self, job: PromptJob, ready: PromptsReady, err: str, dt: float) -> None:
        self.sched.dropped()
        record = stages.failure_result(job.spec, Failure.MODEL_ERROR, err, ready.config, ready.instruction,
                                       ready.image_size, ready.ground_truth)
        self._finish(job, record, {}, "main", "inference", dt)

    # -- records
    def _attempt(self, key: str) -> int:
        """This try's number: one more than the stored record's (a rerun tries only lost episodes)."""
        return attempts.attempts(self.store.records.get(key)) + 1

    def _finish(self, job: Job, record: EpisodeResult, files: dict, worker: str, stage: str,
                inference_s: float = 0.0, lost: str | None = None) -> None:
        """Writes the sample files, then appends the record with its sweep and `run` fields."""
        spec = job.spec
        record = self._write_files(spec, record, files)
        run = {"worker": worker, "backend": self.plan.cfg.backend, "mode": self.mode, "stage": stage,
               "finished_at": round(time.time(), 3), "since_start_s": round(time.monotonic() - self.t_start, 3),
               "attempts": self._attempt(spec.key)}
        if inference_s:
            run["inference_s"] = round(inference_s, 4)
        if lost:
            run["lost"] = lost
        record = self.store.append(stages.with_sweep_fields(spec, record, job.config_hash, **run))
        self.result.ran += 1
        if self.result.first_done_s is None:
            self.result.first_done_s = time.monotonic() - self.t_start
        self.progress.update(record)

    def _write_files(self, spec, record: EpisodeResult, files: dict) -> EpisodeResult:
        """The sampled episode's files under episodes/<key>/; a failure is a flag, never a category."""
        try:
            for name, data in files.items():
                self.store.write_file(f"episodes/{key_dir(spec.key)}/{name}", data)
        except OSError as e:
            return stages.samples_failed(record, e)
        return record


class _Progress:
    """tqdm bar over the whole plan (finished episodes included, `todo` keys not), with the running success rate."""

    def __init__(self, plan: SweepPlan, store: EpisodeStore, todo: set, enabled: bool):
        keys = {s.key for s in plan.specs} - todo
        done = [r for k, r in store.records.items() if k in keys]
        self.n_ok = sum(1 for r in done if r.success)
        self.n = len(done)
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=len(keys), initial=self.n, unit="ep", dynamic_ncols=True, file=sys.stderr,
                            smoothing=0.1)
            self._postfix()

    def _postfix(self):
        if self.bar is not None and self.n:
            self.bar.set_postfix_str(f"success {self.n_ok}/{self.n} ({100.0 * self.n_ok / self.n:.1f}%)")

    def update(self, record: EpisodeResult) -> None:
        self.n += 1
        self.n_ok += int(bool(record.success))
        if self.bar is not None:
            self.bar.update(1)
            self._postfix()

    def close(self):
        if self.bar is not None:
            self.bar.close()
