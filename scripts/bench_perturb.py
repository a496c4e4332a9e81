"""Benchmark: what a perturbation costs — an oracle episode's wall time at each axis's level vs level 0.

    python3 scripts/bench_perturb.py [scenes=all] [seeds=0:3] [level=3] [axes=all] [repeats=3] [any RunConfig key=value]

Per scene and seed the same episode runs at level 0 and with one axis at `level` (every implemented
axis, or `axes=[camera,light]`), `repeats` times each in this process after a warm-up (imports, GL
context). The runs are interleaved (level 0, then each axis, then level 0 again, ...) so that a load
that comes and goes on a shared machine falls on every arm alike; the best time of each is kept (the
load average is printed). The ratio per axis is the sum over episodes of the perturbed best times over
the sum of the level-0 ones (issue 24's target: <= 1.1), with a 95 % bootstrap interval over the
episodes (`boot` resamples, seeded). Prints figures; asserts nothing.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import sim2d3d  # noqa: F401  (selects the GL backend before mujoco is imported)
from sim2d3d.config import load_config
from sim2d3d.config.selection import parse_scenes, parse_seeds
from sim2d3d.pipeline import run_episode

KEYS = ("scenes", "seeds", "level", "axes", "repeats")


def parse(argv: list[str]):
    """(scenes, seeds, level, axes, repeats, RunConfig overrides) of a command line, checked; nothing runs."""
    from sim2d3d.config import ConfigError
    from sim2d3d.perturb.levels import MAX_LEVEL
    from sim2d3d.perturb.registry import implemented

    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"arguments are key=value, got {bad[0]!r}")
    args = dict(a.split("=", 1) for a in argv)
    mine = {k: args.pop(k) for k in KEYS if k in args}
    scenes = parse_scenes(mine.get("scenes", "all"))
    seeds = parse_seeds(mine.get("seeds", "0:3"))
    level, repeats = mine.get("level", "3"), mine.get("repeats", "3")
    if not (level.isdigit() and 1 <= int(level) <= MAX_LEVEL):
        raise ConfigError(f"level: expected an integer in 1..{MAX_LEVEL}, got {level!r}")
    if not (repeats.isdigit() and int(repeats) >= 1):
        raise ConfigError(f"repeats: expected an integer >= 1, got {repeats!r}")
    raw = mine.get("axes", "all").strip("[]")
    axes = implemented() if raw == "all" else tuple(a.strip() for a in raw.split(",") if a.strip())
    unknown = [a for a in axes if a not in implemented()]
    if unknown or not axes:
        raise ConfigError(f"axes: {unknown[0] if unknown else raw!r} is not one of {', '.join(implemented())} (or all)")
    overrides = [f"{k}={v}" for k, v in args.items()] + ["quiet=true", "policy=oracle"]
    load_config(overrides + [f"scene={scenes[0]}"])  # a bad key: one line now
    return scenes, seeds, int(level), axes, int(repeats), overrides


def episode_s(overrides: list[str]) -> float:
    """The wall time [s] of one run of the episode (pictures off, as a sweep runs it)."""
    cfg = load_config(overrides)
    t0 = time.perf_counter()
    run_episode(cfg, pictures=False)
    return time.perf_counter() - t0


def best_times(episodes: list[list[str]], axes: tuple[str, ...], level: int, repeats: int) -> dict[str, np.ndarray]:
    """Per arm ("level0" and each axis) the best of `repeats` wall times [s] of each episode, the arms'
    runs of an episode interleaved (level 0, axis 1, ..., level 0, axis 1, ...)."""
    arms = {"level0": []} | {a: [f"perturb.{a}={level}"] for a in axes}
    best = {arm: np.full(len(episodes), np.inf) for arm in arms}
    for i, e in enumerate(episodes):
        for _ in range(repeats):
            for arm, extra in arms.items():
                best[arm][i] = min(best[arm][i], episode_s(e + extra))
    return best


def ratio_interval(hit: np.ndarray, base: np.ndarray, boot: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    """sum(hit) / sum(base) and its 95 % bootstrap interval, episodes resampled with replacement."""
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(base), size=(boot, len(base)))
    r = hit[idx].sum(axis=1) / base[idx].sum(axis=1)
    lo, hi = np.quantile(r, [0.025, 0.975])
    return float(hit.sum() / base.sum()), float(lo), float(hi)


def main(argv: list[str]) -> None:
    scenes, seeds, level, axes, repeats, overrides = parse(argv)
    run_episode(load_config(overrides + [f"scene={scenes[0]}", f"seed={seeds[0]}"]), pictures=False)  # warm-up
    episodes = [overrides + [f"scene={s}", f"seed={k}"] for s in scenes for k in seeds]
    load0 = os.getloadavg()[0]
    best = best_times(episodes, axes, level, repeats)
    base = best["level0"]
    print(f"{len(episodes)} episodes ({len(scenes)} scenes x {len(seeds)} seeds), best of {repeats} interleaved, "
          f"level {level}; load average {load0:.2f} before, {os.getloadavg()[0]:.2f} after")
    print(f"{'axis':12s} {'level 0 [s]':>12s} {'perturbed [s]':>14s} {'ratio':>6s} {'95% interval':>16s}")
    for axis in axes:
        ratio, lo, hi = ratio_interval(best[axis], base)
        print(f"{axis:12s} {base.sum():12.2f} {best[axis].sum():14.2f} {ratio:6.3f} [{lo:6.3f}, {hi:6.3f}]  "
              f"{'met' if ratio <= 1.1 else 'NOT met'} (<= 1.1)")


if __name__ == "__main__":
    main(sys.argv[1:])
