"""The insert family: put a named peg (by its colour and shape) into its hole of a library shape sorter (the
closed `shape_sorter_box`, where it falls inside, or the `peg_board`, where it stands seated), among decoy
pegs. A task of it is data (scenes/<task>/task.yaml): the fields of `InsertConfig`.

Roles: the `peg` (the item, picked at its library grasp: across its flats) and the `receptacle` (the
reference). The holes are read from the library object: its lid's (or board's) first drawn half outline,
notched round / square / triangle along its y axis (`library.sorter_holes.read_holes`), its top the drawn
extents'. A peg fits a hole of its shape whose inradius exceeds its own by `min_clearance_m`
(`clearance_m`: the round peg 8 mm in either round hole, the square one 3.5 mm a side in either square
hole, the triangular one 1.5 mm in the box's and 3.5 mm in the board's); a non-round peg must arrive
turned to its hole within the yaw its clearance allows (`yaw_tolerance_deg`: the square one 17.9 deg),
so the expert and the skill turn the wrist over the hole to the receptacle's yaw modulo the peg's
symmetry (90 deg for a square; `skills.pick_place.release_yaw_for`). The triangular peg has no library
grasp (a parallel grip holds a prism by a face and an edge) and is a decoy only.

Per seed: the receptacle (turned end for end at random, within `receptacle_yaw` of square to the table:
the skill, which sees no state, turns to the nominal yaw), the peg tinted in a drawn palette colour, the
decoy pegs in others. Success: the peg entered through its own hole (`Entry`, tracked every control
step: the hole nearest its bottom centre when that passed below the top) and its bottom at least
`insert_depth_m` below the top (fallen into the box, or seated in the board), released. Subgoals:
reached, grasped, lifted, aligned (its axis within its hole's inradius of the hole's centre), inserted,
released.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as pick_place
from sim2d3d.families import relations as rel
from sim2d3d.library import catalog
from sim2d3d.library.sorter_holes import read_holes
from sim2d3d.paths import assets_dir
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Placed, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects, colour_of,
                                           describe, drawn_geom_ids, foot_box, scatter, scatter_clutter)
from sim2d3d.tasks.objects import body_xy_yaw, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, placed_objects, scene_object
from sim2d3d.tasks.subgoals import pick_place_subgoals

PEG_SHAPES = {"round": 0.0, "square": 90.0, "triangle": 120.0}
"""A peg's shape -> its symmetry about its axis [deg] (0: any yaw fits)."""
SHAPE_WORDS = {"round": "round", "square": "square", "triangle": "triangular"}
"""How a person names each shape (the library's adjective of a peg of it)."""


class ReceptacleHole(NamedTuple):
    """A hole of a receptacle in its frame: its centre (x, y) [m] and inradius [m]."""

    centre: np.ndarray
    in_r: float


class Receptacle(NamedTuple):
    """A library shape sorter in its frame (origin: its bottom centre): its holes by shape, its top's
    height [m], its drawn half extents (x, y) [m], and whether it is closed (a box: a peg falls inside)."""

    holes: dict
    top_z: float
    half_xy: np.ndarray
    closed: bool


@functools.lru_cache(maxsize=None)
def receptacle_of(obj: str) -> Receptacle:
    """The holes and top of library object `obj`: its first drawn piece is an extruded half outline of the
    plate (the lid, the board) notched by the holes; ValueError for another object."""
    d = catalog.load(obj)
    v = d.visual[0]
    if d.category not in ("box", "board") or v.generator != "extrude" or any(v.euler):
        raise ValueError(f"{obj!r} is not a shape sorter (a box or board whose first piece is its holed plate)")
    offset = np.asarray(v.pos[:2], float)
    holes = {h.shape: ReceptacleHole(offset + [0.0, h.y], h.in_r) for h in read_holes(v.args["polygon_xy"])}
    box = foot_box(obj)
    return Receptacle(holes, float(box.height), np.asarray(box.half, float), d.category == "box")


def peg_shape(obj: str) -> str:
    """The shape of library peg `obj` (its adjective: round, square, triangular); ValueError otherwise."""
    d = catalog.load(obj)
    shapes = [s for s, w in SHAPE_WORDS.items() if w in d.adjectives]
    if d.category != "peg" or len(shapes) != 1:
        raise ValueError(f"{obj!r} is not a library peg of one shape ({', '.join(SHAPE_WORDS.values())})")
    return shapes[0]


def peg_in_r(obj: str) -> float:
    """The inradius [m] of peg `obj`'s cross-section: a round or square peg's half width, a triangle's a
    third of its height (apex to base)."""
    box = foot_box(obj)
    return float(2 * box.half[1] / 3) if peg_shape(obj) == "triangle" else float(min(box.half))


def clearance_m(peg: str, receptacle: str) -> float:
    """How much the hole of the peg's shape is wider than the peg, per side (inradius less inradius) [m]."""
    return receptacle_of(receptacle).holes[peg_shape(peg)].in_r - peg_in_r(peg)


def yaw_tolerance_deg(peg: str, receptacle: str) -> float:
    """The largest yaw [deg] the peg may stand turned from its hole and still pass: its corners (at its
    circumradius R = in_r / cos(pi / n)) within the hole's sides, R cos(pi / n - yaw) <= hole in_r; 180
    for a round peg."""
    shape = peg_shape(peg)
    if shape == "round":
        return 180.0
    n = 360.0 / PEG_SHAPES[shape]
    r, hole = peg_in_r(peg), receptacle_of(receptacle).holes[shape].in_r
    big = r / np.cos(np.pi / n)
    return float(np.degrees(np.pi / n - np.arccos(min(1.0, hole / big))))


@dataclass(frozen=True)
class InsertConfig(TaskConfig):
    """An insert task: its choices (library names; a receptacle "name:colour" is painted in a palette
    colour), the instruction template ({peg}, {hole}, {receptacle}), ranges (uniform, [m] / [rad]) and bands."""

    instruction: str = "Insert the {peg} into the {hole} hole of the {receptacle}"
    pegs: tuple[str, ...] = ("peg_square",)  # the named peg's choices, tinted in a drawn colour
    receptacles: tuple[str, ...] = ("shape_sorter_box",)
    decoy_pegs: tuple[str, ...] = ("peg", "peg_triangle", "peg_square")
    n_decoy_pegs: int = 2
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "lemon", "orange", "banana", "sponge",
                                           "mug_red", "mug_white", "cup_green")
    n_distractors: int = 1
    peg_x: tuple[float, float] = (0.38, 0.47)
    peg_abs_y: tuple[float, float] = (0.18, 0.25)  # side (sign of y) drawn at random
    peg_yaw: tuple[float, float] = (-np.pi, np.pi)
    receptacle_x: tuple[float, float] = (0.52, 0.58)
    receptacle_y: tuple[float, float] = (0.0, 0.06)  # on the side opposite the peg
    receptacle_yaw: tuple[float, float] = (-0.12, 0.12)  # about square to the table; turned end for end at random
    min_clearance_m: float = 0.003  # a peg fits a hole this much wider a side
    release_depth_m: float = 0.03  # the peg's bottom this far below the top when it is let go
    grasp_from_top_m: float = 0.02  # the fingers 2 cm below the peg's top: nearer its centre of mass, it
    # swings and slips less in the weak grip than at insert_round_peg's 1.4 cm
    carry_height_m: float = 0.2
    search_radius_m: float = 0.006  # the compliant descent's fine search for the hole, this wide [m] (skills.insert;
    # 0: a straight descent)
    insert_depth_m: float = 0.02  # inserted: the peg's bottom this far below the top
    top_fraction: float = 0.95  # a model's answer: the peg's top face, its points above this share of its height

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "decoy_pegs", "distractor_objects", "pegs")
        check_choices(self.receptacles, "receptacles")
        for obj in (*self.pegs, *self.decoy_pegs):
            peg_shape(obj)  # a library peg of one shape, or a ValueError naming it
        tops = set()
        for entry in self.receptacles:
            obj = bowl_choice(entry)[0]
            tops.add(round(receptacle_of(obj).top_z, 3))
            for peg in self.pegs:
                if catalog.load(peg).grasp is None:
                    raise ValueError(f"pegs: {peg!r} has no library grasp (a parallel grip holds a prism by a face "
                                     f"and an edge)")
                if clearance_m(peg, obj) < self.min_clearance_m:
                    raise ValueError(f"pegs: {peg!r} clears {obj!r}'s {peg_shape(peg)} hole by "
                                     f"{1000 * clearance_m(peg, obj):.1f} mm a side, under min_clearance_m "
                                     f"({1000 * self.min_clearance_m:.1f} mm)")
                if peg_shape(peg) != "round" and yaw_tolerance_deg(peg, obj) <= np.degrees(
                        max(abs(v) for v in self.receptacle_yaw)):
                    raise ValueError(f"receptacle_yaw: {peg!r} passes {obj!r}'s hole within "
                                     f"{yaw_tolerance_deg(peg, obj):.1f} deg, the receptacle turns more")
        if len(tops) > 1:  # the release height is a task constant (the skill sees no state)
            raise ValueError(f"receptacles must all be the same height (within 1 mm), got tops {sorted(tops)} m")
        if len(self.periods) > 1 or (self.periods and 180.0 % self.periods[0] > 1e-9):
            raise ValueError(f"pegs: the non-round ones share one symmetry dividing 180 deg (the receptacle turns end "
                             f"for end), got {self.periods}")
        if len(self.colors) < 2 + self.n_decoy_pegs:  # a painted receptacle may take one
            raise ValueError(f"colors needs 2 + n_decoy_pegs = {2 + self.n_decoy_pegs} names, got {self.colors}")
        if not self.search_radius_m >= 0.0:
            raise ValueError(f"search_radius_m must be >= 0 (0: a straight descent), got {self.search_radius_m}")
        if not 0.0 < self.release_depth_m < 0.05 or not 0.0 < self.insert_depth_m < 0.05:
            raise ValueError("release_depth_m and insert_depth_m must be in (0, 0.05) m")
        try:
            self.instruction.format(peg="", hole="", receptacle="")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{peg}}, {{hole}}, {{receptacle}}, got {e}") from None

    @property
    def periods(self) -> tuple[float, ...]:
        """The symmetries [deg] of the non-round pegs the task names."""
        return tuple(sorted({PEG_SHAPES[peg_shape(p)] for p in self.pegs} - {0.0}))


class Entry:
    """Mutable: the hole the peg's bottom centre last passed below the receptacle's top through (the
    shape of the hole nearest it then, "" until it has, "none" outside every hole's inradius + 5 mm),
    updated every control step; cleared when the bottom rises 5 mm above the top again."""

    def __init__(self, body: int, shape: Receptacle, xy, yaw: float):
        self.body, self.shape, self.xy, self.yaw = body, shape, np.asarray(xy, float), float(yaw)
        self.hole = ""

    def update(self, data: mujoco.MjData) -> None:
        bottom = data.xpos[self.body]
        height = float(bottom[2]) - TABLE_TOP_Z - self.shape.top_z
        if height > 0.005:
            self.hole = ""
        elif height < 0.0 and not self.hole:
            local = rel.rot(self.yaw).T @ (bottom[:2] - self.xy)
            off = {k: float(np.hypot(*(local - h.centre))) - h.in_r for k, h in self.shape.holes.items()}
            best = min(off, key=off.get)
            self.hole = best if off[best] <= 0.005 else "none"


@dataclass(frozen=True, kw_only=True)
class InsertState(TaskState):
    """The peg (library object, shape, colour, start xy [m] and yaw [rad]; its body origin is its bottom), the
    receptacle (library object, colour, xy, yaw, its `Receptacle`), the peg's hole (world xy, inradius
    [m]), the decoy pegs and the `entry` tracker (mutable, see Entry)."""

    peg: str
    shape: str
    peg_colour: str
    peg_xy: np.ndarray
    peg_yaw: float
    peg_height: float
    receptacle: str
    receptacle_colour: str
    receptacle_xy: np.ndarray
    receptacle_yaw: float
    holes: Receptacle
    hole_xy: np.ndarray
    hole_in_r: float
    decoys: tuple[Placed, ...]
    entry: Entry


class InsertTask(Task, skill="pick_place", config=InsertConfig, state=InsertState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "insert"

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: the sentence, the hole's shape word kept."""
        from sim2d3d.perturb.language_family import insert_frame

        hole = episode.attributes["hole"]
        return insert_frame(self.config.instruction.replace("{hole}", hole), hole)

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        rec, rec_colour = bowl_choice(draw.choice(c.receptacles))
        peg = draw.choice(c.pegs)
        colours = palette.pick(draw.rng, tuple(k for k in c.colors if k != rec_colour), k=1 + c.n_decoy_pegs)
        side = draw.sign()
        peg_xy = np.array([draw.uniform(c.peg_x), side * draw.uniform(c.peg_abs_y)])
        peg_yaw = draw.uniform(c.peg_yaw)
        rec_xy = np.array([draw.uniform(c.receptacle_x), -side * draw.uniform(c.receptacle_y)])
        rec_yaw = float(draw.uniform(c.receptacle_yaw) + (np.pi if draw.sign() > 0 else 0.0))
        holes = receptacle_of(rec)
        shape = peg_shape(peg)
        hole = holes.holes[shape]
        hole_xy = rec_xy + rel.rot(rec_yaw) @ hole.centre
        spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
        add_object(spec, "peg", peg, peg_xy, peg_yaw, colours[0])
        built = add_object(spec, "receptacle", rec, rec_xy, rec_yaw, rec_colour)
        keep = [Keepout(*peg_xy, 0.08), Keepout(*rec_xy, 0.5 * float(np.hypot(*built.size[:2])) + 0.03)]
        keep += segment_keepouts(peg_xy, hole_xy, 0.07)
        decoys = scatter(spec, draw.rng, [(draw.choice(c.decoy_pegs), col) for col in colours[1:]],
                         [f"decoy_peg{k}" for k in range(len(colours) - 1)], keep, area=((0.33, 0.6), (-0.3, 0.3)))
        distractors = scatter_clutter(spec, draw.rng, c.distractor_objects, c.n_distractors, keep)
        named = Named.of([peg], colours[0], references=[rec], named_colours=[rec_colour or colour_of(rec)])
        distractors += extra_distractors(spec, keep, named, distractors, camera=self.view_name)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        said = {"peg": f"{colours[0]} {SHAPE_WORDS[shape]} peg", "hole": SHAPE_WORDS[shape],
                "receptacle": describe(rec, rec_colour)}
        state = InsertState(peg=peg, shape=shape, peg_colour=colours[0], peg_xy=peg_xy, peg_yaw=float(peg_yaw),
                            peg_height=float(foot_box(peg).height), receptacle=rec, receptacle_colour=rec_colour,
                            receptacle_xy=rec_xy, receptacle_yaw=rec_yaw, holes=holes, hole_xy=hole_xy,
                            hole_in_r=hole.in_r, decoys=decoys, distractors=distractors,
                            entry=Entry(model.body("peg").id, holes, rec_xy, rec_yaw))
        return self.episode(seed, model, data, robot, instruction=c.instruction.format(**said),
                            affordance_geom_ids=drawn_geom_ids(model, "peg"), attributes=said, state=state)

    def skill_params(self, episode: Episode) -> dict:
        """Released with the peg's bottom `release_depth_m` into its hole, the wrist turned to the receptacle's
        nominal yaw modulo the peg's symmetry; carried high enough to clear the top. Constants of the task
        (its receptacles share their height, its pegs their symmetry): refined planning reads no state."""
        c = self.config
        top = receptacle_of(bowl_choice(c.receptacles[0])[0]).top_z
        return {"mode": "insert", "place_height_m": top - c.release_depth_m, "grasp_from_top_m": c.grasp_from_top_m,
                "carry_height_m": c.carry_height_m, "insert_hover_m": 0.045, "compliant_radius_m": c.search_radius_m,
                "release_yaw_period_deg": c.periods[0] if c.periods else 0.0, "release_yaw_deg": 0.0,
                "top_fraction": c.top_fraction}

    def _grasp_yaw(self, s: InsertState) -> float:
        """The library grasp's closing axis in the world, the turn nearest the home wrist by the peg's symmetry
        (a round peg: the home wrist itself; wide wrist turns make the weak grip slip)."""
        if not PEG_SHAPES[s.shape]:
            return 0.0
        g = catalog.load(s.peg).grasp
        yaw = s.peg_yaw + float(np.arctan2(g.axis[1], g.axis[0]))
        period = np.radians(PEG_SHAPES[s.shape])
        return float(yaw - period * np.round(yaw / period))

    def expert(self, episode: Episode) -> Expert:
        """pick_place's insertion into the peg's hole, the wrist turned over it to the receptacle's own yaw
        modulo the peg's symmetry."""
        s = episode.state
        yaw = self._grasp_yaw(s)
        geom = pick_place.GraspGeometry(s.peg_xy, yaw, s.peg_height, TABLE_TOP_Z)
        p = pick_place.PickPlaceParams.resolve(self.skill_params(episode))
        turn = dataclasses.replace(p, release_yaw_deg=float(np.degrees(s.receptacle_yaw)))
        plan, trace = pick_place.pick_place_plan(geom, np.zeros((0, 2)), s.hole_xy, p,
                                                 retreat_world=episode.robot.retreat_position,
                                                 release_yaw=pick_place.release_yaw_for(yaw, turn))
        return Expert(plan=plan, trace_world=trace)

    def replan_state(self, episode: Episode) -> InsertState:
        """The peg where it stands now (a later round grasps it there)."""
        xy, yaw = body_xy_yaw(episode, "peg")
        return dataclasses.replace(episode.state, peg_xy=xy, peg_yaw=yaw)

    def own_objects(self, episode: Episode) -> tuple:
        """The peg, the receptacle, the decoy pegs."""
        m, s = episode.model, episode.state
        return (scene_object("peg", "peg", "task_object", drawn_geoms(m, "peg")),
                scene_object("receptacle", catalog.load(s.receptacle).category, "reference",
                             drawn_geoms(m, "receptacle")),
                *placed_objects(m, s.decoys))

    def on_control_step(self, episode: Episode) -> None:
        episode.state.entry.update(episode.data)

    def _axis_off_m(self, episode: Episode) -> float:
        """The peg's axis (at its bottom) from its hole's centre, on the table plane [m]."""
        return float(np.hypot(*(episode.data.xpos[episode.model.body("peg").id][:2] - episode.state.hole_xy)))

    def _inserted(self, episode: Episode) -> tuple[bool, dict]:
        """Entered through its own hole and its bottom `insert_depth_m` below the top; with the details."""
        s, m, d = episode.state, episode.model, episode.data
        depth = s.holes.top_z - (float(d.xpos[m.body("peg").id][2]) - TABLE_TOP_Z)
        ok = s.entry.hole == s.shape and depth >= self.config.insert_depth_m
        return bool(ok), {"entered": s.entry.hole, "depth_below_top_m": round(depth, 4)}

    subgoals = pick_place_subgoals(
        "peg", rest_z=lambda task, ep: TABLE_TOP_Z,  # the peg's origin is its bottom
        over_goal=lambda task, ep: task._axis_off_m(ep) <= ep.state.hole_in_r,
        placed=lambda task, ep: task._inserted(ep)[0], over_name="aligned", placed_name="inserted")

    def evaluate(self, episode: Episode) -> Outcome:
        s, m, d = episode.state, episode.model, episode.data
        inserted, details = self._inserted(episode)
        released = not touches_robot(m, d, m.body("peg").id, episode.robot.root_body)
        start = float(np.hypot(*(s.peg_xy - s.hole_xy)))
        measure = 1.0 if inserted else 0.8 * float(np.clip((start - self._axis_off_m(episode)) / start, 0, 1))
        return Outcome(success=bool(inserted and released), measure=measure,
                       details={**details, "offset_m": round(self._axis_off_m(episode), 4), "released": released})
