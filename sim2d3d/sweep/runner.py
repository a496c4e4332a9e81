"""The sweep's main loop: schedules episode stages on a backend, writes records as they finish.

Two ways an episode gets its answers (``inference=``):

- ``worker`` (default for policies that need the ground truth, i.e. the oracle, or whose class sets
  ``run_in_worker = True``): the whole episode runs in one worker (:func:`stages.run_full`).
- ``main`` (default for every other policy: model adapters): phase A in a worker renders the
  prompts, the main process gets the answers (:class:`inference.InferenceQueue`: many calls in
  flight and/or batched) while workers go on simulating other episodes, then phase B in a worker
  rebuilds the episode and runs it with those answers (:func:`stages.run_with_answers`).

Records are appended in completion order; each is a pure function of its key and the base config,
so the worker count, backend and order change only the volatile fields (``timings_s``, ``run``).
"""

from __future__ import annotations

import shlex
import signal
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Sequence

from sim2d3d.sweep.config import SweepPlan, default_workers, key_dir, make_plan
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
    records: dict = field(default_factory=dict)
    mode: str = "worker"
    workers: int = 0
    respawns: int = 0
    inference: dict = field(default_factory=dict)


def _run_cfg(spec):
    from sim2d3d.config import load_config

    return load_config(list(spec.overrides))


def _combo(spec) -> tuple:
    return tuple(o for o in spec.overrides if not o.startswith(("scene=", "seed=")))


def _runs_in_worker(policy_name: str) -> bool:
    from sim2d3d.policies.base import POLICIES
    import sim2d3d.policies.oracle  # noqa: F401  (registers)

    cls = POLICIES.get(policy_name)
    flag = getattr(cls, "run_in_worker", None) if cls is not None else None
    if flag is None:
        flag = bool(getattr(cls, "needs_ground_truth", policy_name == "oracle"))
    return bool(flag)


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


def run_sweep(argv: Sequence[str] | SweepPlan, *, log=None) -> SweepResult:
    """Runs (or resumes) the sweep described by `argv` (sweep keys and RunConfig overrides)."""
    from sim2d3d.policies import PolicyRequest, make_policy
    from sim2d3d.results import EpisodeId
    from sim2d3d.sweep import stages
    from sim2d3d.sweep.inference import InferenceQueue
    from sim2d3d.sweep.summary import write_summaries

    log = log or (lambda msg: print(msg, file=sys.stderr))
    plan = argv if isinstance(argv, SweepPlan) else make_plan(list(argv))
    cfg = plan.cfg
    stages.import_plugins(list(cfg.imports))
    t_start = time.monotonic()
    store = EpisodeStore(cfg.out)
    try:
        store.check_manifest({"base_config": plan.base_config, "base_hash": plan.base_hash,
                              "swept_keys": list(plan.swept_keys), "command": resume_hint(plan)})
        if store.dropped_bytes:
            log(f"episodes.jsonl: dropped a truncated last line ({store.dropped_bytes} bytes)")
        todo = [s for s in plan.specs if not store.done(s.key)]
        result = SweepResult(str(cfg.out), len(plan.specs), len(plan.specs) - len(todo), 0)

        # where answers come from; fails fast on a bad policy name / setting
        combo_cfgs: dict = {}  # the policy does not depend on scene / seed: one config per swept combination
        for s in todo:
            if _combo(s) not in combo_cfgs:
                combo_cfgs[_combo(s)] = _run_cfg(s)
        run_cfgs = {s.key: combo_cfgs[_combo(s)] for s in todo}
        names = {c.policy.name for c in combo_cfgs.values()}
        if cfg.inference == "auto":
            mode = "worker" if all(_runs_in_worker(n) for n in names) else "main"
        else:
            mode = str(cfg.inference)
        result.mode = mode
        infer = InferenceQueue(make_policy, int(cfg.batch_size), int(cfg.concurrency))
        seen_policy = set()
        for c in combo_cfgs.values():
            pk = str(c.policy)
            if pk in seen_policy:
                continue
            seen_policy.add(pk)
            if mode == "main":
                infer.policy(c.policy)
            else:
                make_policy(c.policy).close()

        if not todo:
            log(f"all {len(plan.specs)} episodes already in {store.path}")
            result.records = dict(store.records)
            write_summaries(cfg.out, list(store.records.values()), plan.swept_keys, plots=bool(cfg.plots))
            return result

        backend = _make_backend(plan, len(todo))
        result.workers = backend.capacity
        interrupted = False
        prev_term = signal.getsignal(signal.SIGTERM)

        def on_term(signum, frame):
            raise KeyboardInterrupt

        signal.signal(signal.SIGTERM, on_term)
        progress = _Progress(plan, store, enabled=bool(cfg.progress))
        timeout_s = float(cfg.episode_timeout_s)
        keys_of_plan = {s.key for s in plan.specs}

        def finish(spec, record, worker, stage, extra_s=0.0):
            files = record.pop("_files", {})
            run = record.setdefault("run", {})
            run.update({"worker": worker, "backend": cfg.backend, "mode": mode, "stage": stage,
                        "finished_at": round(time.time(), 3), "since_start_s": round(time.monotonic() - t_start, 3)})
            if extra_s:
                run["inference_s"] = round(extra_s, 4)
            store.append(record)
            if spec.sample:
                for name, data in files.items():
                    store.write_file(f"episodes/{key_dir(spec.key)}/{name}", data)
            result.ran += 1
            if result.first_done_s is None:
                result.first_done_s = time.monotonic() - t_start
            progress.update(record, keys_of_plan)

        queue = list(todo)
        ready_b: list = []  # (spec, answers, phase A info, inference seconds)
        between = 0  # episodes past phase A submission and before phase B submission
        max_between = 2 * backend.capacity + max(infer.batch_size, 1) * max(infer.concurrency, 1)
        try:
            while True:
                while backend.idle() > 0:
                    if ready_b:
                        spec, answers, info, dt = ready_b.pop(0)
                        between -= 1
                        backend.submit(("answers", spec, dt), "answers",
                                       (spec, plan.base_hash, answers, info["digests"],
                                        infer.parse_options(run_cfgs[spec.key].policy)), timeout_s)
                    elif queue and mode == "worker":
                        spec = queue.pop(0)
                        backend.submit(("full", spec, 0.0), "full", (spec, plan.base_hash), timeout_s)
                    elif queue and between < max_between:
                        spec = queue.pop(0)
                        between += 1
                        backend.submit(("prompts", spec, 0.0), "prompts", (spec, plan.base_hash), timeout_s)
                    else:
                        break
                if not (queue or ready_b or backend.busy() or infer.queued() or infer.in_flight()):
                    break
                events = backend.poll(0.02 if mode == "main" else 0.5)
                for ev in events:
                    stage, spec, dt = ev.job
                    if ev.kind == "ok":
                        value = ev.value
                        if "record" in value:
                            if stage == "prompts":
                                between -= 1
                            rec = value["record"]
                            if value.get("files"):
                                rec["_files"] = value["files"]
                            if dt:
                                rec.setdefault("timings_s", {})["policy"] = round(dt, 4)
                            finish(spec, rec, ev.worker, stage, dt)
                        else:  # phase A: prompts to answer here
                            reqs = [PolicyRequest(p, value["ground_truth"], EpisodeId(spec.scene, spec.seed))
                                    for p in value["prompts"]]
                            value.pop("prompts")
                            infer.put((spec, value), run_cfgs[spec.key].policy, reqs)
                    else:
                        if stage == "prompts":
                            between -= 1
                        cat = "timeout" if ev.kind == "timeout" else "error"
                        rec = stages.finish_record(spec, stages.failure_record(spec, cat, f"{stage} stage: {ev.value}"),
                                                   plan.base_hash)
                        finish(spec, rec, ev.worker, stage)
                if mode == "main":
                    infer.dispatch(flush=not queue or backend.idle() > 0 or between >= max_between)
                    for (spec, info), answers, err, dt in infer.collect(0.0 if events else 0.005):
                        if err is not None:
                            between -= 1
                            gt = info["ground_truth"]
                            rec = stages.failure_record(
                                spec, "model_error", err, info["config"], info["instruction"], info["image_size"],
                                {"box": stages_tolist(gt.box), "trace": stages_tolist(gt.trace), "convention": "norm1000"})
                            finish(spec, stages.finish_record(spec, rec, plan.base_hash), "main", "inference", dt)
                        else:
                            ready_b.append((spec, answers, info, dt))
        except KeyboardInterrupt:
            interrupted = True
        finally:
            signal.signal(signal.SIGTERM, prev_term)
            result.respawns = getattr(backend, "respawns", 0)
            backend.close()
            infer.close()
            progress.close()
        result.inference = {"max_in_flight": infer.max_in_flight_seen, "batch_sizes": list(infer.batch_sizes)}
        result.interrupted = interrupted
        result.records = dict(store.records)
        result.wall_s = time.monotonic() - t_start
        write_summaries(cfg.out, list(store.records.values()), plan.swept_keys, plots=bool(cfg.plots))
        if interrupted:
            done = sum(1 for s in plan.specs if store.done(s.key))
            log(f"\ninterrupted: {done}/{len(plan.specs)} episodes in {store.path}; summaries written.\n"
                f"resume with: {resume_hint(plan)}")
        return result
    finally:
        store.close()


def stages_tolist(x) -> Any:
    import numpy as np

    return None if x is None else np.asarray(x, float).round(4).tolist()


class _Progress:
    """tqdm bar over the whole plan (finished episodes included), with the running success rate."""

    def __init__(self, plan: SweepPlan, store: EpisodeStore, enabled: bool):
        keys = {s.key for s in plan.specs}
        done = [r for k, r in store.records.items() if k in keys]
        self.n_ok = sum(1 for r in done if r.get("success"))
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

    def update(self, record: dict, keys) -> None:
        self.n += 1
        self.n_ok += int(bool(record.get("success")))
        if self.bar is not None:
            self.bar.update(1)
            self._postfix()

    def close(self):
        if self.bar is not None:
            self.bar.close()
