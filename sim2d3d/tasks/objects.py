"""Object builders and contact checks shared by tasks (MuJoCo has no hollow solids: bowls are walls)."""

from __future__ import annotations

import mujoco
import numpy as np

from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Placed
from sim2d3d.tasks.contacts import contact_geoms
from sim2d3d.tasks.distractors import Keepout

G = mujoco.mjtGeom


def add_bowl(spec, name: str, xy, rgba, radius: float = 0.055, height: float = 0.04, n: int = 14) -> float:
    """A static bowl: floor disc and `n` outward-tilted wall boxes; returns the floor radius [m]."""
    body = spec.worldbody.add_body(name=name, pos=[*xy, TABLE_TOP_Z])
    r_floor = radius * 0.75
    body.add_geom(name=f"{name}_floor", type=G.mjGEOM_CYLINDER, size=[r_floor, 0.004, 0], pos=[0, 0, 0.004],
                  rgba=list(rgba), group=0)
    tilt, t = 0.35, 0.005
    wall_len = height / np.cos(tilt)
    for k in range(n):
        a = 2 * np.pi * k / n
        rc = r_floor + 0.5 * wall_len * np.sin(tilt) + t
        qa = np.array([np.cos(a / 2), 0, 0, np.sin(a / 2)])
        qt = np.array([np.cos(tilt / 2), 0, -np.sin(tilt / 2), 0])  # tilt outwards
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, qa, qt)
        body.add_geom(name=f"{name}_wall{k}", type=G.mjGEOM_BOX, quat=q.tolist(),
                      size=[t, (rc + 0.01) * np.tan(np.pi / n) + 0.002, wall_len / 2],
                      pos=[rc * np.cos(a), rc * np.sin(a), height / 2 + 0.004], rgba=list(rgba), group=0)
    return r_floor


def add_block(spec, name: str, xy, yaw: float, half, rgba, mass: float) -> None:
    """A free box of half sizes `half` [m] resting on the table at (x, y) with yaw [rad]."""
    body = spec.worldbody.add_body(name=name, pos=[*xy, TABLE_TOP_Z + half[2]],
                                   quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    body.add_freejoint(name=f"{name}_free")
    body.add_geom(name=name, type=G.mjGEOM_BOX, size=list(half), rgba=list(rgba), mass=mass,
                  friction=[1.0, 0.01, 0.001], condim=4, group=0)


def draw_block_half(draw: Draw, half_xy: tuple[float, float], half_z: tuple[float, float]) -> np.ndarray:
    """A block's half extents (x, y, z) [m]: x and y from `half_xy`, z from `half_z` (uniform ranges)."""
    return np.array([draw.uniform(half_xy), draw.uniform(half_xy), draw.uniform(half_z)])


def add_decoy_blocks(spec, draw: Draw, colors, keep: list[Keepout], half_xy, half_z, mass: float,
                     area=((0.33, 0.66), (-0.3, 0.3))) -> tuple[Placed, ...]:
    """Blocks like the named ones in other `colors`, `decoy_block<k>`, each clear of `keep` (which
    they join); one that finds no room in 200 draws in `area` (x, y ranges [m]) is left out."""
    decoys = []
    for k, col in enumerate(colors):
        for _ in range(200):
            xy = np.array([draw.uniform(area[0]), draw.uniform(area[1])])
            if all(np.hypot(*(xy - [o.x, o.y])) > o.radius + 0.035 for o in keep):
                break
        else:
            continue
        half = draw_block_half(draw, half_xy, half_z)
        add_block(spec, f"decoy_block{k}", xy, draw.uniform((-0.8, 0.8)), half, palette.rgba(col), mass)
        keep.append(Keepout(*xy, 0.04))
        decoys.append(Placed(f"decoy_block{k}", "box", col, tuple(xy.round(4).tolist())))
    return tuple(decoys)


def body_xy_yaw(episode, body: str | int) -> tuple[np.ndarray, float]:
    """A body's current position on the table (xy [m]) and its yaw about the world z axis [rad]."""
    bid = episode.model.body(body).id
    R = episode.data.xmat[bid].reshape(3, 3)
    return episode.data.xpos[bid, :2].copy(), float(np.arctan2(R[1, 0], R[0, 0]))


def support_z(episode, body: str | int, centre_above_support_m: float) -> float:
    """The height [m] of what a body rests on now: its centre's z less `centre_above_support_m` (the
    centre's height above its support when upright), never below the table."""
    z = float(episode.data.xpos[episode.model.body(body).id, 2])
    return max(TABLE_TOP_Z, z - float(centre_above_support_m))


def touches_robot(model, data, body_id: int, robot_root_body: str) -> bool:
    """Whether any geom of `body_id` touches a geom of the robot's kinematic tree."""
    root = model.body(robot_root_body).rootid[0]
    for g1, g2 in contact_geoms(data):
        b1, b2 = model.geom_bodyid[g1], model.geom_bodyid[g2]
        if body_id in (b1, b2) and model.body_rootid[b2 if b1 == body_id else b1] == root:
            return True
    return False
