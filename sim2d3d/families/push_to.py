"""The push_to family: push a library item (a block, a box, a can: what slides upright) along the table
to a stated place, never lifting it: `on` a marked zone (a mat or coaster fixed flat on the table), or
`next_to` / `left_of` / `right_of` / `in_front_of` / `behind` a reference object. A task of it is data
(scenes/<task>/task.yaml): the fields of `PushToConfig`.

Roles: the `item` (pushed with the closed fingers, skill `push`) and the `reference` (the zone or the
object). Per seed the task draws a relation, a reference that can take it and an item, then lays out
the reference, the goal spot of the item's footprint centre (pick_place's: `expert_gap_m` beyond the
reference's disc along the relation's direction; a zone's centre) and a straight push of
`push_m` ending there, heading towards the reference within `approach_deg` (so the item only nears
it), with the item not starting in the relation. The relation's test is pick_place's
(`sim2d3d.families.relations`, the same bands; `on` is the zone's region, `supports.region_of`).
Success: the relation holds, the item upright (within `upright_deg`), and it was never lifted (its
bottom, the body origin, stayed within `lift_tol_m` of the table, or of the zone's top, every control
step). Subgoals: reached, contacted, moved (2 cm), halfway (to the goal spot), at_target (success).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.families import relations as rel
from sim2d3d.families.items import item_and_reference, role_clutter, unlike, words
from sim2d3d.families.pick_place import TABLE_AREA
from sim2d3d.families.step import HAND_HALF_WIDTH_M, Made, Roles, own_episode
from sim2d3d.families.supports import region_of
from sim2d3d.library import catalog
from sim2d3d.skills.push import PushParams, push_plan, push_start_xy, push_stop_xy
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects,
                                           drawn_geom_ids, foot_box, reach_radius)
from sim2d3d.tasks.objects import body_xy_yaw
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, body_geoms, robot_touches_geoms, tcp_near_body

RELATIONS = ("on", "next_to", *rel.SIDE_RELATIONS)
"""The push_to relations: onto a zone, or beside a reference."""
WORDS = {**rel.WORDS, "on": "onto"}
"""How a person writes each relation of a push."""
SLIDING = ("block", "box", "can")
"""Library categories an item may be of: a flat base that slides upright when pushed low."""
ZONE_MAX_HEIGHT_M = 0.01
"""A zone (`on`) is a fixed library object at most this tall (a mat, a coaster): the item rides onto it."""
MOVED_M = 0.02
"""Subgoal `moved`: the item's footprint centre this far from its start [m]."""


@dataclass(frozen=True)
class PushToConfig(TaskConfig):
    """A push_to task: its choices (library names; "name:colour" re-glazes in a palette colour), the
    instruction template ({item}, {relation}, {reference}), ranges (uniform, [m] / [rad] / [deg]) and bands."""

    instruction: str = "Push the {item} {relation} the {reference}"
    relations: tuple[str, ...] = ("next_to",)  # of RELATIONS, one drawn per seed
    items: tuple[str, ...] = ("block_red",)
    references: tuple[str, ...] = ("bowl_white",)
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "apple", "orange", "lemon", "mug_white")
    reference_x: tuple[float, float] = (0.44, 0.6)
    reference_y: tuple[float, float] = (-0.16, 0.16)
    push_m: tuple[float, float] = (0.12, 0.2)  # the item's footprint centre travel
    approach_deg: tuple[float, float] = (40.0, 90.0)  # beside: the push vs the direction to the reference
    yaw_off: tuple[float, float] = (-0.3, 0.3)  # the item's body x vs the push direction [rad]
    start_x: tuple[float, float] = (0.3, 0.7)  # where the TCP starts behind the item
    gap_band_m: tuple[float, float] = (0.01, 0.10)  # next_to: edge gap
    side_angle_deg: float = 35.0  # left_of ... behind: direction within this of the view axis
    side_band_m: tuple[float, float] = (0.02, 0.20)  # ... and centre distance beyond the reference's disc
    expert_gap_m: float = 0.045  # the goal spot's edge gap from the reference's disc (beside)
    start_gap_m: float = 0.03  # the item starts at least this edge gap from the reference's disc
    lift_tol_m: float = 0.01  # never lifted: its bottom within this of the table (or the zone's top)
    upright_deg: float = 20.0
    path_lane_m: float = 0.09  # clutter this far from the push line (the hand's half width over it)

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        check_choices(self.items, "items")
        check_choices(self.references, "references")
        bad = [r for r in self.relations if r not in RELATIONS]
        if bad or not self.relations:
            raise ValueError(f"relations must name some of {RELATIONS}, got {self.relations}")
        for item in self.items:
            d = catalog.load(bowl_choice(item)[0])
            if d.base != "free" or d.category not in SLIDING:
                raise ValueError(f"items: {item!r} ({d.category}, {d.base}) does not slide: a free object of "
                                 f"{SLIDING}")
        for relation in self.relations:
            if not any(_fits(r, relation) for r in self.references):
                raise ValueError(f"relations: no reference of {self.references} can be {relation!r} (on: a fixed "
                                 f"zone at most {ZONE_MAX_HEIGHT_M} m tall, e.g. mat_woven, coaster_felt)")
        for name in ("push_m", "approach_deg", "reference_x", "reference_y", "start_x"):
            lo, hi = getattr(self, name)
            if not lo <= hi:
                raise ValueError(f"{name} must be (lo, hi) with lo <= hi, got {getattr(self, name)}")
        if not (0 <= self.approach_deg[0] and self.approach_deg[1] <= 90):
            raise ValueError(f"approach_deg must lie in [0, 90] (the push nears the reference), "
                             f"got {self.approach_deg}")
        if not 0 < self.lift_tol_m <= 0.03 or not 0 < self.upright_deg < 90:
            raise ValueError("lift_tol_m must be in (0, 0.03] [m] and upright_deg in (0, 90)")
        self.bands  # noqa: B018  (checks the bands)
        try:
            self.instruction.format(item="", relation="", reference="")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{item}}, {{relation}}, {{reference}}, got {e}") from None

    @property
    def bands(self) -> rel.Bands:
        return rel.Bands(tuple(self.gap_band_m), float(self.side_angle_deg), tuple(self.side_band_m))


def _fits(reference: str, relation: str) -> bool:
    """`on`: a fixed zone at most ZONE_MAX_HEIGHT_M tall; beside: any object but a zone (nothing to be beside)."""
    obj = bowl_choice(reference)[0]
    zone = catalog.load(obj).base == "fixed" and foot_box(obj).height <= ZONE_MAX_HEIGHT_M
    return zone if relation == "on" else not zone


def half_along(half, yaw: float, direction) -> float:
    """Half extent [m] along the unit `direction` of a rectangle of half extents `half` turned by `yaw`."""
    return float(np.abs(rel.rot(yaw).T @ np.asarray(direction, float)) @ np.asarray(half, float))


class Highest:
    """Mutable: the highest the item's bottom (body origin) has been above the table so far [m], updated
    every control step (a push lifts nothing)."""

    def __init__(self, body: int):
        self.body = body
        self.bottom_m = 0.0

    def update(self, data: mujoco.MjData) -> None:
        self.bottom_m = max(self.bottom_m, float(data.xpos[self.body][2]) - TABLE_TOP_Z)


@dataclass(frozen=True, kw_only=True)
class PushToState(TaskState):
    """The drawn roles: the item (library object, colour, body xy [m] and yaw [rad] at the start, its
    footprint's centre in its frame and half extents [m], height [m]), the reference (library object,
    colour, xy, yaw, disc radius [m], `on` region, zone top [m]: 0 but for `on`), the relation, its view
    axis (side relations; else zeros), the push direction [rad], the goal spot of the item's footprint
    centre [m], and `highest` (mutable, see Highest)."""

    item: str
    item_colour: str
    item_xy: np.ndarray
    item_yaw: float
    foot_centre: np.ndarray
    foot_half: np.ndarray
    height: float
    reference: str
    reference_colour: str
    reference_xy: np.ndarray
    reference_yaw: float
    reference_radius: float
    region: rel.Region
    zone_top_m: float
    relation: str
    axis: np.ndarray
    push_angle: float
    goal_xy: np.ndarray
    highest: Highest


class Now(NamedTuple):
    """The item and the reference now: the item's footprint centre (x, y) [m], yaw [rad], tilt [deg];
    the reference's xy [m] and yaw [rad]."""

    foot_xy: np.ndarray
    yaw: float
    tilt_deg: float
    ref_xy: np.ndarray
    ref_yaw: float


class PushToTask(Task, skill="push", config=PushToConfig, state=PushToState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "push_to"
    language_verb = "push"  # perturb.language says it with the bank's push verbs, never "pick up"

    def sentence_template(self, episode: Episode) -> str:
        """The instruction template with this episode's relation words (what perturb.language reads)."""
        return self.config.instruction.replace("{relation}", WORDS[episode.state.relation])

    def __init__(self, config: PushToConfig | None = None):
        super().__init__(config)
        self.push = PushParams()

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        return own_episode(self, draw, seed, robot_kind, robot_path, lambda spec, roles: role_clutter(
            spec, draw.rng, roles, self.config.n_distractors, self.view_name))

    role_bodies = ("item", "reference")
    """The bodies its roles add (`families.step`)."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The relation, the reference and the item drawn, the push laid out, both added to `spec` (`families.step`)."""
        c = self.config
        relation = draw.choice(c.relations)
        ref, ref_colour = bowl_choice(draw.choice([r for r in c.references if _fits(r, relation)]))
        item, item_colour = bowl_choice(draw.choice(c.items))
        box = foot_box(item)
        axis = rel.view_axis(self.view_name, relation) if relation in rel.SIDE_RELATIONS else np.zeros(2)
        state = PushToState(
            item=item, item_colour=item_colour, item_xy=np.zeros(2), item_yaw=0.0, foot_centre=box.centre,
            foot_half=box.half, height=box.height, reference=ref, reference_colour=ref_colour,
            reference_xy=np.zeros(2), reference_yaw=0.0, reference_radius=reach_radius(ref), region=region_of(ref),
            zone_top_m=float(foot_box(ref).height) if relation == "on" else 0.0, relation=relation, axis=axis,
            push_angle=0.0, goal_xy=np.zeros(2), highest=Highest(-1), distractors=())
        state = self._layout(draw, state)
        add_object(spec, "reference", ref, state.reference_xy, state.reference_yaw, ref_colour)
        add_object(spec, "item", item, state.item_xy, state.item_yaw, item_colour)
        foot = rel.foot_at(state.foot_centre, state.item_xy, state.item_yaw)
        d = np.array([np.cos(state.push_angle), np.sin(state.push_angle)])
        tcp = push_start_xy(foot, d, half_along(box.half, state.item_yaw, d), self.push)
        r_item = float(np.hypot(*box.half))
        keep = [Keepout(*foot, r_item + 0.04), Keepout(*state.reference_xy, state.reference_radius + 0.04),
                Keepout(*state.goal_xy, r_item + 0.04), Keepout(*tcp, 0.06)]
        keep += segment_keepouts(tcp, state.goal_xy, c.path_lane_m)
        sweep = (Keepout(*state.reference_xy, state.reference_radius),
                 *segment_keepouts(tcp, state.goal_xy, max(r_item, HAND_HALF_WIDTH_M)))
        named, starts = item_and_reference(state, foot, r_item)
        return Roles(sweep, starts, tuple(keep), named, (), tuple(unlike(c.distractor_objects, item, item_colour)),
                     state)

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The drawn state with its clutter and the item's lift tracker, the instruction and the item as the
        affordance (`families.step`)."""
        s = dataclasses.replace(roles.draft, distractors=distractors, highest=Highest(model.body("item").id))
        said = {"item": words(s.item, s.item_colour), "relation": WORDS[s.relation],
                "reference": words(s.reference, s.reference_colour)}
        return Made(s, self.config.instruction.format(**said), drawn_geom_ids(model, "item"), said)

    def _layout(self, draw: Draw, s: PushToState, tries: int = 500) -> PushToState:
        """The reference's pose, the goal spot and the push ending there (module docstring): the goal on
        the table (`TABLE_AREA`), the TCP's start in `start_x` and |y| <= 0.3 m, the item starting
        clear of the reference by `start_gap_m` and not in the relation."""
        c = self.config
        (x0, x1), (y0, y1) = TABLE_AREA
        for _ in range(tries):
            ref_xy = np.array([draw.uniform(c.reference_x), draw.uniform(c.reference_y)])
            ref_yaw = draw.uniform((-np.pi, np.pi))
            if s.relation == "on":
                goal_dirn = None
                ang = draw.uniform((-np.pi, np.pi))
            else:
                if s.relation == "next_to":
                    a = draw.uniform((-np.pi, np.pi))
                    goal_dirn = np.array([np.cos(a), np.sin(a)])
                else:
                    goal_dirn = s.axis
                off = np.radians(draw.uniform(c.approach_deg)) * draw.sign()
                ang = float(np.arctan2(-goal_dirn[1], -goal_dirn[0])) + off
            d = np.array([np.cos(ang), np.sin(ang)])
            yaw = ang + draw.uniform(c.yaw_off)
            if goal_dirn is None:
                goal = ref_xy + rel.rot(ref_yaw) @ s.region.centre
            else:
                goal = ref_xy + goal_dirn * (s.reference_radius + c.expert_gap_m + half_along(s.foot_half, yaw,
                                                                                              goal_dirn))
            foot = goal - d * draw.uniform(c.push_m)
            xy = foot - rel.rot(yaw) @ s.foot_centre
            cand = dataclasses.replace(s, item_xy=xy, item_yaw=float(yaw), reference_xy=ref_xy,
                                       reference_yaw=float(ref_yaw), push_angle=float(ang), goal_xy=goal)
            tcp = push_start_xy(foot, d, half_along(s.foot_half, yaw, d), self.push)
            clear = rel.edge_gap(foot, yaw, s.foot_half, ref_xy, s.reference_radius) >= c.start_gap_m
            if (x0 <= goal[0] <= x1 and y0 <= goal[1] <= y1 and c.start_x[0] <= tcp[0] <= c.start_x[1]
                    and abs(tcp[1]) <= 0.3 and clear and not rel.holds(cand, foot, yaw, ref_xy, ref_yaw, c.bands)):
                return cand
        raise RuntimeError("push_to: no layout found in the config's ranges (reference_x, push_m, start_x ...)")

    def _goal_now(self, s: PushToState, ref_xy) -> np.ndarray:
        """The goal spot with the reference where it is now (it moves with the reference)."""
        return np.asarray(ref_xy, float) + (s.goal_xy - s.reference_xy)

    def expert(self, episode: Episode) -> Expert:
        s, p = episode.state, self.push
        d = np.array([np.cos(s.push_angle), np.sin(s.push_angle)])
        half = half_along(s.foot_half, s.item_yaw, d)
        start = push_start_xy(rel.foot_at(s.foot_centre, s.item_xy, s.item_yaw), d, half, p)
        end = push_stop_xy(s.goal_xy, d, half, p)
        plan, trace = push_plan(start, end, TABLE_TOP_Z + s.height, TABLE_TOP_Z, p,
                                retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    def replan_state(self, episode: Episode) -> PushToState:
        """The item and the reference where they are now, pushed straight at the goal spot from there."""
        s = episode.state
        xy, yaw = body_xy_yaw(episode, "item")
        ref_xy, ref_yaw = body_xy_yaw(episode, "reference")
        goal = self._goal_now(s, ref_xy)
        v = goal - rel.foot_at(s.foot_centre, xy, yaw)
        return dataclasses.replace(s, item_xy=xy, item_yaw=yaw, reference_xy=ref_xy, reference_yaw=ref_yaw,
                                   goal_xy=goal, push_angle=float(np.arctan2(v[1], v[0])))

    def own_objects(self, episode: Episode) -> tuple:
        """The item and its reference (library categories)."""
        m, s = episode.model, episode.state
        return (scene_object("item", catalog.load(s.item).category, "task_object", drawn_geoms(m, "item")),
                scene_object("reference", catalog.load(s.reference).category, "reference",
                             drawn_geoms(m, "reference")))

    def on_control_step(self, episode: Episode) -> None:
        episode.state.highest.update(episode.data)

    def _now(self, episode: Episode) -> Now:
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("item").id
        R = d.xmat[bid].reshape(3, 3)
        yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        tilt = float(np.degrees(np.arccos(np.clip(R[2, 2], -1, 1))))
        ref_xy, ref_yaw = body_xy_yaw(episode, "reference")
        return Now(rel.foot_at(s.foot_centre, d.xpos[bid][:2], yaw), yaw, tilt, ref_xy, ref_yaw)

    def _to_goal(self, episode: Episode) -> float:
        """The item's footprint centre's distance to the goal spot now, over the start's (1 at the start)."""
        s, now = episode.state, self._now(episode)
        start = float(np.hypot(*(rel.foot_at(s.foot_centre, s.item_xy, s.item_yaw) - s.goal_xy)))
        return float(np.hypot(*(now.foot_xy - self._goal_now(s, now.ref_xy)))) / max(start, 1e-6)

    def _pushed_there(self, episode: Episode) -> tuple[bool, dict]:
        """Success: the relation holds, the item upright and never lifted; with the details."""
        c, s, now = self.config, episode.state, self._now(episode)
        holds = rel.holds(s, now.foot_xy, now.yaw, now.ref_xy, now.ref_yaw, self.config.bands)
        upright = now.tilt_deg <= c.upright_deg
        lifted_m = s.highest.bottom_m - s.zone_top_m
        grounded = lifted_m <= c.lift_tol_m
        return bool(holds and upright and grounded), {
            "relation_holds": bool(holds), "tilt_deg": round(now.tilt_deg, 2), "highest_bottom_m": round(
                s.highest.bottom_m, 4), "never_lifted": bool(grounded), "item_xy": now.foot_xy.round(4).tolist()}

    subgoals = (
        Subgoal("reached", lambda t, ep: tcp_near_body(ep, "item")),
        Subgoal("contacted", lambda t, ep: robot_touches_geoms(ep, body_geoms(ep, "item"))),
        Subgoal("moved", lambda t, ep: float(np.hypot(*(t._now(ep).foot_xy - rel.foot_at(
            ep.state.foot_centre, ep.state.item_xy, ep.state.item_yaw)))) >= MOVED_M),
        Subgoal("halfway", lambda t, ep: t._to_goal(ep) <= 0.5),
        Subgoal("at_target", lambda t, ep: t._pushed_there(ep)[0]),
    )

    def evaluate(self, episode: Episode) -> Outcome:
        success, details = self._pushed_there(episode)
        measure = 1.0 if success else float(np.clip(1.0 - self._to_goal(episode), 0.0, 1.0))
        return Outcome(success=success, measure=measure,
                       details={**details, "relation": episode.state.relation,
                                "to_goal_frac": round(self._to_goal(episode), 4)})
