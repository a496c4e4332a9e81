"""A spill on the table that looks like one: a coffee, tea or juice stain with a ragged, soft edge.

The stain is still a grid of thin visual cells (`stain.CELL_PREFIX`) that `stain.StainTracker`
erases under the wiper, so "fraction wiped" is measured as before; only the shape and the colours
are a real spill's: a main blob whose border is bent by several harmonics and a few satellite
drops, every cell tinted from smooth noise, coffee and tea drying to a darker ring at the rim
(the coffee-ring effect), and the rim's cells drawn as fainter squares of seeded size and angle, so
the edge is soft and irregular instead of stair-stepped.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.tasks.stain import CELL_PREFIX

SPILLS: dict[str, tuple[tuple[float, float, float], bool]] = {
    "coffee": ((0.24, 0.13, 0.06), True),
    "tea": ((0.45, 0.27, 0.10), True),
    "orange juice": ((0.90, 0.50, 0.08), False),
    "grape juice": ((0.30, 0.06, 0.16), False),
}
"""What spilled: its colour (rgb, where it is thickest) and whether it dries to a dark ring."""

MATERIAL = "spill"
RIM_BAND = 0.22  # the outer share of the blob's radius drawn as the soft rim


@dataclass(frozen=True)
class SpillShape:
    """A spill centred at (x, y) [m] inside the rectangle of half sizes `semi_axes` [m]: the main blob
    (an ellipse of `main_share` of them with a border bent by `harmonics`) and `drops` satellite
    drops, all sampled on a `cell_size` grid. `seed` draws the border and drops."""

    center_xy: tuple[float, float]
    semi_axes: tuple[float, float]
    seed: int
    cell_size: float = 0.011  # about as many cells as the old stain had (each a geom: render passes pay per geom)
    main_share: float = 0.82
    wobble: float = 0.22  # relative radius change of the border
    harmonics: int = 6
    drops: int = 3

    def __post_init__(self):
        if not (0.002 <= self.cell_size <= 0.05 and min(self.semi_axes) > 2 * self.cell_size):
            raise ValueError(f"SpillShape: cell_size in [0.002, 0.05] m and semi_axes > 2 cells, got "
                             f"{self.cell_size}, {self.semi_axes}")
        if not (0 < self.main_share <= 1 and 0 <= self.wobble < 0.5 and self.harmonics >= 1 and self.drops >= 0):
            raise ValueError("SpillShape: main_share in (0, 1], wobble in [0, 0.5), harmonics >= 1, drops >= 0")

    def _grid(self) -> tuple[np.ndarray, np.ndarray]:
        ax, ay = self.semi_axes
        xs = np.arange(-ax, ax + 1e-9, self.cell_size)
        ys = np.arange(-ay, ay + 1e-9, self.cell_size)
        gx, gy = np.meshgrid(xs - xs.mean(), ys - ys.mean(), indexing="ij")
        return gx.ravel(), gy.ravel()

    def depth(self) -> tuple[np.ndarray, np.ndarray]:
        """Every grid point's (x, y) offsets [m] from the centre (2, M) and its depth into the spill:
        1 at a blob's centre, 0 on its border, < 0 outside (the deepest over the blob and drops)."""
        rng = np.random.default_rng(self.seed)
        gx, gy = self._grid()
        ax, ay = (self.main_share * a for a in self.semi_axes)
        ang = np.arctan2(gy / ay, gx / ax)
        k = np.arange(2, 2 + self.harmonics)
        amp = rng.uniform(0.4, 1.0, self.harmonics) / k  # lower harmonics bend it most
        phase = rng.uniform(0, 2 * np.pi, self.harmonics)
        bend = (amp[:, None] * np.sin(k[:, None] * ang[None] + phase[:, None])).sum(0)
        border = 1.0 + self.wobble * bend / amp.sum()
        depth = 1.0 - np.hypot(gx / ax, gy / ay) / border
        for _ in range(self.drops):  # satellite drops near the rim, inside the rectangle
            a = rng.uniform(0, 2 * np.pi)
            r = rng.uniform(0.35, 0.5) * min(self.semi_axes)
            far = rng.uniform(0.95, 1.05)
            c = np.clip(far * np.array([ax * np.cos(a), ay * np.sin(a)]),
                        -np.asarray(self.semi_axes) + r, np.asarray(self.semi_axes) - r)
            depth = np.maximum(depth, 1.0 - np.hypot(gx - c[0], gy - c[1]) / r)
        return np.stack([gx, gy]), depth

    def cells(self) -> tuple[np.ndarray, np.ndarray]:
        """(N, 2) centres [m] of the cells inside the spill and their depth (N,) in [0, 1]; a rim
        cell (depth < `RIM_BAND`) is moved by up to 0.15 of a cell, so the rim is no grid."""
        xy, depth = self.depth()
        inside = depth >= 0.0
        xy, depth = xy[:, inside].T, depth[inside]
        jitter = np.random.default_rng(self.seed + 1).uniform(-0.15, 0.15, xy.shape) * self.cell_size
        xy = xy + np.where((depth < RIM_BAND)[:, None], jitter, 0.0)
        return xy + np.asarray(self.center_xy), depth

    def cell_centers(self) -> np.ndarray:
        """(N, 2) centres [m] of the cells inside the spill (what the tracker counts)."""
        return self.cells()[0]


@dataclass(frozen=True)
class SpillLook:
    """How the spill is drawn: what spilled (`SPILLS`) and the seed of its mottling and rim discs."""

    kind: str
    seed: int

    def __post_init__(self):
        if self.kind not in SPILLS:
            raise ValueError(f"spill kind must be one of {', '.join(SPILLS)}, got {self.kind!r}")

    def cell_rgba(self, xy: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """(N, 4) colours of cells at `xy` (N, 2) [m] with `depth` (N,): mottled by smooth noise,
        a coffee ring darkest just inside the rim, the rim fading out."""
        rgb, ring = SPILLS[self.kind]
        rng = np.random.default_rng(self.seed)
        waves = rng.normal(size=(4, 2)) * 40.0  # smooth mottling: a few plane waves [rad/m]
        phase = rng.uniform(0, 2 * np.pi, 4)
        mottle = np.sin(xy @ waves.T + phase).mean(1)
        tone = 1.0 + 0.14 * mottle
        if ring:  # thin at the centre, pigment piled up at the rim
            tone *= 1.18 - 0.45 * np.exp(-((depth - 0.08) / 0.09) ** 2)
        else:
            tone *= 1.0 + 0.2 * (1.0 - np.clip(depth / RIM_BAND, 0.0, 1.0))
        rim = depth < RIM_BAND  # the inside is opaque (squares that tile), the rim fades out
        alpha = np.where(rim, (0.6 if ring else 0.45) + 0.4 * depth / RIM_BAND, 1.0)
        out = np.clip(np.asarray(rgb)[None] * tone[:, None], 0.0, 1.0)
        return np.column_stack([out, alpha])


def add_spill(spec: mujoco.MjSpec, shape: SpillShape, look: SpillLook, z_top: float, prefix: str = CELL_PREFIX) -> int:
    """Adds the spill's cells to the world body of `spec` (visual only, group 1): squares that tile the
    inside, and on the rim (`RIM_BAND`) squares of seeded size turned by a seeded angle, a little
    higher and at two heights, so neighbours never z-fight. Boxes, not discs: a cylinder is drawn
    with dozens of triangles in every render pass, which cost ~20 % of the prompt render on llvmpipe.
    `prefix` names the cells (a second spill's own, for its own `StainTracker`). Returns how many cells."""
    xy, depth = shape.cells()
    rgba = look.cell_rgba(xy, depth)
    rng = np.random.default_rng(look.seed + 1)
    grow, turn = rng.uniform(0.8, 1.25, len(xy)), rng.uniform(0.0, np.pi / 2, len(xy))
    half = shape.cell_size / 2
    material = MATERIAL if prefix == CELL_PREFIX else f"{prefix}{MATERIAL}"
    spec.add_material(name=material, specular=0.25, shininess=0.4, reflectance=0.0)
    rim = depth < RIM_BAND
    for i, ((x, y), c) in enumerate(zip(xy, rgba)):
        z = z_top + 0.0003 + (0.0002 * (1 + i % 2) if rim[i] else 0.0)
        h, a = (half * grow[i], turn[i]) if rim[i] else (half, 0.0)
        spec.worldbody.add_geom(name=f"{prefix}{i}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[h, h, 0.0002],
                                pos=[float(x), float(y), z], quat=[float(np.cos(a / 2)), 0.0, 0.0, float(np.sin(a / 2))],
                                rgba=[float(v) for v in c], material=material, contype=0, conaffinity=0, group=1)
    return len(xy)
