"""What the turn and slide families share: a part's upright grip knob (the part's last collider, a
cylinder the turn skill's fingers close round from above) and the clutter that must not move.

`knob_of` reads the knob in a compiled model; `scatter_around` puts the clutter on the table, `clutter_of`
reads its free joints at the start, and `Clutter.moved_m` how far the farthest has gone since (the robot
is fixed: every free body is clutter).
"""

from __future__ import annotations

from typing import Any, NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.tasks.library_objects import scatter_clutter


def knob_part(obj: str, joint_type: str, axis: int):
    """The one part of library object `obj` on a `joint_type` joint along world `axis` (0 x, 2 z) of its
    frame whose last collider is a cylinder (its grip knob); ValueError naming what is missing."""
    d = catalog.load(obj)
    found = [p for p in d.parts if p.joint.type == joint_type and abs(abs(p.joint.axis[axis]) - 1.0) < 1e-6]
    if len(found) != 1 or found[0].collision[-1].type != "cylinder":
        where = {"hinge": "a vertical hinge", "slide": "a horizontal slide"}[joint_type]
        raise ValueError(f"{obj!r} has no single part on {where} ending in a cylinder knob")
    return found[0]


class GripKnob(NamedTuple):
    """A part's knob in a compiled model: its collider, its drawn geoms (those on its axis), where its
    axis is (x, y) and its top [m] (world) when read, and its body's joint qpos address and value then."""

    collider: int
    drawn: tuple
    axis_xy: np.ndarray
    top_z: float
    qpos_adr: int
    q: float


def knob_of(model: mujoco.MjModel, data: mujoco.MjData, body: str, joint: str) -> GripKnob:
    """The `GripKnob` of part `body` (its last collider) on `joint`, as it is in `data`."""
    mujoco.mj_kinematics(model, data)
    b = model.body(body).id
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == b]
    knob = [g for g in geoms if model.geom_contype[g]][-1]
    axis = data.geom_xpos[knob, :2].copy()
    drawn = tuple(g for g in geoms if not model.geom_contype[g]
                  and np.hypot(*(data.geom_xpos[g, :2] - axis)) < model.geom_size[knob, 0])
    adr = int(model.joint(joint).qposadr[0])
    return GripKnob(knob, drawn, axis, float(data.geom_xpos[knob, 2] + model.geom_size[knob, 1]), adr,
                    float(data.qpos[adr]))


class KnobDraft(NamedTuple):
    """What a turn or slide step's `roles` drew for its `made` (`families.step`): the object's words, its
    built part (the lever, the lid), the categories its instruction names, and (slide) the part's
    opening at the start [m] and the rail's unit direction (x, y) (world, the lid's opening way)."""

    words: str
    part: Any
    categories: tuple
    start_q: float = 0.0
    rail_xy: Any = None


class Clutter(NamedTuple):
    """The free bodies' qpos addresses and their start (x, y) [m]."""

    qpos_adr: np.ndarray
    start_xy: np.ndarray

    def moved_m(self, data: mujoco.MjData) -> float:
        """The largest distance [m] any of them is from where it started (0 without clutter)."""
        if not len(self.qpos_adr):
            return 0.0
        now = np.array([data.qpos[a:a + 2] for a in self.qpos_adr], float)
        return float(np.max(np.hypot(*(now - self.start_xy).T)))


def clutter_of(model: mujoco.MjModel, data: mujoco.MjData, placed: Sequence | None = None) -> Clutter:
    """The free bodies' places now: those of `placed` (the distractors, `Placed`: a sequence's other
    steps' objects are no clutter), or, without it, every free body's (the robot is fixed to the table)."""
    names = None if placed is None else {p.name for p in placed}
    adr = [int(model.jnt_qposadr[j]) for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
           and (names is None or model.body(int(model.jnt_bodyid[j])).name in names)]
    return Clutter(np.array(adr, int), np.array([data.qpos[a:a + 2] for a in adr], float).reshape(-1, 2))


def scatter_around(spec, draw, config, keep: list, categories: list, camera: str) -> tuple:
    """The scene's clutter: `config.n_distractors` of its `distractor_objects` outside the keepouts, then
    the perturbation's extra ones (none of the named `categories`)."""
    distractors = scatter_clutter(spec, draw.rng, config.distractor_objects, config.n_distractors, keep)
    return distractors + extra_distractors(spec, keep, Named.of(categories=categories), distractors, camera=camera)
