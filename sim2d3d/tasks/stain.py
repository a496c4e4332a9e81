"""A wipeable stain: a grid of thin visual cells that vanish where a wiper passes in contact.

The cells are geoms (visual only), so a re-render shows the progress; wiping is decided from the
wiper's pose and its contact with the table, not from rendering.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.tasks.contacts import contact_geoms

CELL_PREFIX = "stain_cell_"


@dataclass(frozen=True)
class StainShape:
    """An irregular blob: ellipse with semi-axes [m] and a wobbly border, on the table at (x, y)."""

    center_xy: tuple[float, float]
    semi_axes: tuple[float, float]
    cell_size: float = 0.012
    wobble: float = 0.15  # relative radius perturbation of the border
    phases: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def cell_centers(self) -> np.ndarray:
        """(N, 2) centres [m] of the grid cells that fall inside the blob."""
        ax, ay = self.semi_axes
        xs = np.arange(-ax, ax + 1e-9, self.cell_size)
        ys = np.arange(-ay, ay + 1e-9, self.cell_size)
        gx, gy = np.meshgrid(xs - xs.mean(), ys - ys.mean(), indexing="ij")
        ang = np.arctan2(gy / ay, gx / ax)
        p = self.phases
        radius = 1.0 + self.wobble * (
            0.5 * np.sin(2 * ang + p[0]) + 0.3 * np.sin(3 * ang + p[1]) + 0.2 * np.sin(5 * ang + p[2])
        )
        inside = (gx / ax) ** 2 + (gy / ay) ** 2 <= (radius * (1 - self.wobble)) ** 2 + 1e-12
        pts = np.stack([gx[inside], gy[inside]], axis=1)
        return pts + np.asarray(self.center_xy)


def add_stain(spec: mujoco.MjSpec, shape: StainShape, rgba, z_top: float) -> int:
    """Adds the stain cells to the world body of `spec`; returns how many."""
    half = shape.cell_size / 2
    for i, (x, y) in enumerate(shape.cell_centers()):
        spec.worldbody.add_geom(
            name=f"{CELL_PREFIX}{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half, half, 0.0004],
            pos=[x, y, z_top + 0.0004],
            rgba=list(rgba),
            contype=0,
            conaffinity=0,
            group=1,
        )
    return len(shape.cell_centers())


class StainTracker:
    """Erases the cells (geoms named `prefix`...) under a box-shaped wiper while it touches the table."""

    def __init__(self, model: mujoco.MjModel, wiper_geom: int, table_geom: int, margin: float = 0.003,
                 prefix: str = CELL_PREFIX):
        ids = [i for i in range(model.ngeom) if (model.geom(i).name or "").startswith(prefix)]
        if not ids:
            raise ValueError(f"model has no stain cells named {prefix}...")
        self.cell_ids = np.asarray(ids)
        self.cell_xy = model.geom_pos[self.cell_ids, :2].copy()  # cells hang off the world body
        self.wiped = np.zeros(len(ids), dtype=bool)
        self._n_wiped = 0  # cells wiped: np.count_nonzero(self.wiped)
        self.wiper_geom = wiper_geom
        self.table_geom = table_geom
        self.half_xy = model.geom_size[wiper_geom, :2] + margin
        self._rgba = model.geom_rgba  # view into the model: a re-render shows the wiping

    def in_contact(self, data: mujoco.MjData) -> bool:
        """True when the wiper geom touches the table geom."""
        pair = {self.wiper_geom, self.table_geom}
        return any({g1, g2} == pair for g1, g2 in contact_geoms(data))

    def update(self, data: mujoco.MjData) -> None:
        """Marks and hides the cells under the wiper footprint when it is in contact."""
        if not self.in_contact(data):
            return
        R = data.geom_xmat[self.wiper_geom].reshape(3, 3)
        local = (self.cell_xy - data.geom_xpos[self.wiper_geom, :2]) @ R[:2, :2]
        under = np.logical_and.reduce(np.abs(local) <= self.half_xy, axis=1) & ~self.wiped
        if under.any():
            self.wiped |= under
            self._n_wiped += int(np.count_nonzero(under))
            self._rgba[self.cell_ids[under], 3] = 0.0

    @property
    def fraction(self) -> float:
        """Fraction of the stain wiped, in [0, 1] (= `wiped.mean()`, kept as a count: it is read every step)."""
        return self._n_wiped / self.wiped.size
