"""The turn family: turn the lever of a library object on a vertical hinge (e.g. `mixer_tap`: a chrome
single-lever tap) to a stated side of the picture, past a stated angle. A task of it is data
(scenes/<task>/task.yaml): the fields of `TurnConfig`.

Roles: the `lever` (the object's hinge part; its grip knob, the part's last collider, the affordance)
and the object (furniture); the library clutter is what must not move. Per seed the task draws the
object's place on the table and the lever's rest direction (pointing at the camera, within
`lever_yaw_deg`), so "left" and "right" are the two ways the knob can go in the picture; the lever
starts at its hinge's 0. Success: the lever turned at least `turn_deg` from where it started, the way
that moves the knob to the stated side of the picture (`view_axis`), and no clutter moved more than
`others_max_m`. The expert is the turn skill's plan (`skills.turn`) along the knob's arc from the
lever's angle now to `expert_turn_deg` past its start (a later round plans from where it is: the
default `replan_state`). Subgoals: reached (the knob), knob_grasped, turned_half, turned.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.camera.views import camera_view
from sim2d3d.families.grip_knob import (Clutter, GripKnob, KnobDraft, KnobPartTask, clutter_of, knob_of, knob_part,
                                        knob_subgoals)
from sim2d3d.families.relations import view_axis
from sim2d3d.families.step import HAND_HALF_WIDTH_M, Made, Roles
from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named
from sim2d3d.skills.turn import TurnParams, turn_plan
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import check_objects, footprint_radius

SIDES = ("left", "right")
"""The sides of the picture a lever is turned to."""


def lever_part(obj: str):
    """The lever of library object `obj`: its one part on a vertical hinge ending in a knob."""
    return knob_part(obj, "hinge", 2)


@dataclass(frozen=True)
class TurnConfig(TaskConfig):
    """A turn task: the library object, the side, its place (uniform ranges [m]), the lever's rest
    direction off the line to the camera [deg], the band (turned past [deg]) and the expert's turn
    [deg], and how far clutter may move [m]."""

    instruction: str = "Turn the {part} of the {object} to the {side}"
    tap: str = "mixer_tap"
    side: str = "left"  # of SIDES
    tap_x: tuple[float, float] = (0.44, 0.54)
    tap_y: tuple[float, float] = (-0.12, 0.12)
    lever_yaw_deg: tuple[float, float] = (-15.0, 15.0)  # the lever at rest, off the line to the camera
    turn_deg: float = 45.0  # success: turned at least this far to the side
    expert_turn_deg: float = 70.0  # the expert turns it this far
    others_max_m: float = 0.03  # no clutter moves more than this
    arc_step_deg: float = 5.0  # the expert's arc, sampled
    path_clearance_m: float = 0.06  # clutter keeps this far from the line robot base -> tap
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "banana", "lemon", "orange", "carrot", "sponge",
                                           "mug_red", "mug_white", "cup_green", "can_soda")
    horizon_s: float = 20.0

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        if self.tap not in catalog.names():
            raise ValueError(f"tap: {self.tap!r} is not a library object")
        lo, hi = lever_part(self.tap).joint.range
        if self.side not in SIDES:
            raise ValueError(f"side must be one of {SIDES}, got {self.side!r}")
        if not 0 < self.turn_deg <= self.expert_turn_deg < min(-lo, hi):
            raise ValueError(f"need 0 < turn_deg <= expert_turn_deg < {min(-lo, hi)} (the lever's range) [deg]")
        if not -45.0 <= self.lever_yaw_deg[0] <= self.lever_yaw_deg[1] <= 45.0:
            raise ValueError("lever_yaw_deg must be a range [a, b] within [-45, 45] [deg]")
        try:
            self.instruction.format(part="lever", object="chrome tap", side="left")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{part}}, {{object}} and {{side}}, got {e}") from None
        if "{side}" not in self.instruction:
            raise ValueError(f"instruction must name the side with {{side}}, got {self.instruction!r}")


class Knob(NamedTuple):
    """The lever's knob (`GripKnob`), the hinge point (x, y), the knob's distance from it [m] and the
    lever's direction at hinge 0 [rad] (world)."""

    grip: GripKnob
    hinge_xy: np.ndarray
    radius_m: float
    zero_rad: float

    def arc(self, z: float, q0: float, q1: float, step_rad: float) -> np.ndarray:
        """The knob's axis points (N, 3) at height z from hinge angle q0 to q1 [rad]."""
        n = max(2, int(np.ceil(abs(q1 - q0) / step_rad)) + 1)
        a = self.zero_rad + np.linspace(q0, q1, n)
        return np.column_stack([self.hinge_xy[0] + self.radius_m * np.cos(a),
                                self.hinge_xy[1] + self.radius_m * np.sin(a), np.full(n, z)])


def lever_knob(model: mujoco.MjModel, data: mujoco.MjData, body: str, joint: str) -> Knob:
    """The `Knob` of the lever part `body` on hinge `joint`, as it is in `data`."""
    grip = knob_of(model, data, body, joint)
    hinge = data.xpos[model.body(body).id, :2].copy()
    v = grip.axis_xy - hinge
    return Knob(grip, hinge, float(np.hypot(*v)), float(np.arctan2(v[1], v[0])) - grip.q)


@dataclass(frozen=True, kw_only=True)
class TurnState(TaskState):
    """The object's words, the lever's joint qpos address and angle at the start [rad], the sign of the
    hinge angle that takes the knob to the stated side, the knob (`Knob`) and the clutter (`Clutter`)."""

    words: str
    qpos_adr: int
    start_q: float
    sign: float
    knob: Knob
    clutter: Clutter


class TurnTask(KnobPartTask, skill="turn", config=TurnConfig, state=TurnState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "turn"
    body_name, object_field, end_field, part_name = "tap", "tap", "side", "lever"
    find_part = staticmethod(lever_part)

    def language_end(self, sentence: str) -> str:
        """The sentence's words after the object ("to the left"), else "to the <side>"."""
        return sentence[sentence.index("{object}") + len("{object}"):].strip() or f"to the {self.config.side}"

    role_bodies = ("tap",)
    """The bodies its roles add (`families.step`): the object, its lever inside it."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The object's place, the lever's rest direction and the object's words drawn, the object added to
        `spec` (`families.step`); its footprint: the knob's circle round the hinge, the hand at it."""
        c = self.config
        xy = np.array([draw.uniform(c.tap_x), draw.uniform(c.tap_y)])
        cam = np.subtract(camera_view(self.view_name).pos[:2], xy)
        lever_rad = float(np.arctan2(cam[1], cam[0])) + np.radians(draw.uniform(c.lever_yaw_deg))
        lib = catalog.load(c.tap)
        words = f"{draw.choice(lib.adjectives)} {draw.choice(lib.nouns)}"
        part = lever_part(c.tap)
        knob_local = np.asarray(part.collision[-1].pos[:2], float)  # the knob at hinge 0, in the object's frame
        tap = catalog.build(spec, c.tap, name="tap", pos=(*xy, TABLE_TOP_Z),
                            yaw=lever_rad - float(np.arctan2(knob_local[1], knob_local[0])))
        built = next(p for p in tap.parts if p.name == part.name)
        reach = max(footprint_radius(c.tap), float(np.hypot(*knob_local)))
        keep = (Keepout(*xy, reach + 0.07), *segment_keepouts((0.0, 0.0), xy, c.path_clearance_m))
        categories = [lib.category, part.category, "knob"]
        return Roles((Keepout(*xy, reach + HAND_HALF_WIDTH_M),), (Keepout(*xy, footprint_radius(c.tap)),), keep,
                     Named.of(categories=categories), (), tuple(c.distractor_objects),
                     KnobDraft(words, built, tuple(categories)))

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The lever's knob, the sign that turns it to the stated side, the clutter (`distractors`: what
        must not move), the instruction and the knob as the affordance (`families.step`)."""
        c = self.config
        words, built = roles.draft.words, roles.draft.part
        knob = lever_knob(model, data, built.body, built.joint)
        tangent = np.array([-np.sin(knob.zero_rad), np.cos(knob.zero_rad)])  # the knob's way at +angle
        right = float(np.sign(tangent @ view_axis(self.view_name, "right_of")))
        sign = right if c.side == "right" else -right
        state = TurnState(words=words, qpos_adr=knob.grip.qpos_adr, start_q=knob.grip.q, sign=sign, knob=knob,
                          clutter=clutter_of(model, data, distractors), distractors=distractors)
        return Made(state, self.say(words), knob.grip.drawn, {"object": words, "side": c.side})

    def turned_rad(self, episode: Episode) -> float:
        """How far the lever has turned towards the stated side [rad] (negative: the other way)."""
        s = episode.state
        return s.sign * (float(episode.data.qpos[s.qpos_adr]) - s.start_q)

    def progress(self, episode: Episode) -> float:
        return self.turned_rad(episode) / np.radians(self.config.turn_deg)

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        p = TurnParams.resolve(self.skill_params(episode))
        now = float(episode.data.qpos[s.qpos_adr])
        step = np.radians(c.arc_step_deg)
        goal = s.start_q + s.sign * np.radians(c.expert_turn_deg)
        if s.sign * (goal - now) < step:
            goal = now + s.sign * step
        path = s.knob.arc(s.knob.grip.top_z - p.grasp_below_top_m, now, goal, step)
        tangents = np.gradient(path, axis=0)
        tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
        return Expert(plan=turn_plan(path, tangents, p, retreat_world=episode.robot.retreat_position), trace_world=path)

    subgoals = knob_subgoals("turned_half", "turned")

    def grip_knob(self, episode: Episode) -> GripKnob:
        """The lever's knob as the state holds it."""
        return episode.state.knob.grip

    def progress_details(self, episode: Episode) -> dict:
        """The outcome's details before the clutter's: how far the lever went and its band."""
        return {"turned_deg": round(float(np.degrees(self.turned_rad(episode))), 2),
                "turn_deg": self.config.turn_deg, "side": self.config.side}
