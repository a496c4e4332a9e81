"""Resumable stages: each writes its outputs, then `stages/<name>.json` (its done-marker, with its
result and wall time); a rerun skips every stage that has its marker.

A stage interrupted midway has no marker and runs again on the rerun, from where its own tools
left off: the dataset and the sweeps resume their finished episodes, SFT and GRPO their last
checkpoint.
"""

from __future__ import annotations

import json
import os
import resource
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, NamedTuple

from sim2d3d.sweep.pool import keep_pools


class Stage(NamedTuple):
    name: str
    run: Callable  # (ctx) -> dict: the stage's result, JSON-serialisable


class StageOutcome(NamedTuple):
    name: str
    skipped: bool  # done by an earlier run
    wall_s: float  # this run's (0 when skipped); the marker keeps the first run's
    cpu_s: float  # CPU time of this process and its finished children (the simulation workers) in the stage
    result: dict


def marker(out: Path, name: str) -> Path:
    return Path(out) / "stages" / f"{name}.json"


def write_json(path: Path, value) -> None:
    """`value` as indented JSON at `path`, written whole (a temporary name, then renamed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(value, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def done(out: Path, name: str) -> dict | None:
    """The marker of a finished stage, or None."""
    path = marker(out, name)
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


def cpu_time() -> float:
    """User + system CPU seconds of this process and its waited-for children (a busy machine's wall
    time overstates what a stage costs; this does not)."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


@contextmanager
def torch_threads(n: int):
    """torch's intra-op threads set to `n` (0: every core this process may use) inside the block, the
    previous count restored after it."""
    from sim2d3d.policies.hf import import_torch

    torch = import_torch()[0]
    before = torch.get_num_threads()
    torch.set_num_threads(int(n) or len(os.sched_getaffinity(0)))
    try:
        yield
    finally:
        torch.set_num_threads(before)


def run_stages(ctx, stages: list[Stage], stop_after: str = "", log: Callable = print) -> list[StageOutcome]:
    """Runs `stages` in order, skipping the done ones; stops after `stop_after` (a stage name) when given."""
    outcomes = []
    for stage in stages:
        before = done(ctx.out, stage.name)
        if before is not None:
            log(f"[{stage.name}] done earlier ({before['wall_s']:.1f} s then): skipped")
            outcomes.append(StageOutcome(stage.name, True, 0.0, 0.0, before["result"]))
        else:
            log(f"[{stage.name}] running")
            t0, c0 = time.perf_counter(), cpu_time()
            with keep_pools():  # the stage's sets and sweeps share warm workers, closed (and counted) at its end
                result = stage.run(ctx)
            wall_s, cpu_s = time.perf_counter() - t0, cpu_time() - c0
            write_json(marker(ctx.out, stage.name), {"stage": stage.name, "wall_s": round(wall_s, 2),
                                                     "cpu_s": round(cpu_s, 2), "result": result})
            log(f"[{stage.name}] done in {wall_s:.1f} s ({cpu_s:.1f} CPU s)")
            outcomes.append(StageOutcome(stage.name, False, wall_s, cpu_s, result))
        if stage.name == stop_after:
            log(f"stopped after {stop_after} (stop_after=); rerun without it to go on")
            break
    return outcomes
