"""The slide family: slide the lid of a library box along its rail open, or shut (e.g. `slide_box`: a
wooden box whose lid slides on a slide joint, lifted by a peg knob). A task of it is data
(scenes/<task>/task.yaml): the fields of `SlideConfig`.

Roles: the `lid` (the box's slide part; its peg knob, the part's last collider, the affordance) and the
box (furniture); the library clutter is what must not move. Per seed the task draws the box's place and
its rail's direction (across the picture, within `rail_yaw_deg` of the image's horizontal, opening to
the left or the right). `open`: the lid starts shut and must end out at least `open_fraction` of its
travel. `shut`: it starts open by a band drawn per seed (`start_fraction` of the travel) and must end
within `closed_m` of shut. Both: no clutter moved more than `others_max_m`. The expert is the slide
skill's plan (`skills.slide`: the knob grasped from above, carried along the rail) from the lid's
opening now (a later round plans from where it is: the default `replan_state`) to `expert_fraction`
of the travel (open) or `push_past_m` past shut (its stop holds it). Subgoals: reached (the knob),
knob_grasped, slid_half (half the way to the band), slid.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.families.grip_knob import (Clutter, GripKnob, KnobDraft, KnobPartTask, clutter_of, knob_of, knob_part,
                                        knob_subgoals)
from sim2d3d.families.relations import rot, view_axis
from sim2d3d.families.step import HAND_HALF_WIDTH_M, Made, Roles
from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named
from sim2d3d.skills.turn import TurnParams, turn_plan
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import check_objects, footprint

GOALS = ("open", "shut")
"""Where the lid is slid to."""


def lid_part(obj: str):
    """The lid of library object `obj`: its one part on a horizontal slide ending in a knob."""
    return knob_part(obj, "slide", 0)


def _range(cfg, name: str, lo: float, hi: float) -> None:
    a, b = getattr(cfg, name)
    if not lo <= a <= b <= hi:
        raise ValueError(f"{name} must be a range [a, b] with {lo} <= a <= b <= {hi}, got {(a, b)}")


@dataclass(frozen=True)
class SlideConfig(TaskConfig):
    """A slide task: the library box, the goal, its place (uniform ranges [m]), the rail's direction off
    the picture's horizontal [deg], the bands (fractions of the lid's travel, [m]) and the expert's goal."""

    instruction: str = "Slide the {part} of the {object} {to}"
    box: str = "slide_box"
    to: str = "open"  # of GOALS
    box_x: tuple[float, float] = (0.46, 0.54)
    box_y: tuple[float, float] = (-0.1, 0.1)
    rail_yaw_deg: tuple[float, float] = (-20.0, 20.0)  # the rail off the picture's horizontal
    open_fraction: float = 0.6  # open: the lid out at least this much of its travel
    expert_fraction: float = 0.9  # the open expert slides it this far
    start_fraction: tuple[float, float] = (0.6, 0.9)  # shut: the lid starts open within this band
    closed_m: float = 0.015  # shut: the lid ends within this of shut
    push_past_m: float = 0.01  # the shut expert pushes this far past shut (the stop holds the lid)
    others_max_m: float = 0.03  # no clutter moves more than this
    path_clearance_m: float = 0.06  # clutter keeps this far from the line robot base -> box
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "banana", "lemon", "orange", "carrot", "sponge",
                                           "mug_red", "mug_white", "cup_green", "can_soda")
    horizon_s: float = 20.0

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        if self.box not in catalog.names():
            raise ValueError(f"box: {self.box!r} is not a library object")
        travel = self.travel_m
        if self.to not in GOALS:
            raise ValueError(f"to must be one of {GOALS}, got {self.to!r}")
        if not 0 < self.open_fraction <= self.expert_fraction <= 1.0:
            raise ValueError("need 0 < open_fraction <= expert_fraction <= 1 (of the lid's travel)")
        if not 0 < self.closed_m < travel:
            raise ValueError(f"closed_m must be in (0, {travel}) (the lid's travel) [m], got {self.closed_m}")
        _range(self, "start_fraction", self.closed_m / travel, 1.0)
        _range(self, "rail_yaw_deg", -45.0, 45.0)
        try:
            self.instruction.format(part="lid", object="wooden box", to="open")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{part}}, {{object}} and {{to}}, got {e}") from None

    @property
    def travel_m(self) -> float:
        """The lid's travel: its slide's range [m]."""
        lo, hi = lid_part(self.box).joint.range
        return float(hi - lo)


@dataclass(frozen=True, kw_only=True)
class SlideState(TaskState):
    """The box's words, the rail's unit direction (x, y) (world, the lid's opening way), the lid's joint
    qpos address and opening at the start [m], its knob then (`GripKnob`) and the clutter (`Clutter`)."""

    words: str
    rail_xy: np.ndarray
    qpos_adr: int
    start_q: float
    knob: GripKnob
    clutter: Clutter


class SlideTask(KnobPartTask, skill="slide", config=SlideConfig, state=SlideState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "slide"
    body_name, object_field, end_field, part_name = "box", "box", "to", "lid"
    find_part = staticmethod(lid_part)

    role_bodies = ("box",)
    """The bodies its roles add (`families.step`): the box, its lid inside it."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The box's place, its rail's direction, its words and (shut) the lid's opening drawn, the box added
        to `spec` (`families.step`); its footprint: the box and the lid's travel, the hand at its knob."""
        c = self.config
        xy = np.array([draw.uniform(c.box_x), draw.uniform(c.box_y)])
        way = draw.choice((1.0, -1.0))  # the lid opens towards the picture's right or its left
        rail = rot(np.radians(draw.uniform(c.rail_yaw_deg))) @ (way * view_axis(self.view_name, "right_of"))
        lib = catalog.load(c.box)
        words = f"{draw.choice(lib.adjectives)} {draw.choice(lib.nouns)}"
        q0 = draw.uniform(c.start_fraction) * c.travel_m if c.to == "shut" else 0.0
        part = lid_part(c.box)
        box = catalog.build(spec, c.box, name="box", pos=(*xy, TABLE_TOP_Z), yaw=float(np.arctan2(rail[1], rail[0])))
        built = next(p for p in box.parts if p.name == part.name)
        fx, fy, _ = footprint(c.box)
        centre, radius = xy + rail * c.travel_m / 2, float(np.hypot(fx + c.travel_m, fy)) / 2
        keep = (Keepout(*centre, radius + 0.04), *segment_keepouts((0.0, 0.0), xy, c.path_clearance_m))
        categories = (lib.category, part.category, "knob")
        return Roles((Keepout(*centre, radius + HAND_HALF_WIDTH_M / 2),), (Keepout(*xy, float(np.hypot(fx, fy)) / 2),),
                     keep, Named.of(categories=list(categories)), (), tuple(c.distractor_objects),
                     KnobDraft(words, built, categories, q0, rail))

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The lid set to its opening at the start, its knob, the clutter (`distractors`: what must not
        move), the instruction and the knob as the affordance (`families.step`)."""
        c, d = self.config, roles.draft
        qadr = int(model.joint(d.part.joint).qposadr[0])
        data.qpos[qadr] = d.start_q
        mujoco.mj_forward(model, data)
        knob = knob_of(model, data, d.part.body, d.part.joint)
        state = SlideState(words=d.words, rail_xy=d.rail_xy, qpos_adr=qadr, start_q=knob.q, knob=knob,
                           clutter=clutter_of(model, data, distractors), distractors=distractors)
        said = {"object": d.words, **({"to": c.to} if "{to}" in c.instruction else {})}
        return Made(state, self.say(d.words), knob.drawn, said)

    def opening(self, episode: Episode) -> float:
        """The lid's opening now [m] (0: shut)."""
        return float(episode.data.qpos[episode.state.qpos_adr])

    def progress(self, episode: Episode) -> float:
        """How far the lid has gone towards its band (1: in it)."""
        c, start, now = self.config, episode.state.start_q, self.opening(episode)
        if c.to == "open":
            return now / (c.open_fraction * c.travel_m)
        return (start - now) / max(start - c.closed_m, 1e-9)

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        p = TurnParams.resolve(self.skill_params(episode))
        now = self.opening(episode)
        goal = c.expert_fraction * c.travel_m if c.to == "open" else -c.push_past_m
        start = s.knob.axis_xy + (now - s.start_q) * s.rail_xy  # the knob where the lid is now
        z = s.knob.top_z - p.grasp_below_top_m
        path = np.array([[*start, z], [*(start + (goal - now) * s.rail_xy), z]])
        d = np.sign(goal - now) * np.array([*s.rail_xy, 0.0])
        return Expert(plan=turn_plan(path, np.vstack([d, d]), p, retreat_world=episode.robot.retreat_position),
                      trace_world=path)

    subgoals = knob_subgoals("slid_half", "slid")

    def grip_knob(self, episode: Episode) -> GripKnob:
        """The lid's knob as the state holds it."""
        return episode.state.knob

    def progress_details(self, episode: Episode) -> dict:
        """The outcome's details before the clutter's: how far the lid went and its band."""
        return {"opening_m": round(self.opening(episode), 4), "to": self.config.to,
                "start_m": round(episode.state.start_q, 4)}
