"""The sweep's main loop: schedules episode stages on a backend, writes records as they finish.

Two ways an episode gets its answers (``inference=``):

- ``worker`` (default for policies whose scheduling traits say ``runs_in_worker``: those that need
  the ground truth, i.e. the oracle): the whole episode runs in one worker (a :class:`~jobs.FullJob`).
- ``main`` (default for every other policy: model adapters): phase A in a worker renders the
  prompts (a :class:`~jobs.PromptJob`), the main process gets the answers
  (:class:`inference.InferenceQueue`: many calls in flight and/or batched) while workers go on
  simulating other episodes, then phase B in a worker rebuilds the episode and runs it with those
  answers (an :class:`~jobs.AnswerJob`).

:class:`loop.EventLoop` runs the jobs (:mod:`sim2d3d.sweep.jobs`) on the backend. Records
(:class:`~sim2d3d.results.EpisodeResult`) are appended in completion order; each is a pure
function of its key and the base config, so the worker count, backend and order change only the
volatile fields (``timings_s``, ``run``). A rerun skips every episode with a record except those
whose worker was lost (died or hung), which it tries again up to ``max_attempts`` times
(:mod:`sim2d3d.sweep.attempts`); the store keeps one line per episode.
"""

from __future__ import annotations

import shlex
import sys
import time
from dataclasses import dataclass, field
from typing import Sequence

from sim2d3d.config import ConfigError
from sim2d3d.config.paths import out_dir
from sim2d3d.sweep import attempts, stages
from sim2d3d.sweep.config import SweepPlan, make_plan
from sim2d3d.sweep.loop import EventLoop
from sim2d3d.sweep.store import EpisodeStore


@dataclass
class SweepResult:
    out: str
    total: int
    skipped: int
    ran: int
    retried: int = 0  # episodes run again because their worker was lost (died or hung) before
    interrupted: bool = False
    wall_s: float = 0.0
    first_done_s: float | None = None  # seconds from start to the first finished episode
    records: dict = field(default_factory=dict)  # key -> EpisodeResult (every record in the folder)
    mode: str = "worker"
    workers: int = 0
    respawns: int = 0
    inference: dict = field(default_factory=dict)


def _combo(spec) -> tuple:
    return tuple(o for o in spec.overrides if not o.startswith("seed="))  # rounds=auto differs per scene


def _run_configs(specs) -> dict:
    """Each episode's RunConfig, loaded once per scene and swept combination (the policy ignores the seed)."""
    from sim2d3d.config import load_config

    by_combo: dict = {}
    for s in specs:
        if _combo(s) not in by_combo:
            by_combo[_combo(s)] = load_config(list(s.overrides))
    return {s.key: by_combo[_combo(s)] for s in specs}


def _inference_mode(cfg, run_cfgs: dict) -> str:
    """`worker` when every policy answers in the episode's worker (its traits say so, e.g. the oracle)."""
    from sim2d3d.policies import policy_traits

    if any(int(getattr(c, "rounds", 1)) > 1 for c in run_cfgs.values()):
        if cfg.inference == "main":  # phase A/B serve one round: a later round's image needs the first executed
            raise ConfigError("inference=main serves only round 1 of an episode; with rounds > 1 use inference=worker "
                              "(or auto): the whole episode, every round, runs in the worker, its policy built there")
        return "worker"
    if cfg.inference != "auto":
        return str(cfg.inference)
    return "worker" if all(policy_traits(c.policy).runs_in_worker for c in run_cfgs.values()) else "main"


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


def _todo(plan: SweepPlan, store: EpisodeStore, log) -> tuple[list, SweepResult]:
    """The episodes to run: those without a record, and those whose worker was lost with tries left."""
    if store.dropped_bytes:
        log(f"episodes.jsonl: dropped a truncated last line ({store.dropped_bytes} bytes)")
    if store.compacted:
        log(f"episodes.jsonl: dropped {store.compacted} superseded line(s) (a rerun's record was written after them)")
    n_max = int(plan.cfg.max_attempts)
    todo = [s for s in plan.specs if attempts.to_run(store.records.get(s.key), n_max)]
    result = SweepResult(str(plan.cfg.out), len(plan.specs), len(plan.specs) - len(todo), 0,
                         retried=sum(1 for s in todo if store.done(s.key)))
    if result.retried:
        log(f"retrying {result.retried} episode(s) whose worker died or hung (max_attempts={n_max})")
    return todo, result


def _report_lost(plan: SweepPlan, store: EpisodeStore, log) -> None:
    """One line when episodes of the plan lost their worker: how many a rerun retries, how many gave up."""
    n_max = int(plan.cfg.max_attempts)
    lost = [store.records[s.key] for s in plan.specs if s.key in store.records]
    lost = [r for r in lost if attempts.lost(r)]
    if lost:
        again = sum(1 for r in lost if attempts.to_run(r, n_max))
        log(f"{len(lost)} episode(s) lost their worker (died or hung): rerunning the command retries {again}; "
            f"{len(lost) - again} kept as they are after max_attempts={n_max} tries")


def resume_hint(plan: SweepPlan) -> str:
    return "python -m sim2d3d.sweep " + " ".join(shlex.quote(a) for a in plan.argv)


def run_sweep(argv: Sequence[str] | SweepPlan, *, log=None) -> SweepResult:
    """Runs (or resumes) the sweep described by `argv` (sweep keys and RunConfig overrides)."""
    from sim2d3d.policies import make_policy
    from sim2d3d.sweep.inference import InferenceQueue
    from sim2d3d.html_report import sweep_report
    from sim2d3d.sweep.summary import write_summaries

    log = log or (lambda msg: print(msg, file=sys.stderr))
    plan = argv if isinstance(argv, SweepPlan) else make_plan(list(argv))
    cfg = plan.cfg
    try:
        stages.import_plugins(list(cfg.imports))
    except ImportError as e:
        raise ConfigError(f"imports: {e}") from None
    t_start = time.monotonic()
    try:
        store = EpisodeStore(out_dir(cfg.out))  # a file or a folder that cannot be written: one line
    except OSError as e:
        raise ConfigError(f"out={cfg.out}: cannot write there ({e.strerror or e})") from None
    infer = InferenceQueue(make_policy, int(cfg.batch_size), int(cfg.concurrency))
    try:
        manifest = {"base_config": plan.base_config, "base_hash": plan.base_hash,
                    "swept_keys": list(plan.swept_keys), "command": resume_hint(plan)}
        store.check_manifest(manifest, write=False)  # another base config in this folder is refused first
        todo, result = _todo(plan, store, log)
        run_cfgs = _run_configs(todo)
        result.mode = _inference_mode(cfg, run_cfgs)
        _open_policies(run_cfgs, result.mode, infer)
        store.check_manifest(manifest)  # written once every policy took its settings (a bad one leaves none)
        if todo:
            EventLoop(plan, store, infer, run_cfgs, result, t_start).run(todo)
        else:
            log(f"all {len(plan.specs)} episodes already in {store.path}")
        result.records = dict(store.records)
        result.wall_s = time.monotonic() - t_start if todo else 0.0
        write_summaries(cfg.out, store.records.values(), plan.swept_keys, plots=bool(cfg.plots))
        if cfg.report:  # also out/report/report.html; a failure there is one log line
            sweep_report(cfg.out, log)
        _report_lost(plan, store, log)
        if result.interrupted:
            done = sum(1 for s in plan.specs if store.done(s.key))
            log(f"\ninterrupted: {done}/{len(plan.specs)} episodes in {store.path}; summaries written.\n"
                f"resume with: {resume_hint(plan)}")
        return result
    finally:
        infer.close()
        store.close()
