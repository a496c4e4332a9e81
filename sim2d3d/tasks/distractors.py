"""Distractor objects: seeded clutter that keeps clear of the task's objects and paths.

So success rates mean something: a model has to find the named object among others, and cannot
memorise a layout.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Placed

SHAPES = ("box", "cylinder", "sphere")


class Keepout(NamedTuple):
    """A disc on the table [m] that distractors must not overlap."""

    x: float
    y: float
    radius: float


def segment_keepouts(a, b, radius: float, step: float = 0.05) -> list[Keepout]:
    """Discs covering the segment a-b (e.g. the path an object is dragged or carried along)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
    return [Keepout(*(a + (b - a) * t), radius) for t in np.linspace(0, 1, n + 1)]


def add_distractors(
    spec: mujoco.MjSpec,
    rng: np.random.Generator,
    keepouts: Sequence[Keepout],
    *,
    n: int = 2,
    exclude_colors: Sequence[str] = (),
    x_range: tuple[float, float] = (0.3, 0.72),
    y_range: tuple[float, float] = (-0.35, 0.35),
    max_height: float = 0.06,
    tries: int = 200,
) -> tuple[Placed, ...]:
    """Adds up to `n` small free objects on the table; returns what was placed."""
    colors = tuple(c for c in palette.COLORS if c not in set(exclude_colors))
    placed: list[Placed] = []
    blocked = list(keepouts)
    for k in range(n):
        shape = SHAPES[int(rng.integers(len(SHAPES)))]
        half = float(rng.uniform(0.018, 0.03))
        height = float(rng.uniform(0.025, max_height)) / 2
        color = palette.pick(rng, colors)[0]
        for _ in range(tries):
            x, y = float(rng.uniform(*x_range)), float(rng.uniform(*y_range))
            r = half * 1.5
            if all(np.hypot(x - o.x, y - o.y) > o.radius + r for o in blocked):
                break
        else:
            continue  # no room: fewer distractors rather than an overlap
        name = f"distractor{k}"
        z = TABLE_TOP_Z + (half if shape == "sphere" else height)
        body = spec.worldbody.add_body(name=name, pos=[x, y, z], quat=[np.cos(y), 0, 0, np.sin(y)])
        body.add_freejoint(name=f"{name}_free")
        size = {"box": [half, half * 0.8, height], "cylinder": [half, height, 0], "sphere": [half, 0, 0]}[shape]
        gtype = {"box": mujoco.mjtGeom.mjGEOM_BOX, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
                 "sphere": mujoco.mjtGeom.mjGEOM_SPHERE}[shape]
        body.add_geom(name=name, type=gtype, size=size, rgba=palette.rgba(color), mass=0.1, group=0,
                      friction=[0.8, 0.01, 0.001], condim=4 if shape == "sphere" else 3)
        blocked.append(Keepout(x, y, r))
        placed.append(Placed(name, shape, color, (round(x, 4), round(y, 4))))
    return tuple(placed)
