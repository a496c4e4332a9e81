"""Renders a dataset split: the sweep's worker pool runs the observe stage (its prompt phase), the main
process stages each episode's rows and the writer turns staged episodes into the final files."""

from __future__ import annotations

import sys
import time
from collections import Counter, deque
from pathlib import Path
from typing import NamedTuple

from sim2d3d.config.paths import out_dir
from sim2d3d.dataset import staging as stg
from sim2d3d.dataset.config import DatasetPlan, Episode
from sim2d3d.dataset.rows import episode_record, png_bytes, skipped_record
from sim2d3d.dataset.writer import Writer

EPISODE_TIMEOUT_S = 300.0
MAX_ATTEMPTS = 3
"""Tries of an episode whose worker died or hung (then the run stops: a resume tries again)."""


class BuildResult(NamedTuple):
    """What a run did: episodes in the split, already done before it, rendered now; rows, skipped episodes."""

    episodes: int
    before: int
    rendered: int
    rows: int
    skipped: list
    files: list
    wall_s: float
    workers: int
    interrupted: bool = False


def make_writer(plan: DatasetPlan, staging: stg.Staging) -> Writer:
    from sim2d3d.dataset.hf import HfWriter
    from sim2d3d.dataset.sharerobot import ShareRobotWriter

    return {"hf": HfWriter, "sharerobot": ShareRobotWriter}[plan.cfg.format](plan, staging)


def _spec(plan: DatasetPlan, ep: Episode):
    from sim2d3d.sweep.config import EpisodeSpec

    return EpisodeSpec(f"{ep.scene}/seed={ep.seed}", ep.scene, ep.seed, tuple(plan.run_overrides(ep)), ())


class _Stager:
    """Turns a worker's result into a staged episode and lets the writer write what is complete."""

    def __init__(self, plan: DatasetPlan, staging: stg.Staging, writer: Writer, bar):
        self.plan, self.staging, self.writer, self.bar = plan, staging, writer, bar
        self.staged = staging.staged()

    def __call__(self, ep: Episode, value) -> None:
        from sim2d3d.sweep.jobs import EpisodeDone

        if isinstance(value, EpisodeDone):  # the observe stage raised (e.g. the object is not visible)
            reason = (value.record.failure_detail or str(value.record.failure)).strip().splitlines()
            self.staging.put(ep.index, skipped_record(ep, reason[0] if reason else "error"), None, None)
        else:
            record = episode_record(ep, str(self.plan.cfg.split), value, self.plan.overrides)
            self.staging.put(ep.index, record, png_bytes(value.prompts[0].image), self.writer.image_path(ep))
        self.staged.add(ep.index)
        self.writer.flush(self.staged, (ep.index,))
        if self.bar is not None:
            self.bar.update(1)


def _render(plan: DatasetPlan, todo: list, on_ready, n_workers: int) -> None:
    """Runs the observe stage of `todo` in `n_workers` processes; `on_ready(ep, PromptsReady | EpisodeDone)`."""
    from sim2d3d.sweep.jobs import PromptJob
    from sim2d3d.sweep.pool import EventKind, local_pool

    by_key = {_spec(plan, ep).key: ep for ep in todo}
    queue, attempts = deque(todo), Counter()
    pool = local_pool(n_workers, start_method=str(plan.cfg.start_method))
    try:
        while queue or pool.busy():
            while queue and pool.idle():
                pool.submit(PromptJob(_spec(plan, queue.popleft()), ""), EPISODE_TIMEOUT_S)
            for ev in pool.poll(0.5):
                ep = by_key[ev.job.spec.key]
                if ev.kind is EventKind.OK:
                    on_ready(ep, ev.value)
                elif ev.kind is EventKind.ERROR:
                    raise RuntimeError(f"{ev.job.spec.key}: {ev.value}")
                else:  # the worker died or hung: try again, a few times
                    attempts[ep] += 1
                    if attempts[ep] >= MAX_ATTEMPTS:
                        raise RuntimeError(f"{ev.job.spec.key}: {ev.kind.value} {MAX_ATTEMPTS} times ({ev.value})")
                    queue.appendleft(ep)
    finally:
        pool.release()


def _progress(plan: DatasetPlan, done: int):
    if not plan.cfg.progress:
        return None
    from tqdm import tqdm

    return tqdm(total=len(plan.episodes), initial=done, unit="ep", dynamic_ncols=True, file=sys.stderr,
                smoothing=0.1, desc=f"{plan.cfg.split}")


def _summary(plan: DatasetPlan, staging: stg.Staging, files: list) -> dict:
    rows, skipped = 0, []
    for ep in plan.episodes:
        rec = staging.record(ep.index)
        rows += len(rec["rows"])
        if rec["skipped"] is not None:
            skipped.append({"scene": ep.scene, "seed": ep.seed, "reason": rec["skipped"]})
    return {"episodes": len(plan.episodes), "rows": rows, "skipped": skipped, "files": files}


def build(plan: DatasetPlan) -> BuildResult:
    """Renders (or resumes) the split of `plan` into its folder; returns what was done. Another run may
    write another split into the same folder at the same time (not the same split: RuntimeError)."""
    out = out_dir(plan.cfg.out)  # a file, or a folder that cannot be written: one ConfigError line
    with stg.split_lock(out, str(plan.cfg.split)):
        return _build(plan, out)


def _build(plan: DatasetPlan, out: Path) -> BuildResult:
    from sim2d3d.sweep.config import default_workers

    t0 = time.perf_counter()
    entry = stg.begin(out, plan.identity())
    if entry.get("complete"):
        return BuildResult(len(plan.episodes), len(plan.episodes), 0, entry["rows"], entry["skipped"], entry["files"],
                           time.perf_counter() - t0, 0)
    staging = stg.Staging(out, str(plan.cfg.split))
    writer = make_writer(plan, staging)
    done = writer.written() | staging.staged()
    todo = [ep for ep in plan.episodes if ep.index not in done]
    workers = min(int(plan.cfg.workers) or default_workers(len(todo)), max(len(todo), 1))
    bar = _progress(plan, len(plan.episodes) - len(todo))
    stager = _Stager(plan, staging, writer, bar)
    try:
        writer.flush(stager.staged, stager.staged)  # shards an interrupted run had staged but not written
        if todo:
            _render(plan, todo, stager, workers)
    except KeyboardInterrupt:
        n = len(stager.staged | writer.written())
        return BuildResult(len(plan.episodes), len(done), n - len(done), 0, [], [], time.perf_counter() - t0, workers,
                           interrupted=True)
    finally:
        if bar is not None:
            bar.close()
    files = writer.finish()
    summary = _summary(plan, staging, files) | ({"columns": writer.columns()} if writer.columns() else {})
    stg.finish(out, str(plan.cfg.split), summary)
    staging.clear()
    return BuildResult(len(plan.episodes), len(done), len(todo), summary["rows"], summary["skipped"], files,
                       time.perf_counter() - t0, workers)
