"""place_next_to: "Move the {object} next to the {target}", e.g. "Move the carrot next to the pink ceramic bowl".

Library objects throughout (`sim2d3d.library`): a graspable item (a carrot, banana, lemon, apple, soda
can...) is picked from the table and put down beside the named reference (a bowl, a plate or a mug,
its glaze drawn per seed). A decoy reference that a person would call differently (another colour or
another kind) makes the words matter; library clutter stands elsewhere. The instruction uses the
library's words: the item's first noun, the reference as `describe` says it.

"Next to" (documented band): the edge gap, i.e. the distance from the reference's footprint disc
(`reach_radius`: a bowl's or plate's rim, a mug's farthest footprint corner) to the item's footprint
rectangle (`foot_box`, measured on its drawn meshes), lies in `gap_band_m` = [1, 10] cm. Success also
needs the item upright (its up axis within `upright_deg` of world z; for an item that lies on its side,
`lying_objects`: its long axis within `upright_deg` of horizontal), on the table and released (no
contact with the robot). The reference stands free: the tests read where it is now.
The grasp is the library's (`grasp`: closing axis and point on the item).
Subgoals: reached, grasped, lifted, transported (within the band's outer edge), placed (in the band,
upright, on the table), released.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as _pp
from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.skills.pick_place import GraspGeometry, PickPlaceParams
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects, colour_of,
                                           describe, drawn_geom_ids, drawn_points, foot_box, reach_radius,
                                           scatter_clutter)
from sim2d3d.tasks.objects import body_xy_yaw, support_z, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import pick_place_subgoals

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class PlaceNextToConfig(TaskConfig):
    """Object choices (library names; a reference "name:colour" is re-glazed in a palette colour),
    randomization ranges (uniform, [m] / [rad]) and success thresholds of place_next_to."""

    instruction: str = "Move the {object} next to the {target}"
    objects: tuple[str, ...] = ("lemon", "cup_green", "sponge")
    targets: tuple[str, ...] = ("bowl_blue", "bowl_white", "bowl_wood", "bowl_white:pink", "bowl_blue:green",
                                "plate_white", "plate_green", "plate_white:blue", "mug_red", "mug_white")
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "block_red", "block_natural", "apple", "orange")
    object_x: tuple[float, float] = (0.38, 0.5)
    object_abs_y: tuple[float, float] = (0.2, 0.27)  # side (sign of y) drawn at random
    grasp_yaw: tuple[float, float] = (-0.7, 0.7)  # the library grasp's closing axis vs world x (wide turns slip)
    target_x: tuple[float, float] = (0.45, 0.6)
    target_y: tuple[float, float] = (0.0, 0.15)  # on the side opposite the object
    gap_band_m: tuple[float, float] = (0.01, 0.10)
    expert_gap_m: float = 0.045
    min_start_gap_m: float = 0.14  # the object starts clearly not next to the target
    upright_deg: float = 30.0
    lying_objects: tuple[str, ...] = ("lemon", "carrot", "banana")  # rest on their side, long axis = body x
    grasp_height_frac: float = 0.5  # the skill's grasp height (of the item's height) for a model's answer
    on_table_m: float = 0.015  # the item's bottom at most this high: on the table, not on the reference

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "objects", "distractor_objects")
        if any(o not in catalog.names() for o in self.lying_objects):
            raise ValueError(f"lying_objects must name library objects, got {self.lying_objects}")
        check_choices(self.targets, "targets")
        no_grasp = [o for o in self.objects if catalog.load(o).grasp is None]
        if no_grasp:
            raise ValueError(f"objects: {no_grasp} have no library grasp")
        if len({describe(*bowl_choice(t)) for t in self.targets}) < 2:
            raise ValueError("targets must hold at least two references a person would call differently (the decoy)")


@dataclass(frozen=True, kw_only=True)
class PlaceNextToState(TaskState):
    """The item (library object, start xy [m] and yaw; its footprint rectangle's centre and half
    extents in its body frame [m], its height [m], its library grasp: the closing axis' angle in its
    body frame [rad] and the grasp point (x, y) in its body frame [m]; its origin is its bottom; whether
    it lies on its side), the
    named reference (library object, start xy, footprint radius [m]) and the decoy reference."""

    kind: str
    object_xy: np.ndarray
    object_yaw: float
    foot_centre: np.ndarray
    foot_half: np.ndarray
    height: float
    grasp_angle: float
    grasp_point: np.ndarray
    lying: bool  # it rests on its side: "upright" is its long axis (body x) level, it may roll about it
    target: str
    target_xy: np.ndarray
    target_radius: float
    decoy: str
    decoy_words: str  # what a person calls the decoy (never the target's words)
    decoy_xy: np.ndarray
    support_z: float = TABLE_TOP_Z  # what the item rests on [m] (a later round: maybe not the table)


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def rect_distance(p_xy, center_xy, yaw: float, half) -> float:
    """Distance [m] from a point to an oriented rectangle (0 inside)."""
    local = _rot(yaw).T @ (np.asarray(p_xy, float) - np.asarray(center_xy, float))
    return float(np.linalg.norm(np.maximum(np.abs(local) - np.asarray(half), 0.0)))


def _foot_centre(s: PlaceNextToState, xy, yaw: float) -> np.ndarray:
    """The world centre (x, y) [m] of the item's footprint rectangle with its body at `xy`, `yaw`."""
    return np.asarray(xy, float) + _rot(yaw) @ s.foot_centre


class PlaceNextTo(Task, name="place_next_to", skill="pick_place", config=PlaceNextToConfig, state=PlaceNextToState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        kind = draw.choice(c.objects)
        target, target_colour = bowl_choice(draw.choice(c.targets))
        words = describe(target, target_colour)
        others = tuple(t for t in c.targets if describe(*bowl_choice(t)) != words)
        decoy, decoy_colour = bowl_choice(draw.choice(others))
        side = draw.sign()
        obj_xy = np.array([draw.uniform(c.object_x), side * draw.uniform(c.object_abs_y)])
        g = catalog.load(kind).grasp
        grasp_angle = float(np.arctan2(g.axis[1], g.axis[0]))
        obj_yaw = draw.uniform(c.grasp_yaw) - grasp_angle  # the closing axis within grasp_yaw of world x
        box = foot_box(kind)
        state = PlaceNextToState(kind=kind, object_xy=obj_xy, object_yaw=obj_yaw, foot_centre=box.centre,
                                 foot_half=box.half, height=box.height, grasp_angle=grasp_angle,
                                 grasp_point=np.asarray(g.point[:2], float), lying=kind in c.lying_objects, target=target, target_xy=obj_xy,
                                 target_radius=reach_radius(target), decoy=decoy, decoy_words=describe(decoy, decoy_colour), decoy_xy=obj_xy,
                                 distractors=())
        r_t, r_d = state.target_radius, reach_radius(decoy)
        foot = _foot_centre(state, obj_xy, obj_yaw)
        best = -np.inf
        for _ in range(200):  # the object starts clearly not next to the target
            xy = np.array([draw.uniform(c.target_x), -side * draw.uniform(c.target_y)])
            gap = rect_distance(xy, foot, obj_yaw, box.half) - r_t
            if gap > best:
                best, tgt_xy = gap, xy
            if gap >= c.min_start_gap_m:
                break
        # decoy: beyond the target, on the far side from the object, clear of the placing area
        decoy_xy = np.array([draw.uniform((0.42, 0.62)), tgt_xy[1] - side * (r_t + r_d + draw.uniform((0.06, 0.1)))])
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        add_object(spec, "object", kind, obj_xy, obj_yaw)
        add_object(spec, "target", target, tgt_xy, draw.uniform((-np.pi, np.pi)), target_colour)
        add_object(spec, "decoy", decoy, decoy_xy, draw.uniform((-np.pi, np.pi)), decoy_colour)
        state = dataclasses.replace(state, target_xy=tgt_xy, decoy_xy=decoy_xy)
        place_xy = self._place_xy(state)
        keep = [Keepout(*foot, float(np.hypot(*box.half)) + 0.06), Keepout(*tgt_xy, r_t + 0.05),
                Keepout(*decoy_xy, r_d + 0.04), Keepout(*place_xy, 0.1)]
        keep += segment_keepouts(obj_xy, place_xy, 0.08)
        distractors = scatter_clutter(spec, draw.rng, c.distractor_objects, c.n_distractors, keep)
        # the instruction names the object by its noun alone: no look-alike of it, only its colour elsewhere
        own = colour_of(kind) if colour_of(kind) in palette.COLORS else ""
        named = Named.of([kind], own, by_colour=False, references=[target, decoy],
                         named_colours=[target_colour or colour_of(target)])
        distractors += extra_distractors(spec, keep, named, distractors, camera=self.view_name)
        state = dataclasses.replace(state, distractors=distractors)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        noun = catalog.load(kind).nouns[0]
        return self.episode(
            seed, model, data, robot,
            instruction=c.instruction.format(object=noun, target=words),
            affordance_geom_ids=drawn_geom_ids(model, "object"),
            attributes={"object": noun, "target": words},
            state=state,
        )

    def _target_now(self, episode: Episode) -> np.ndarray:
        """The reference's axis (x, y) now [m]: it stands free and may be pushed."""
        return episode.data.xpos[episode.model.body("target").id, :2]

    def _place_xy(self, s: PlaceNextToState, target_xy=None) -> np.ndarray:
        """Where the grasp point goes: the item's footprint beside the target, on the side facing the item,
        `expert_gap_m` from the target's disc (the item keeps its yaw while carried)."""
        t = s.target_xy if target_xy is None else np.asarray(target_xy, float)
        foot = _foot_centre(s, s.object_xy, s.object_yaw)
        d = foot - t
        dirn = d / np.linalg.norm(d)
        R = _rot(s.object_yaw)
        ext = float(np.abs(R.T @ dirn) @ s.foot_half)
        goal_foot = t + dirn * (s.target_radius + self.config.expert_gap_m + ext)
        return goal_foot + R @ (s.grasp_point - s.foot_centre)

    def skill_params(self, episode: Episode) -> dict:
        """Scene constants (a model's answer is planned from the lift alone): the default items' library
        grasp points lie at about half their height."""
        return {"mode": "place", "place_height_m": 0.012, "grasp_height_frac": self.config.grasp_height_frac}

    def replan_state(self, episode: Episode) -> PlaceNextToState:
        """The object where it lies now (the place spot is then on the target's side facing it)."""
        xy, yaw = body_xy_yaw(episode, "object")
        tgt, _ = body_xy_yaw(episode, "target")
        return dataclasses.replace(episode.state, object_xy=xy, object_yaw=yaw, target_xy=tgt,
                                   support_z=support_z(episode, "object", 0.0))  # its origin: its bottom

    def own_objects(self, episode: Episode) -> tuple:
        """The item, the reference it goes next to, the decoy reference (library categories)."""
        m, s = episode.model, episode.state
        return (scene_object("object", catalog.load(s.kind).category, "task_object", drawn_geoms(m, "object")),
                scene_object("target", catalog.load(s.target).category, "reference", drawn_geoms(m, "target")),
                scene_object("decoy", catalog.load(s.decoy).category, "distractor", drawn_geoms(m, "decoy")))

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        R = _rot(s.object_yaw)
        geom = GraspGeometry(s.object_xy + R @ s.grasp_point, s.object_yaw + s.grasp_angle, s.height, s.support_z)
        at = float(catalog.load(s.kind).grasp.point[2])  # the expert takes it at the library's grasp point
        p = PickPlaceParams.resolve({**self.skill_params(episode), "grasp_from_top_m": s.height - at})
        plan, trace = _pp.pick_place_plan(geom, np.zeros((0, 2)), self._place_xy(s), p,
                                          retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    subgoals = pick_place_subgoals(
        "object", rest_z=lambda task, ep: TABLE_TOP_Z,  # the item's origin is its bottom
        over_goal=lambda task, ep: task._placement(ep)[0] <= task.config.gap_band_m[1],
        placed=lambda task, ep: task._placed(ep))

    def _placement(self, episode: Episode) -> tuple[float, float, bool]:
        """The item's edge gap to the target [m], its tilt from upright [deg], and whether it is on the table."""
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("object").id
        pos, R = d.xpos[bid], d.xmat[bid].reshape(3, 3)
        yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        gap = rect_distance(self._target_now(episode), _foot_centre(s, pos[:2], yaw), yaw, s.foot_half) - s.target_radius
        if s.lying:  # long axis (body x) vs horizontal: a lemon may roll on its side
            tilt = np.degrees(np.arcsin(min(1.0, abs(R[2, 0]))))
        else:
            tilt = np.degrees(np.arccos(np.clip(R[2, 2], -1, 1)))
        bottom = float(drawn_points(m, d, drawn_geom_ids(m, "object"))[:, 2].min())  # a rolled lemon: not its origin
        return gap, tilt, bool(bottom < TABLE_TOP_Z + self.config.on_table_m)

    def _placed(self, episode: Episode) -> bool:
        """In the gap band, upright and on the table (success, but for the release)."""
        gap, tilt, on_table = self._placement(episode)
        lo, hi = self.config.gap_band_m
        return bool(lo <= gap <= hi and tilt <= self.config.upright_deg and on_table)

    def evaluate(self, episode: Episode) -> Outcome:
        c, s = self.config, episode.state
        m, d = episode.model, episode.data
        bid = m.body("object").id
        gap, tilt, on_table = self._placement(episode)
        released = not touches_robot(m, d, bid, episode.robot.root_body)
        lo, hi = c.gap_band_m
        in_band = lo <= gap <= hi
        start_gap = rect_distance(s.target_xy, _foot_centre(s, s.object_xy, s.object_yaw), s.object_yaw,
                                  s.foot_half) - s.target_radius
        measure = float(np.clip((start_gap - gap) / max(start_gap - hi, 1e-6), 0, 1)) if gap > hi else float(in_band)
        return Outcome(
            success=bool(in_band and tilt <= c.upright_deg and released and on_table),
            measure=measure,
            details={"edge_gap_m": round(gap, 4), "tilt_deg": round(float(tilt), 2), "released": released},
        )


TASK = PlaceNextTo
