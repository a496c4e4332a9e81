"""The sweep's main loop: schedules episode stages on a backend, writes records as they finish.

Two ways an episode gets its answers (``inference=``):

- ``worker`` (default for policies that need the ground truth, i.e. the oracle, or whose class sets
  ``run_in_worker = True``): the whole episode runs in one worker (a :class:`~jobs.FullJob`).
- ``main`` (default for every other policy: model adapters): phase A in a worker renders the
  prompts (a :class:`~jobs.PromptJob`), the main process gets the answers
  (:class:`inference.InferenceQueue`: many calls in flight and/or batched) while workers go on
  simulating other episodes, then phase B in a worker rebuilds the episode and runs it with those
  answers (an :class:`~jobs.AnswerJob`).

:class:`_EventLoop` submits what :class:`_Scheduler` says is next and handles each event kind in
its own method. Records (:class:`~sim2d3d.results.EpisodeResult`) are appended in completion
order; each is a pure function of its key and the base config, so the worker count, backend and
order change only the volatile fields (``timings_s``, ``run``).
"""

from __future__ import annotations

import shlex
import signal
import sys
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence

from sim2d3d.results import EpisodeId, EpisodeResult, Failure
from sim2d3d.sweep import stages
from sim2d3d.sweep.config import SweepPlan, default_workers, key_dir, make_plan
from sim2d3d.sweep.jobs import AnswerJob, EpisodeDone, FullJob, Job, PromptJob, PromptsReady
from sim2d3d.sweep.pool import Event, EventKind
from sim2d3d.sweep.store import EpisodeStore


@dataclass
class SweepResult:
    out: str
    total: int
    skipped: int
    ran: int
    interrupted: bool = False
    wall_s: float = 0.0
    first_done_s: float | None = None  # seconds from start to the first finished episode
    records: dict = field(default_factory=dict)  # key -> EpisodeResult (every record in the folder)
    mode: str = "worker"
    workers: int = 0
    respawns: int = 0
    inference: dict = field(default_factory=dict)


def _combo(spec) -> tuple:
    return tuple(o for o in spec.overrides if not o.startswith(("scene=", "seed=")))


def _run_configs(specs) -> dict:
    """Each episode's RunConfig, loaded once per swept combination (the policy ignores scene and seed)."""
    from sim2d3d.config import load_config

    by_combo: dict = {}
    for s in specs:
        if _combo(s) not in by_combo:
            by_combo[_combo(s)] = load_config(list(s.overrides))
    return {s.key: by_combo[_combo(s)] for s in specs}


def _runs_in_worker(policy_name: str) -> bool:
    """The policy's scheduling trait, read from its class without building it (the oracle: True)."""
    from sim2d3d.policies.base import POLICIES
    import sim2d3d.policies.oracle  # noqa: F401  (registers)

    cls = POLICIES.get(policy_name)
    flag = getattr(cls, "run_in_worker", None) if cls is not None else None
    if flag is None:
        flag = bool(getattr(cls, "needs_ground_truth", policy_name == "oracle"))
    return bool(flag)


def _inference_mode(cfg, run_cfgs: dict) -> str:
    if cfg.inference != "auto":
        return str(cfg.inference)
    names = {c.policy.name for c in run_cfgs.values()}
    return "worker" if all(_runs_in_worker(n) for n in names) else "main"


def _open_policies(run_cfgs: dict, mode: str, infer) -> None:
    """Builds each distinct policy once: fails fast on a bad name or setting; `main` mode keeps them."""
    from sim2d3d.policies import make_policy

    seen = set()
    for c in run_cfgs.values():
        if str(c.policy) in seen:
            continue
        seen.add(str(c.policy))
        if mode == "main":
            infer.policy(c.policy)
        else:
            make_policy(c.policy).close()


def _make_backend(plan: SweepPlan, n_jobs: int):
    cfg = plan.cfg
    imports = list(cfg.imports)
    if cfg.backend == "ray":
        from sim2d3d.sweep.ray_backend import RayBackend

        return RayBackend(int(cfg.workers), cfg.ray.address, cfg.ray.num_cpus, imports)
    from sim2d3d.sweep.pool import LocalPool

    n = int(cfg.workers) if int(cfg.workers) > 0 else default_workers(n_jobs)
    return LocalPool(min(n, max(n_jobs, 1)), imports, str(cfg.start_method))


def resume_hint(plan: SweepPlan) -> str:
    return "python -m sim2d3d.sweep " + " ".join(shlex.quote(a) for a in plan.argv)


def summarize(out, records: Iterable[EpisodeResult], swept_keys: Sequence[str], plots: bool = True) -> dict:
    """summary.csv / summary.md / correlations.csv (and plots) of `records`; returns their paths."""
    from sim2d3d.sweep.summary import write_summaries

    # summary.py reads record dicts until it reads EpisodeResult: the one conversion
    return write_summaries(out, [r.to_dict() for r in records], swept_keys, plots=plots)


def run_sweep(argv: Sequence[str] | SweepPlan, *, log=None) -> SweepResult:
    """Runs (or resumes) the sweep described by `argv` (sweep keys and RunConfig overrides)."""
    from sim2d3d.policies import make_policy
    from sim2d3d.sweep.inference import InferenceQueue

    log = log or (lambda msg: print(msg, file=sys.stderr))
    plan = argv if isinstance(argv, SweepPlan) else make_plan(list(argv))
    cfg = plan.cfg
    stages.import_plugins(list(cfg.imports))
    t_start = time.monotonic()
    store = EpisodeStore(cfg.out)
    infer = InferenceQueue(make_policy, int(cfg.batch_size), int(cfg.concurrency))
    try:
        store.check_manifest({"base_config": plan.base_config, "base_hash": plan.base_hash,
                              "swept_keys": list(plan.swept_keys), "command": resume_hint(plan)})
        if store.dropped_bytes:
            log(f"episodes.jsonl: dropped a truncated last line ({store.dropped_bytes} bytes)")
        todo = [s for s in plan.specs if not store.done(s.key)]
        result = SweepResult(str(cfg.out), len(plan.specs), len(plan.specs) - len(todo), 0)
        run_cfgs = _run_configs(todo)
        result.mode = _inference_mode(cfg, run_cfgs)
        _open_policies(run_cfgs, result.mode, infer)
        if todo:
            _EventLoop(plan, store, infer, run_cfgs, result, t_start).run(todo)
        else:
            log(f"all {len(plan.specs)} episodes already in {store.path}")
        result.records = dict(store.records)
        result.wall_s = time.monotonic() - t_start if todo else 0.0
        summarize(cfg.out, store.records.values(), plan.swept_keys, plots=bool(cfg.plots))
        if result.interrupted:
            done = sum(1 for s in plan.specs if store.done(s.key))
            log(f"\ninterrupted: {done}/{len(plan.specs)} episodes in {store.path}; summaries written.\n"
                f"resume with: {resume_hint(plan)}")
        return result
    finally:
        infer.close()
        store.close()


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


class _EventLoop:
    """Submits jobs while workers are idle, handles backend and inference events, appends records."""

    def __init__(self, plan: SweepPlan, store: EpisodeStore, infer, run_cfgs: dict, result: SweepResult,
                 t_start: float):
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
        self.progress = _Progress(self.plan, self.store, enabled=bool(self.plan.cfg.progress))
        try:
            while self._step():
                pass
        except KeyboardInterrupt:
            self.result.interrupted = True
        finally:
            signal.signal(signal.SIGTERM, prev_term)
            self.result.respawns = getattr(self.backend, "respawns", 0)
            self.backend.close()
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
        requests = [PolicyRequest(p, ready.ground_truth, str(eid), eid.seed) for p in ready.prompts]
        self.infer.put((job, ready._replace(prompts=())), self.run_cfgs[job.spec.key].policy, requests)

    def _on_timeout(self, ev: Event) -> None:
        self._on_lost(ev, Failure.TIMEOUT)

    def _on_worker_error(self, ev: Event) -> None:
        self._on_lost(ev, Failure.ERROR)

    def _on_lost(self, ev: Event, failure: Failure) -> None:
        """The stage gave no record (hung, crashed or raised): a `failure` record in its place."""
        if isinstance(ev.job, PromptJob):
            self.sched.dropped()
        record = stages.failure_result(ev.job.spec, failure, f"{ev.job.stage} stage: {ev.value}")
        self._finish(ev.job, record, {}, ev.worker, ev.job.stage)

    _HANDLERS = {EventKind.OK: _on_ok, EventKind.TIMEOUT: _on_timeout, EventKind.ERROR: _on_worker_error}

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
    def _finish(self, job: Job, record: EpisodeResult, files: dict, worker: str, stage: str,
                inference_s: float = 0.0) -> None:
        """Writes the sample files, then appends the record with its sweep and `run` fields."""
        spec = job.spec
        record = self._write_files(spec, record, files)
        run = {"worker": worker, "backend": self.plan.cfg.backend, "mode": self.mode, "stage": stage,
               "finished_at": round(time.time(), 3), "since_start_s": round(time.monotonic() - self.t_start, 3)}
        if inference_s:
            run["inference_s"] = round(inference_s, 4)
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
            return record.replace(flags=record.flags + (f"sample_files_failed: {type(e).__name__}: {e}",))
        return record


class _Progress:
    """tqdm bar over the whole plan (finished episodes included), with the running success rate."""

    def __init__(self, plan: SweepPlan, store: EpisodeStore, enabled: bool):
        keys = {s.key for s in plan.specs}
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
