"""Benchmark: SimReward throughput (completions/s) on a GRPO-like batch, and where the time goes.

    python3 scripts/bench_sim_reward.py [scenes=all] [seed=0] [generations=8] [workers=2] [noise_px=3] [calls=3]
                                        [reuse_scenes=true] [any RunConfig key=value, passed as the reward's overrides]

The batch: per scene one prompt (its seed) and `generations` oracle-length answers (the ground truth
in the preset's format with seeded pixel noise, so each text differs and each runs its episode).
`calls` batches go through one SimReward, each with the next prompt seed (seed, seed + 1, ...), so
every call runs all its episodes as a GRPO step would. Reported: the worker start-up; per call its
completions/s, CPU per episode and its `mj_step` part (the physics floor, which no speed-up may
change) with their ratio (stable across machine load, unlike the wall figures); for the first call
(the workers' first episodes: first renders, imports) the share spent waiting on the simulator and
the per-episode stage means from the records; the median of the later calls (the steady state of a
training run); and the last batch again (cache hits). The issue's target is >= 10 completions/s with
2 workers. The machine may be shared: the load average is printed beside the figures. Prints
figures; asserts nothing.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import numpy as np

import sim2d3d  # noqa: F401  (selects the GL backend before mujoco is imported)
from sim2d3d.config import load_config
from sim2d3d.parsing.coords import canonical_to_pixels, pixels_to_canonical
from sim2d3d.pipeline import prepare
from sim2d3d.prompts import get_preset
from sim2d3d.rewards import SimReward
from sim2d3d.sweep.store import iter_records


def answers(scene: str, seed: int, n: int, noise_px: float, preset: str = "default", overrides=()) -> list[str]:
    """`n` oracle-length answers for the episode: the ground truth with seeded pixel noise, seen as the
    reward's episodes see it (the same RunConfig `overrides`: camera, image size, ...)."""
    prep = prepare(load_config([*overrides, f"scene={scene}", f"seed={seed}", "policy=oracle", f"policy.preset={preset}"]))
    prep.renderer.close()
    gt, p = prep.ground_truth, get_preset(preset)
    rng = np.random.default_rng([seed, n])
    out = []
    for _ in range(n):
        box, trace = (pixels_to_canonical(canonical_to_pixels(np.asarray(a, float).reshape(-1, 2), gt.image_size)
                                          + rng.normal(0.0, noise_px, (len(np.asarray(a).reshape(-1, 2)), 2)),
                                          gt.image_size) for a in (gt.box, gt.trace))
        out.append(p.render(box.ravel(), trace, gt.image_size, think="Reach the object, then follow the path.")[0])
    return out


def stage_means(log_dir: str, skip: int = 0) -> dict:
    """Means over the episodes the log got after its first `skip` records (cache hits left out)."""
    recs = [r for i, r in enumerate(iter_records(os.path.join(log_dir, "episodes.jsonl")))
            if i >= skip and not r.run.get("cached")]
    ran = [r for r in recs if r.timings_s]
    keys = sorted({k for r in ran for k in r.timings_s})
    means = {k: float(np.mean([r.timings_s.get(k, 0.0) for r in ran])) for k in keys}
    means["worker_s"] = float(np.mean([r.run.get("worker_s", 0.0) for r in ran])) if ran else 0.0
    means["cpu_s"] = float(np.mean([r.run.get("cpu_s", 0.0) for r in ran])) if ran else 0.0
    means["success"] = float(np.mean([bool(r.success) for r in ran])) if ran else 0.0
    return means


def batch(scenes: list[str], seed: int, gens: int, noise: float, overrides=()) -> tuple[list[str], dict]:
    """A GRPO-like batch: per scene one prompt (`seed`) and `gens` different oracle-length answers."""
    comps, cols = [], {"scene": [], "seed": []}
    for s in scenes:
        texts = answers(s, seed, gens, noise, overrides=overrides)
        comps += texts
        cols["scene"] += [s] * len(texts)
        cols["seed"] += [seed] * len(texts)
    return comps, cols


def _log_len(log_dir: str) -> int:
    path = os.path.join(log_dir, "episodes.jsonl")
    return sum(1 for _ in open(path)) if os.path.exists(path) else 0


def report(label: str, n: int, wall: float, means: dict, workers: int, rewards) -> float:
    """Prints one call's figures; returns its completions/s."""
    rate = n / wall
    share = means.get("physics", 0.0) / max(means["worker_s"], 1e-9)  # of the worker's wall time
    phys = share * means["cpu_s"]  # its CPU seconds, as the load slows every part alike
    print(f"{label}: {wall:.2f} s -> {rate:.2f} completions/s; CPU per episode {1000 * means['cpu_s']:.0f} ms "
          f"(about {workers / max(means['cpu_s'], 1e-9):.1f}/s on {workers} free cores), of it mj_step "
          f"{1000 * phys:.0f} ms ({100 * share:.0f} %, the floor: {workers / max(phys, 1e-9):.1f}/s); "
          f"episode / mj_step {means['cpu_s'] / max(phys, 1e-9):.2f}; mean reward {np.mean(rewards):.3f}, "
          f"success {means['success']:.2f}; load average {os.getloadavg()[0]:.2f}")
    return rate


def parse(argv: list[str]) -> tuple:
    """(scenes, seed, generations, workers, noise_px, calls, reuse_scenes, RunConfig overrides) of a command
    line, checked (the overrides as a run checks them); nothing runs."""
    from sim2d3d.config import ConfigError, load_config
    from sim2d3d.config.selection import parse_scenes

    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"arguments are key=value, got {bad[0]!r}")
    args = dict(a.split("=", 1) for a in argv)
    scenes = parse_scenes(args.pop("scenes", "all"))
    try:
        seed, gens = int(args.pop("seed", 0)), int(args.pop("generations", 8))
        workers, noise = int(args.pop("workers", 2)), float(args.pop("noise_px", 3.0))
        calls = max(1, int(args.pop("calls", 3)))
    except ValueError as e:
        raise ConfigError(f"seed=, generations=, workers=, calls= take integers, noise_px= a number ({e})") from None
    reuse = args.pop("reuse_scenes", "true").lower() in ("1", "true", "yes")
    overrides = [f"{k}={v}" for k, v in args.items()]
    load_config(overrides)
    return scenes, seed, gens, workers, noise, calls, reuse, overrides


def main(argv: list[str]) -> None:
    scenes, seed, gens, workers, noise, calls, reuse, overrides = parse(argv)
    batches = [batch(scenes, seed + k, gens, noise, overrides) for k in range(calls)]
    n = len(batches[0][0])
    print(f"{calls} calls of {n} completions ({len(scenes)} scenes x {gens} generations, a new prompt seed per call, "
          f"{np.mean([len(c) for c in batches[0][0]]):.0f} chars on average), workers={workers}, reuse_scenes={reuse}, "
          f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs; target >= 10 completions/s")
    rates = []
    with tempfile.TemporaryDirectory(prefix="bench-sim-reward-") as log_dir:
        t0 = time.perf_counter()
        reward = SimReward(workers=workers, overrides=tuple(overrides), log_dir=log_dir, reuse_scenes=reuse)
        print(f"start-up: {time.perf_counter() - t0:.2f} s ({workers} workers, GL contexts made)")
        with reward:
            for k, (comps, cols) in enumerate(batches):
                before, w0 = _log_len(log_dir), reward.stats.sim_wait_s
                t1 = time.perf_counter()
                rewards = reward(completions=comps, preset="default", **cols)
                wall = time.perf_counter() - t1
                means = stage_means(log_dir, before)
                rates.append(report(f"call {k + 1}" + (" (workers' first episodes)" if k == 0 else ""),
                                    n, wall, means, workers, rewards))
                if k == 0:
                    wait = reward.stats.sim_wait_s - w0
                    print(f"  waiting on the simulator: {wait:.2f} s of {wall:.2f} s ({100 * wait / wall:.1f} %); "
                          f"worker utilisation {100 * means['worker_s'] * n / (wall * workers):.0f} %")
                    print("  per episode [ms]: " + ", ".join(f"{k2} {1000 * v:.0f}" for k2, v in means.items()
                                                            if k2 != "success"))
            t1 = time.perf_counter()
            reward(completions=batches[-1][0], preset="default", **batches[-1][1])
            cached = time.perf_counter() - t1
    later = rates[1:] or rates
    print(f"completions/s: first call {rates[0]:.2f}, later calls median {float(np.median(later)):.2f} "
          f"(min {min(later):.2f}, max {max(later):.2f}); target >= 10/s")
    print(f"last batch again (cache hits): {cached * 1000:.1f} ms -> {n / cached:.0f} completions/s, "
          f"{reward.stats.episodes_run} episodes run in all")


if __name__ == "__main__":
    main(sys.argv[1:])
