"""place_next_to: "Move the {object} next to the {target_color} {target}".

A small graspable item (corn, carrot, can or block; primitive shapes that read at 640x480) is
picked from the table and put down beside the named target (a toy, a bowl or a plate of a palette
colour). A decoy target of another colour (and possibly another kind) makes the colour matter.

"Next to" (documented band): the edge gap, i.e. the distance from the target's footprint disc to
the object's footprint rectangle, lies in `gap_band_m` = [1, 10] cm. Success also needs the object
upright (its up axis within `upright_deg` of world z; for lying capsules: the long axis within
`upright_deg` of horizontal) and released (no contact with the robot).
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
from sim2d3d.skills.pick_place import GraspGeometry, PickPlaceParams
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.objects import add_bowl, body_xy_yaw, support_z, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import pick_place_subgoals

HERE = Path(__file__).resolve().parent
G = mujoco.mjtGeom

OBJECTS = ("corn", "carrot", "can", "block")
TARGETS = ("toy", "bowl", "plate")
TARGET_RADIUS_M = {"toy": 0.032, "bowl": 0.062, "plate": 0.07}  # footprint discs


@dataclass(frozen=True)
class PlaceNextToConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success thresholds of place_next_to."""

    instruction: str = "Move the {object} next to the {target_color} {target}"
    objects: tuple[str, ...] = OBJECTS
    targets: tuple[str, ...] = TARGETS
    target_colors: tuple[str, ...] = ("blue", "green", "red", "purple", "pink", "cyan")
    object_x: tuple[float, float] = (0.38, 0.5)
    object_abs_y: tuple[float, float] = (0.2, 0.27)  # side (sign of y) drawn at random
    grasp_yaw: tuple[float, float] = (-0.7, 0.7)  # closing axis vs world x (wide wrist turns slip)
    object_mass: float = 0.06
    target_x: tuple[float, float] = (0.45, 0.6)
    target_y: tuple[float, float] = (0.0, 0.15)  # on the side opposite the object
    gap_band_m: tuple[float, float] = (0.01, 0.10)
    expert_gap_m: float = 0.045
    min_start_gap_m: float = 0.14  # the object starts clearly not next to the target
    upright_deg: float = 30.0


@dataclass(frozen=True, kw_only=True)
class PlaceNextToState(TaskState):
    """The item (kind, start xy [m] and yaw, footprint half extents in its body x/y [m], height [m],
    the upright rule for lying capsules, its colour if it has one), the named target (kind, xy,
    footprint radius [m]) and the decoy target (kind, xy)."""

    kind: str
    object_xy: np.ndarray
    object_yaw: float
    foot_half: np.ndarray
    height: float
    lying_capsule: bool
    color: str | None
    target: str
    target_xy: np.ndarray
    target_radius: float
    decoy: str
    decoy_xy: np.ndarray
    support_z: float = TABLE_TOP_Z  # what the item rests on [m] (a later round: maybe not the table)


def _add_object(spec, kind: str, draw: Draw, c: PlaceNextToConfig, xy, yaw, exclude=()) -> dict:
    """Adds the graspable item; returns its footprint half extents (body x, y), height, upright rule."""
    if kind in ("corn", "carrot"):
        r_range, half_range = ((0.022, 0.025), (0.025, 0.033)) if kind == "corn" else ((0.02, 0.022), (0.03, 0.038))
        r, half = draw.uniform(r_range), draw.uniform(half_range)
        z, height, foot = r, 2 * r, (half + r, r)
    elif kind == "can":
        r, half = draw.uniform((0.022, 0.026)), draw.uniform((0.03, 0.036))
        z, height, foot = half, 2 * half, (r, r)
    else:
        hx, hy, hz = (draw.uniform(lo_hi) for lo_hi in ((0.021, 0.025), (0.022, 0.028), (0.02, 0.024)))
        z, height, foot = hz, 2 * hz, (hx, hy)
    body = spec.worldbody.add_body(name="object", pos=[*xy, TABLE_TOP_Z + z],
                                   quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    body.add_freejoint(name="object_free")
    kw = dict(mass=c.object_mass, friction=[1.0, 0.01, 0.001], condim=4, group=0)
    color = None
    if kind == "corn":
        body.add_geom(name="object", type=G.mjGEOM_CAPSULE, size=[r, half, 0], quat=[0.7071068, 0, 0.7071068, 0],
                      rgba=[0.96, 0.84, 0.2, 1], **kw)
        body.add_geom(name="object_husk", type=G.mjGEOM_BOX, size=[0.012, 0.6 * r, 0.6 * r], pos=[-half - r * 0.5, 0, 0],
                      rgba=[0.45, 0.65, 0.25, 1], mass=0.005, group=0, contype=0, conaffinity=0)
    elif kind == "carrot":
        body.add_geom(name="object", type=G.mjGEOM_CAPSULE, size=[r, half, 0], quat=[0.7071068, 0, 0.7071068, 0],
                      rgba=[0.95, 0.45, 0.08, 1], **kw)
        body.add_geom(name="object_leaves", type=G.mjGEOM_BOX, size=[0.014, 0.6 * r, 0.35 * r],
                      pos=[half + r + 0.01, 0, 0], rgba=[0.2, 0.6, 0.2, 1], mass=0.005, group=0,
                      contype=0, conaffinity=0)
    elif kind == "can":
        color = palette.pick(draw.rng, tuple(k for k in ("red", "blue", "green", "orange") if k not in exclude))[0]
        body.add_geom(name="object", type=G.mjGEOM_CYLINDER, size=[r, half, 0], rgba=palette.rgba(color), **kw)
        body.add_geom(name="object_lid", type=G.mjGEOM_CYLINDER, size=[r * 0.92, 0.0015, 0], pos=[0, 0, half],
                      rgba=[0.8, 0.8, 0.82, 1], group=0, contype=0, conaffinity=0, mass=0.001)
    else:
        color = palette.pick(draw.rng, tuple(k for k in palette.COLORS if k not in exclude))[0]
        body.add_geom(name="object", type=G.mjGEOM_BOX, size=[hx, hy, hz], rgba=palette.rgba(color), **kw)
    capsule = kind in ("corn", "carrot")
    return {"foot_half": np.array(foot), "height": height, "lying_capsule": capsule, "color": color}


def _add_target(spec, kind: str, name: str, xy, rgba) -> None:
    if kind == "bowl":
        add_bowl(spec, name, xy, rgba)
        return
    body = spec.worldbody.add_body(name=name, pos=[*xy, TABLE_TOP_Z])
    if kind == "plate":
        body.add_geom(name=f"{name}_plate", type=G.mjGEOM_CYLINDER, size=[0.07, 0.005, 0], pos=[0, 0, 0.005],
                      rgba=rgba, group=0)
        body.add_geom(type=G.mjGEOM_CYLINDER, size=[0.05, 0.0012, 0], pos=[0, 0, 0.0105],
                      rgba=[0.92, 0.92, 0.9, 1], group=1, contype=0, conaffinity=0)
    else:  # toy: a little figure (body, head, two ears)
        body.add_geom(name=f"{name}_body", type=G.mjGEOM_CYLINDER, size=[0.03, 0.022, 0], pos=[0, 0, 0.022],
                      rgba=rgba, group=0)
        body.add_geom(name=f"{name}_head", type=G.mjGEOM_SPHERE, size=[0.024, 0, 0], pos=[0, 0, 0.064],
                      rgba=rgba, group=0)
        for s in (-1, 1):
            body.add_geom(type=G.mjGEOM_SPHERE, size=[0.009, 0, 0], pos=[0, s * 0.017, 0.085],
                          rgba=rgba, group=0)


def rect_distance(p_xy, center_xy, yaw: float, half) -> float:
    """Distance [m] from a point to an oriented rectangle (0 inside)."""
    c, s = np.cos(yaw), np.sin(yaw)
    d = np.asarray(p_xy, float) - np.asarray(center_xy, float)
    local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    return float(np.linalg.norm(np.maximum(np.abs(local) - np.asarray(half), 0.0)))


class PlaceNextTo(Task, name="place_next_to", skill="pick_place", config=PlaceNextToConfig, state=PlaceNextToState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        kind = draw.choice(c.objects)
        target = draw.choice(c.targets)
        decoy = draw.choice(c.targets)
        target_color, decoy_color = palette.pick(draw.rng, c.target_colors, k=2)
        side = draw.sign()
        obj_xy = np.array([draw.uniform(c.object_x), side * draw.uniform(c.object_abs_y)])
        obj_yaw = draw.uniform(c.grasp_yaw) + (np.pi / 2 if kind in ("corn", "carrot") else 0.0)
        r_t = TARGET_RADIUS_M[target]
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        obj = _add_object(spec, kind, draw, c, obj_xy, obj_yaw, exclude=(target_color, decoy_color))
        best = -np.inf
        for _ in range(200):  # the object starts clearly not next to the target
            xy = np.array([draw.uniform(c.target_x), -side * draw.uniform(c.target_y)])
            gap = rect_distance(xy, obj_xy, obj_yaw, obj["foot_half"]) - r_t
            if gap > best:
                best, tgt_xy = gap, xy
            if gap >= c.min_start_gap_m:
                break
        # decoy: beyond the target, on the far side from the object, clear of the placing area
        r_d = TARGET_RADIUS_M[decoy]
        decoy_xy = np.array([draw.uniform((0.42, 0.62)), tgt_xy[1] - side * (r_t + r_d + draw.uniform((0.06, 0.1)))])
        _add_target(spec, target, "target", tgt_xy, palette.rgba(target_color))
        _add_target(spec, decoy, "decoy", decoy_xy, palette.rgba(decoy_color))

        state = PlaceNextToState(kind=kind, target=target, target_xy=tgt_xy, target_radius=r_t, decoy=decoy,
                                 decoy_xy=decoy_xy, object_xy=obj_xy, object_yaw=obj_yaw, **obj, distractors=())
        place_xy = self._place_xy(state)
        keep = [Keepout(*obj_xy, 0.11), Keepout(*tgt_xy, r_t + 0.05), Keepout(*decoy_xy, r_d + 0.04),
                Keepout(*place_xy, 0.1)]
        keep += segment_keepouts(obj_xy, place_xy, 0.08)
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors,
                                      exclude_colors=(target_color, decoy_color))
        state = dataclasses.replace(state, distractors=distractors)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        geoms = tuple(model.geom(n).id for n in ("object", "object_husk", "object_leaves", "object_lid")
                      if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) >= 0)
        return self.episode(
            seed, model, data, robot,
            instruction=c.instruction.format(object=kind, target_color=target_color, target=target),
            affordance_geom_ids=geoms,
            attributes={"object": kind, "target_color": target_color, "target": target},
            state=state,
        )

    def _place_xy(self, s: PlaceNextToState) -> np.ndarray:
        """Where the object's centre goes: beside the target, on the side facing the object."""
        d = s.object_xy - s.target_xy
        dirn = d / np.linalg.norm(d)
        c, sn = np.cos(s.object_yaw), np.sin(s.object_yaw)
        ext = abs(dirn @ [c, sn]) * s.foot_half[0] + abs(dirn @ [-sn, c]) * s.foot_half[1]
        return s.target_xy + dirn * (s.target_radius + self.config.expert_gap_m + ext)

    def skill_params(self, episode: Episode) -> dict:
        return {"mode": "place", "place_height_m": 0.012, "grasp_height_frac": 0.4}

    def replan_state(self, episode: Episode) -> PlaceNextToState:
        """The object where it lies now (the place spot is then on the target's side facing it)."""
        xy, yaw = body_xy_yaw(episode, "object")
        s = episode.state
        return dataclasses.replace(s, object_xy=xy, object_yaw=yaw, support_z=support_z(episode, "object", s.height / 2))

    def own_objects(self, episode: Episode) -> tuple:
        """The item (its kind is its category), the target it goes next to, the decoy target."""
        m, s = episode.model, episode.state
        return (scene_object("object", s.kind, "task_object", drawn_geoms(m, "object")),
                scene_object("target", s.target, "reference", drawn_geoms(m, "target")),
                scene_object("decoy", s.decoy, "distractor", drawn_geoms(m, "decoy")))

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        yaw = s.object_yaw + (np.pi / 2 if s.foot_half[0] > s.foot_half[1] else 0.0)
        geom = GraspGeometry(s.object_xy, yaw, s.height, s.support_z)
        p = PickPlaceParams.resolve(self.skill_params(episode))
        plan, trace = _pp.pick_place_plan(geom, np.zeros((0, 2)), self._place_xy(s), p,
                                          retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    subgoals = pick_place_subgoals(
        "object", rest_z=lambda task, ep: TABLE_TOP_Z + ep.state.height / 2,
        over_goal=lambda task, ep: task._placement(ep)[0] <= task.config.gap_band_m[1],
        placed=lambda task, ep: task._placed(ep))

    def _placement(self, episode: Episode) -> tuple[float, float, bool]:
        """The object's edge gap to the target [m], its tilt from upright [deg], and whether it is on the table."""
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("object").id
        pos, R = d.xpos[bid], d.xmat[bid].reshape(3, 3)
        yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        gap = rect_distance(s.target_xy, pos[:2], yaw, s.foot_half) - s.target_radius
        if s.lying_capsule:
            tilt = np.degrees(np.arcsin(min(1.0, abs(R[2, 0]))))  # long axis (body x) vs horizontal
        else:
            tilt = np.degrees(np.arccos(np.clip(R[2, 2], -1, 1)))
        return gap, tilt, bool(pos[2] < TABLE_TOP_Z + s.height + 0.02)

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
        start_gap = rect_distance(s.target_xy, s.object_xy, s.object_yaw, s.foot_half) - s.target_radius
        measure = float(np.clip((start_gap - gap) / max(start_gap - hi, 1e-6), 0, 1)) if gap > hi else float(in_band)
        return Outcome(
            success=bool(in_band and tilt <= c.upright_deg and released and on_table),
            measure=measure,
            details={"edge_gap_m": round(gap, 4), "tilt_deg": round(float(tilt), 2), "released": released},
        )


TASK = PlaceNextTo
