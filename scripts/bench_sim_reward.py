"""Benchmark: SimReward throughput (completions/s) on a GRPO-like batch, and where the time goes.

    python3 scripts/bench_sim_reward.py [scenes=all] [seed=0] [generations=8] [workers=2] [noise_px=3]
                                        [reuse_scenes=true] [any RunConfig key=value, passed as the reward's overrides]

The batch: per scene one prompt (its seed) and `generations` oracle-length answers (the ground truth
in the preset's format with seeded pixel noise, so each text differs and each runs its episode).
Reported: the worker start-up, the first call (every completion an episode: completions/s, the share
of the call spent waiting on the simulator, worker utilisation), the per-episode stage means from
the records (build, render, ik, physics, ...), and a second call on the same batch (cache hits).
The issue's target is >= 10 completions/s with 2 workers. The machine may be shared: the load
average is printed beside the figures, and the CPU seconds per episode (what the workers used,
whatever the load) give the rate on `workers` free cores; the physics alone (`mj_step`, which no
speed-up may change) bounds it. Prints figures; asserts nothing.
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
from sim2d3d.tasks.registry import scene_names


def answers(scene: str, seed: int, n: int, noise_px: float, preset: str = "default") -> list[str]:
    """`n` oracle-length answers for the episode: the ground truth with seeded pixel noise."""
    prep = prepare(load_config([f"scene={scene}", f"seed={seed}", "policy=oracle", f"policy.preset={preset}"]))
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


def stage_means(log_dir: str) -> dict:
    recs = [r for r in iter_records(os.path.join(log_dir, "episodes.jsonl")) if not r.run.get("cached")]
    ran = [r for r in recs if r.timings_s]
    keys = sorted({k for r in ran for k in r.timings_s})
    means = {k: float(np.mean([r.timings_s.get(k, 0.0) for r in ran])) for k in keys}
    means["worker_s"] = float(np.mean([r.run.get("worker_s", 0.0) for r in ran])) if ran else 0.0
    means["cpu_s"] = float(np.mean([r.run.get("cpu_s", 0.0) for r in ran])) if ran else 0.0
    means["success"] = float(np.mean([bool(r.success) for r in ran])) if ran else 0.0
    return means


def main(argv: list[str]) -> None:
    args = dict(a.split("=", 1) for a in argv)
    scenes = list(scene_names()) if args.pop("scenes", "all") == "all" else args["scenes"].split(",")
    seed, gens = int(args.pop("seed", 0)), int(args.pop("generations", 8))
    workers, noise = int(args.pop("workers", 2)), float(args.pop("noise_px", 3.0))
    reuse = args.pop("reuse_scenes", "true").lower() in ("1", "true", "yes")
    overrides = [f"{k}={v}" for k, v in args.items()]
    comps, cols = [], {"scene": [], "seed": []}
    for s in scenes:
        texts = answers(s, seed, gens, noise)
        comps += texts
        cols["scene"] += [s] * len(texts)
        cols["seed"] += [seed] * len(texts)
    n = len(comps)
    print(f"{n} completions ({len(scenes)} scenes x {gens} generations, {np.mean([len(c) for c in comps]):.0f} chars "
          f"on average), workers={workers}, reuse_scenes={reuse}, load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory(prefix="bench-sim-reward-") as log_dir:
        t0 = time.perf_counter()
        reward = SimReward(workers=workers, overrides=tuple(overrides), log_dir=log_dir, reuse_scenes=reuse)
        print(f"start-up: {time.perf_counter() - t0:.2f} s ({workers} workers, GL contexts made)")
        with reward:
            t0 = time.perf_counter()
            rewards = reward(completions=comps, preset="default", **cols)
            wall = time.perf_counter() - t0
            st = reward.stats
            means = stage_means(log_dir)
            t1 = time.perf_counter()
            reward(completions=comps, preset="default", **cols)
            cached = time.perf_counter() - t1
    print(f"first call: {wall:.2f} s -> {n / wall:.2f} completions/s (target >= 10/s); mean reward "
          f"{np.mean(rewards):.3f}, success {means['success']:.2f}")
    print(f"waiting on the simulator: {st.sim_wait_s:.2f} s of {wall:.2f} s ({100 * st.sim_wait_s / wall:.1f} %); "
          f"worker utilisation {100 * means['worker_s'] * n / (wall * workers):.0f} %")
    print(f"CPU per episode {1000 * means['cpu_s']:.0f} ms -> on {workers} free cores about "
          f"{workers / max(means['cpu_s'], 1e-9):.1f} completions/s (the wall figures are this shared machine's)")
    print("per episode [ms]: " + ", ".join(f"{k} {1000 * v:.0f}" for k, v in means.items() if k not in ("success",)))
    share = means.get("physics", 0.0) / max(means["worker_s"], 1e-9)  # of the worker's wall time
    phys = share * means["cpu_s"]  # its CPU seconds, as the load slows every part alike
    print(f"floor: mj_step is {100 * share:.0f} % of an episode, about {1000 * phys:.0f} ms CPU -> at most "
          f"{workers / max(phys, 1e-9):.1f} completions/s on {workers} free cores with nothing else")
    print(f"second call (cache hits): {cached * 1000:.1f} ms -> {n / cached:.0f} completions/s, "
          f"{reward.stats.episodes_run} episodes run in all")


if __name__ == "__main__":
    main(sys.argv[1:])
