"""The pick_place family: put an item `in` / `on` / `next_to` / `left_of` / `right_of` / `in_front_of` /
`behind` a reference, every object from the library. A task of it is data (scenes/<task>/task.yaml):
its items, references, relations, instruction template and ranges, the fields of `PickPlaceConfig`.

Roles: the `item` (the thing moved, picked at the library's grasp) and the `reference`. Per seed the
task draws an item, a reference and a relation from its choices, lays them out so that the item does
not start in the relation and its goal spot lies on the table, and scatters library clutter. The
relation's test is `sim2d3d.families.relations` (bands documented there and in docs/tasks.md); success
also needs the item released, resting (speed under `rest_speed_mps`) where the relation puts it (on
the table beside the reference: it touches the table; on the support or inside the container: it
touches the reference and not the table) and upright (but inside a container, or a round fruit). The expert is `pick_place_plan` to the relation's goal spot; the oracle follows
from it as for every scene. Subgoals: reached, grasped, lifted, transported (near the goal), placed
(the relation holds, at rest), released.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as _pp
from sim2d3d.families import relations as rel
from sim2d3d.families.items import item_and_reference, role_clutter, unlike
from sim2d3d.families.items import words as _words
from sim2d3d.families.step import Made, Roles, own_episode
from sim2d3d.families.supports import check_reference, region_of
from sim2d3d.library import catalog
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects,
                                           drawn_geom_ids, foot_box, reach_radius)
from sim2d3d.tasks.objects import body_xy_yaw, support_z, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.contacts import contact_geoms
from sim2d3d.tasks.subgoals import body_geoms, pick_place_subgoals

TABLE_AREA = ((0.34, 0.68), (-0.3, 0.3))
"""Where an item's goal spot may lie (x, y ranges [m]): on the table, in the arm's reach and in view."""


@dataclass(frozen=True)
class PickPlaceConfig(TaskConfig):
    """A pick_place task: its choices (library names; "name:colour" re-glazes in a palette colour), the
    instruction template ({item}, {relation}, {reference}), ranges (uniform, [m] / [rad]) and bands."""

    instruction: str = "Put the {item} {relation} the {reference}"
    relations: tuple[str, ...] = ("next_to",)  # of relations.RELATIONS, one drawn per seed
    items: tuple[str, ...] = ("block_red",)
    references: tuple[str, ...] = ("bowl_blue",)
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "block_natural", "apple", "orange", "sponge")
    item_x: tuple[float, float] = (0.38, 0.55)
    item_abs_y: tuple[float, float] = (0.12, 0.27)  # side (sign of y) drawn at random
    grasp_yaw: tuple[float, float] = (-0.7, 0.7)  # the library grasp's closing axis vs world x
    reference_x: tuple[float, float] = (0.45, 0.6)
    reference_y: tuple[float, float] = (0.0, 0.15)  # on the side opposite the item
    gap_band_m: tuple[float, float] = (0.01, 0.10)  # next_to: edge gap
    side_angle_deg: float = 35.0  # left_of ... behind: direction within this of the view axis
    side_band_m: tuple[float, float] = (0.02, 0.20)  # ... and centre distance beyond the reference's disc
    expert_gap_m: float = 0.045  # the expert's edge gap (next_to and the side relations)
    min_start_clear_m: float = 0.12  # the item starts at least this far from its goal spot
    start_gap_m: float = 0.04  # ... and its footprint disc this far from the reference's (the fingers clear a rim)
    release_above_m: float = 0.02  # in: the item's bottom this far above the rim at release
    upright_deg: float = 30.0
    lying_objects: tuple[str, ...] = ("lemon", "carrot", "banana")  # rest on their side, long axis = body x
    rolling_objects: tuple[str, ...] = ("apple", "apple_green", "orange")  # round: rest at any tilt
    rest_speed_mps: float = 0.05  # resting: its centre slower than this
    grasp_height_frac: float = 0.5  # the skill's grasp height (of the item's height) for a model's answer

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects", "lying_objects", "rolling_objects")
        check_choices(self.items, "items")
        check_choices(self.references, "references")
        bad = [r for r in self.relations if r not in rel.RELATIONS]
        if bad or not self.relations:
            hint = " (on the command line YAML reads on as True: quote it, scene.relations=\"['on']\")" if any(
                str(r) == "True" for r in bad) else ""
            raise ValueError(f"relations must name some of {rel.RELATIONS}, got {self.relations}{hint}")
        for item in self.items:
            if catalog.load(bowl_choice(item)[0]).grasp is None:
                raise ValueError(f"items: {item!r} has no library grasp")
        for relation in self.relations:
            refs = [r for r in self.references if _fits(r, relation)]
            if not refs:
                raise ValueError(f"relations: no reference of {self.references} can be {relation!r} "
                                 "(in: a container, on: a low support)")
            for r in refs:
                if not any(self.item_fits(i, r, relation) for i in self.items):
                    raise ValueError(f"items: none of {self.items} fits {relation} {r!r} (its footprint wider "
                                     "than the region)")
        self.bands  # noqa: B018  (checks the bands)
        for name in ("min_start_clear_m", "start_gap_m"):
            if not 0.0 <= float(getattr(self, name)) <= 0.5:
                raise ValueError(f"{name} must be a distance in [0, 0.5] m, got {getattr(self, name)!r}")
        try:
            self.instruction.format(item="", relation="", reference="")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{item}}, {{relation}}, {{reference}}, got {e}") from None

    def item_fits(self, item: str, reference: str, relation: str) -> bool:
        """Whether `item` may be put `relation` `reference` (`_item_fits`)."""
        return _item_fits(item, reference, relation)

    @property
    def bands(self) -> rel.Bands:
        return rel.Bands(tuple(self.gap_band_m), float(self.side_angle_deg), tuple(self.side_band_m))


def _fits(reference: str, relation: str) -> bool:
    try:
        check_reference(bowl_choice(reference)[0], relation)
        return True
    except ValueError:
        return False


def _item_fits(item: str, reference: str, relation: str) -> bool:
    """`in` / `on`: the item's footprint disc within the reference's region (any item fits beside)."""
    if relation not in ("in", "on"):
        return True
    region = region_of(bowl_choice(reference)[0])
    r = float(np.hypot(*foot_box(bowl_choice(item)[0]).half))
    return r <= (region.radius if region.radius > 0 else float(np.min(region.half)) + 0.01)


@dataclass(frozen=True, kw_only=True)
class PickPlaceState(TaskState):
    """The drawn roles: the item (library object, colour, start xy [m] and yaw [rad]; its footprint
    rectangle's centre and half extents in its frame [m], height [m], library grasp angle [rad] and
    point (x, y) in its frame [m]; lying on its side), the reference (library object, colour, xy, yaw,
    disc radius [m], `in` / `on` region), the relation, its view axis (side relations; else zeros),
    the goal spot of the item's footprint centre [m] and the item's support height [m]."""

    item: str
    item_colour: str
    item_xy: np.ndarray
    item_yaw: float
    foot_centre: np.ndarray
    foot_half: np.ndarray
    height: float
    grasp_angle: float
    grasp_point: np.ndarray
    lying: bool
    reference: str
    reference_colour: str
    reference_xy: np.ndarray
    reference_yaw: float
    reference_radius: float
    region: rel.Region
    relation: str
    axis: np.ndarray
    goal_xy: np.ndarray
    support_z: float = TABLE_TOP_Z


class Now(NamedTuple):
    """The item and the reference as they are now: the item's footprint centre (x, y) [m], yaw [rad],
    tilt from upright [deg] and speed [m/s]; the reference's xy [m] and yaw [rad]."""

    foot_xy: np.ndarray
    yaw: float
    tilt_deg: float
    speed_mps: float
    ref_xy: np.ndarray
    ref_yaw: float


class PickPlaceTask(Task, skill="pick_place", config=PickPlaceConfig, state=PickPlaceState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "pick_place"

    def sentence_template(self, episode: Episode) -> str:
        """The instruction template with this episode's relation words (what perturb.language reads)."""
        return self.config.instruction.replace("{relation}", rel.WORDS[episode.state.relation])

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        return own_episode(self, draw, seed, robot_kind, robot_path, lambda spec, roles: role_clutter(
            spec, draw.rng, roles, self.config.n_distractors, self.view_name))

    role_bodies = ("item", "reference")
    """The bodies its roles add (`families.step`)."""
    renames_bodies = True
    """It reads them as `self.body(role)`: a later step of a sequence may have its own ("item2")."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The item, the reference and the relation drawn and laid out, both added to `spec` (`families.step`)."""
        c = self.config
        relation = draw.choice(c.relations)
        ref, ref_colour = bowl_choice(draw.choice([r for r in c.references if _fits(r, relation)]))
        item, item_colour = bowl_choice(draw.choice([i for i in c.items if c.item_fits(i, ref, relation)]))
        g = catalog.load(item).grasp
        grasp_angle = float(np.arctan2(g.axis[1], g.axis[0]))
        box = foot_box(item)
        axis = rel.view_axis(self.view_name, relation) if relation in rel.SIDE_RELATIONS else np.zeros(2)
        state = PickPlaceState(
            item=item, item_colour=item_colour, item_xy=np.zeros(2), item_yaw=0.0, foot_centre=box.centre,
            foot_half=box.half, height=box.height, grasp_angle=grasp_angle, grasp_point=np.asarray(g.point[:2], float),
            lying=item in c.lying_objects, reference=ref, reference_colour=ref_colour, reference_xy=np.zeros(2),
            reference_yaw=0.0, reference_radius=reach_radius(ref), region=region_of(ref), relation=relation,
            axis=axis, goal_xy=np.zeros(2), distractors=())
        state = self._layout(draw, state)
        add_object(spec, self.body("item"), item, state.item_xy, state.item_yaw, item_colour)
        add_object(spec, self.body("reference"), ref, state.reference_xy, state.reference_yaw, ref_colour)
        foot = rel.foot_at(state.foot_centre, state.item_xy, state.item_yaw)
        r = float(np.hypot(*box.half))
        keep = [Keepout(*foot, r + 0.05), Keepout(*state.reference_xy, state.reference_radius + 0.04),
                Keepout(*state.goal_xy, r + 0.05)]
        keep += segment_keepouts(foot, state.goal_xy, 0.08)
        sweep = (Keepout(*state.reference_xy, state.reference_radius), *segment_keepouts(foot, state.goal_xy, r))
        named, starts = item_and_reference(state, foot, r)
        others = unlike(unlike(c.distractor_objects, item, item_colour), ref, ref_colour)  # no second "apple"
        return Roles(sweep, starts, tuple(keep), named, (), tuple(others), state)

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The drawn state with its clutter, the instruction and the item as the affordance (`families.step`)."""
        s = dataclasses.replace(roles.draft, distractors=distractors)
        words = {"item": _words(s.item, s.item_colour), "relation": rel.WORDS[s.relation],
                 "reference": _words(s.reference, s.reference_colour)}
        return Made(s, self.config.instruction.format(**words), drawn_geom_ids(model, self.body("item")), words)

    def _layout(self, draw: Draw, s: PickPlaceState, tries: int = 200) -> PickPlaceState:
        """The item's and the reference's poses: the goal spot on the table (`TABLE_AREA`), at least
        `min_start_clear_m` from where the item starts, which is not already in the relation and whose
        footprint disc is `start_gap_m` clear of the reference's (a grasp beside a plate's rim meets the
        plate; the layout farthest from its goal when no draw of `tries` passes)."""
        c = self.config
        best, best_clear = None, -np.inf
        for _ in range(tries):
            side = draw.sign()
            item_xy = np.array([draw.uniform(c.item_x), side * draw.uniform(c.item_abs_y)])
            item_yaw = draw.uniform(c.grasp_yaw) - s.grasp_angle  # the closing axis within grasp_yaw of world x
            ref_xy = np.array([draw.uniform(c.reference_x), -side * draw.uniform(c.reference_y)])
            cand = dataclasses.replace(s, item_xy=item_xy, item_yaw=item_yaw, reference_xy=ref_xy,
                                       reference_yaw=draw.uniform((-np.pi, np.pi)))
            goal = self._goal_xy(cand)
            cand = dataclasses.replace(cand, goal_xy=goal)
            (x0, x1), (y0, y1) = TABLE_AREA
            on_table = x0 <= goal[0] <= x1 and y0 <= goal[1] <= y1
            foot = rel.foot_at(cand.foot_centre, item_xy, item_yaw)
            clear = float(np.hypot(*(foot - goal)))
            gap = float(np.hypot(*(foot - ref_xy))) - s.reference_radius - float(np.hypot(*s.foot_half))
            ok = on_table and gap >= c.start_gap_m and not rel.holds(cand, foot, item_yaw, ref_xy,
                                                                     cand.reference_yaw, c.bands)
            if ok and clear >= c.min_start_clear_m:
                return cand
            if ok and clear > best_clear:
                best, best_clear = cand, clear
        return best if best is not None else cand

    def _goal_xy(self, s: PickPlaceState, ref_xy=None, ref_yaw=None) -> np.ndarray:
        """Where the expert puts the item's footprint centre: the region's centre (in / on); beside the
        reference `expert_gap_m` from its disc, towards the item (next_to) or along the view axis."""
        ref_xy = s.reference_xy if ref_xy is None else np.asarray(ref_xy, float)
        ref_yaw = s.reference_yaw if ref_yaw is None else ref_yaw
        if s.relation in ("in", "on"):
            return ref_xy + rel.rot(ref_yaw) @ s.region.centre
        if s.relation == "next_to":
            d = rel.foot_at(s.foot_centre, s.item_xy, s.item_yaw) - ref_xy
            dirn = d / max(float(np.linalg.norm(d)), 1e-9)
        else:
            dirn = s.axis
        ext = float(np.abs(rel.rot(s.item_yaw).T @ dirn) @ s.foot_half)  # the item keeps its yaw while carried
        return ref_xy + dirn * (s.reference_radius + self.config.expert_gap_m + ext)

    def _release_height(self, s: PickPlaceState) -> float:
        """The item's bottom at release above the table [m]: over the rim (in), a little over the
        support's top (on), a little over the table (beside)."""
        if s.relation == "in":
            return s.region.top_m + self.config.release_above_m
        if s.relation == "on":
            return s.region.floor_m + 0.012
        return 0.012

    def skill_params(self, episode: Episode) -> dict:
        """The release height of this episode's relation and reference (a scene constant); the carry high
        enough for the item (held at most its height above its bottom) to clear the reference."""
        s = episode.state
        place = self._release_height(s) + s.support_z - TABLE_TOP_Z
        over_ref = s.region.top_m if s.relation in ("in", "on") else foot_box(s.reference).height
        carry = max(0.15, place + 0.12, over_ref + s.height + 0.03)  # the item's bottom clears the reference
        return {"mode": "place", "place_height_m": place, "carry_height_m": carry,
                "grasp_height_frac": self.config.grasp_height_frac}

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        R = rel.rot(s.item_yaw)
        geom = _pp.GraspGeometry(s.item_xy + R @ s.grasp_point, s.item_yaw + s.grasp_angle, s.height, s.support_z)
        at = float(catalog.load(s.item).grasp.point[2])  # the expert takes it at the library's grasp point
        p = _pp.PickPlaceParams.resolve({**self.skill_params(episode), "grasp_from_top_m": s.height - at})
        goal = self._goal_xy(s)
        release_xy = goal + R @ (s.grasp_point - s.foot_centre)
        plan, trace = _pp.pick_place_plan(geom, np.zeros((0, 2)), release_xy, p,
                                          retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    def replan_state(self, episode: Episode) -> PickPlaceState:
        """The item and the reference where they are now (the goal spot moves with the reference)."""
        xy, yaw = body_xy_yaw(episode, self.body("item"))
        ref_xy, ref_yaw = body_xy_yaw(episode, self.body("reference"))
        s = dataclasses.replace(episode.state, item_xy=xy, item_yaw=yaw, reference_xy=ref_xy, reference_yaw=ref_yaw,
                                support_z=support_z(episode, self.body("item"), 0.0))  # its origin: its bottom
        return dataclasses.replace(s, goal_xy=self._goal_xy(s))

    def own_objects(self, episode: Episode) -> tuple:
        """The item and its reference (library categories)."""
        m, s, item, ref = episode.model, episode.state, self.body("item"), self.body("reference")
        return (scene_object(item, catalog.load(s.item).category, "task_object", drawn_geoms(m, item)),
                scene_object(ref, catalog.load(s.reference).category, "reference", drawn_geoms(m, ref)))

    def _now(self, episode: Episode) -> Now:
        """The item and the reference read from the simulation now."""
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body(self.body("item")).id
        pos, R = d.xpos[bid], d.xmat[bid].reshape(3, 3)
        yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        if s.lying:  # long axis (body x) vs horizontal: a lemon may roll on its side
            tilt = float(np.degrees(np.arcsin(min(1.0, abs(R[2, 0])))))
        else:
            tilt = float(np.degrees(np.arccos(np.clip(R[2, 2], -1, 1))))
        speed = float(np.linalg.norm(d.cvel[bid, 3:]))
        ref_xy, ref_yaw = body_xy_yaw(episode, self.body("reference"))
        return Now(rel.foot_at(s.foot_centre, pos[:2], yaw), yaw, tilt, speed, ref_xy, ref_yaw)

    def _touches(self, episode: Episode) -> tuple[bool, bool]:
        """Whether the item touches the table, and the reference, now."""
        m = episode.model
        item, ref = set(body_geoms(episode, self.body("item"))), set(body_geoms(episode, self.body("reference")))
        table = m.geom("table_top").id
        on_table = on_ref = False
        for g1, g2 in contact_geoms(episode.data):
            other = g2 if g1 in item else g1 if g2 in item else None
            on_table |= other == table
            on_ref |= other in ref
        return on_table, on_ref

    def _placed(self, episode: Episode) -> tuple[bool, dict]:
        """The relation holds, the item rests where it puts it (and upright, but inside a container or
        for a round fruit): success but for the release; with the details."""
        c, s = self.config, episode.state
        now = self._now(episode)
        holds = rel.holds(s, now.foot_xy, now.yaw, now.ref_xy, now.ref_yaw, self.config.bands)
        on_table, on_ref = self._touches(episode)
        rests = (on_ref and not on_table) if s.relation in ("in", "on") else on_table
        upright = s.relation == "in" or s.item in c.rolling_objects or now.tilt_deg <= c.upright_deg
        still = now.speed_mps <= c.rest_speed_mps
        to_goal = float(np.hypot(*(now.foot_xy - self._goal_xy(s, now.ref_xy, now.ref_yaw))))
        return bool(holds and rests and upright and still), {
            "relation_holds": bool(holds), "rests": bool(rests), "tilt_deg": round(now.tilt_deg, 2),
            "speed_mps": round(now.speed_mps, 4), "to_goal_m": round(to_goal, 4)}

    subgoals = pick_place_subgoals(
        lambda task: task.body("item"), rest_z=lambda task, ep: ep.state.support_z,  # the item's origin is its bottom
        over_goal=lambda task, ep: task._near_goal(ep),
        placed=lambda task, ep: task._placed(ep)[0])

    def _near_goal(self, episode: Episode) -> bool:
        """Carried over the goal: the item's footprint centre within the reference's disc plus the band's
        outer edge of the goal spot (read with the reference where it is now)."""
        now = self._now(episode)
        foot, ref_xy, ref_yaw = now.foot_xy, now.ref_xy, now.ref_yaw
        s, b = episode.state, self.config.bands
        reach = {"in": s.region.radius or float(np.hypot(*s.region.half)), "on": s.region.radius or
                 float(np.hypot(*s.region.half)), "next_to": b.gap_band_m[1]}.get(s.relation, b.side_band_m[1] / 2)
        return float(np.hypot(*(foot - self._goal_xy(s, ref_xy, ref_yaw)))) <= reach

    def evaluate(self, episode: Episode) -> Outcome:
        s, m, d = episode.state, episode.model, episode.data
        placed, details = self._placed(episode)
        released = not touches_robot(m, d, m.body(self.body("item")).id, episode.robot.root_body)
        start = float(np.hypot(*(rel.foot_at(s.foot_centre, s.item_xy, s.item_yaw) - s.goal_xy)))
        measure = 1.0 if placed else float(np.clip(1.0 - details["to_goal_m"] / max(start, 1e-6), 0.0, 1.0))
        return Outcome(success=bool(placed and released), measure=measure,
                       details={**details, "relation": s.relation, "released": released})
