"""Pick and place (or insert): grasp the object in the affordance box, carry it, release it at the
trace's end.

Contract between the 2D answer and 3D (the expert's `trace_world` follows it, see
`pick_place_plan`):

- **Box** -> the object. Its depth points above the surrounding support (`LiftResult.support_z`)
  give the object height `h` (95th percentile), its top-face centre (grasp x, y) and the grasp yaw
  (fingers close across the short side of the top face's min-area rectangle; a square-ish top is
  grasped at the equivalent yaw nearest the home wrist: wide wrist turns make the weak grip slip).
- **Grasp height**: TCP at ``support + grasp_height_frac * h`` (at least `min_grasp_height_m`), or, with
  `grasp_from_top_m` set, ``support + h - grasp_from_top_m``; ``grasp_offset = z_tcp - support``.
- **First trace point**: the TCP at the grasp; only the box is used for it (the trace may start
  anywhere on the object).
- **Last trace point**: the TCP at release, on the plane
  ``z = support + place_height_m + grasp_offset`` (`place_height_m` = height of the object's bottom
  at release above the pick support, a task constant: a few mm for a table, above the rim for a
  bowl, the seated bottom height for an insertion).
- **Intermediate trace points**: via points of the carry, on the plane
  ``z = support + carry_height_m``.

Plan: above grasp -> grasp (open) -> close (the opening command ramps to shut over `close_ramp_s`, then
squeezes `close_time`) -> lift to carry height -> via points -> above the release -> (mode "insert":
hover `insert_hover_m` above, then a slow straight descent at `insert_speed`) down to the release -> open
-> lift -> retreat out of the camera's view. From the descent to the grasp until the release opens the
arm holds its posture (`Waypoint.hold_posture`; CLOSE_NOTE): the same for every policy.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat, wrap_yaw
from sim2d3d.lift.depth import LiftResult, trace_points_world
from sim2d3d.lift.object_estimate import REFINED_TOP_FRACTION, ObjectInBox, estimate_object_in_box
from sim2d3d.skills import insert
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.results import Failure

OPEN, CLOSED = 1.0, 0.0
MODES = ("place", "insert")
SQUARE_ASPECT = 1.25  # top faces closer to square than this are grasped at the yaw nearest home


@dataclass(frozen=True)
class PickPlaceParams(SkillParams):
    """Motion parameters (heights above the pick support [m], speeds [m/s], times [s])."""

    mode: str = "place"  # one of MODES
    carry_height_m: float = 0.15  # TCP height of the carry above the support
    place_height_m: float = 0.012  # object bottom at release, above the support
    grasp_height_frac: float = 0.5  # TCP at this fraction of the object height ...
    grasp_from_top_m: float | None = None  # ... or, when set, this far below the object's top
    min_grasp_height_m: float = 0.013  # fingertips clear the support
    approach_m: float = 0.08  # above the grasp before descending
    insert_hover_m: float = 0.04  # mode "insert": start of the slow descent above the release
    insert_speed: float = 0.025
    move_speed: float = 0.35
    carry_speed: float = 0.2
    lift_speed: float = 0.06  # off the support with the object: slow, the grip is weak
    descend_speed: float = 0.12
    close_ramp_s: float = 0.4  # the fingers' opening command moves from open to shut over this time [s] ...
    close_time: float = 0.2  # ... then holds shut this long, the squeeze before the lift [s] (CLOSE_NOTE)
    release_time: float = 0.4
    min_object_height_m: float = 0.006  # box depth points this far above the support are the object
    fallback_support_z_m: float = 0.0  # support when the lift sees none around the box: the table
    insert_stop_force_n: float = 2.5  # refined "insert": the descent stops on this hand force [N] ...
    insert_search_radius_m: float = 0.045  # ... and searches for the opening on a spiral this wide [m] (>= 0;
    # see INSERT_SEARCH_NOTE)
    release_yaw_period_deg: float = 0.0  # > 0: the wrist turns over the release to the yaw nearest the grasp's
    # that is `release_yaw_deg` modulo this (a square peg's hole: 90), a task constant; 0 keeps the grasp's yaw
    release_yaw_deg: float = 0.0
    top_fraction: float = 0.75  # the top face: the box's object points above this fraction of its height (a
    # tall object's sides facing the camera within the rest pull the grasp centre towards it)
    compliant_radius_m: float = 0.0  # mode "insert": > 0, the descent is contact-guarded and searches a fine spiral
    # this wide [m] for the hole (skills.insert: a tight hole); 0: straight (refined's own search takes precedence)
    insert_guard_clear_m: float = 0.02  # refined "insert": the guarded descent starts this much above the hover
    # [m] (>= 0): a peg slips up to ~1.5 cm lower in the weak grip while carried, and a contact before the
    # F/T sensor's tare (execute.contact.TARE_STEP) goes unseen

    positive = ("insert_speed", "move_speed", "carry_speed", "descend_speed", "lift_speed", "insert_stop_force_n",
                "close_ramp_s")
    non_negative = ("insert_search_radius_m", "insert_guard_clear_m", "release_yaw_period_deg", "compliant_radius_m")

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"mode {self.mode!r} not one of {MODES}")
        if not 0.0 < self.grasp_height_frac < 1.0:
            raise ValueError("grasp_height_frac must be in (0, 1)")
        if not 0.0 < self.top_fraction < 1.0:
            raise ValueError("top_fraction must be in (0, 1)")
        if self.carry_height_m <= self.min_grasp_height_m:
            raise ValueError("carry_height_m must exceed min_grasp_height_m")
        for k in self.non_negative:
            if not getattr(self, k) >= 0:
                raise ValueError(f"PickPlaceParams.{k} must be >= 0, got {getattr(self, k)}")
        super().__post_init__()


INSERT_SEARCH_NOTE = """Why the refined insertion searches 4.5 cm: the lifted endpoint is where the answer's last trace
pixel's ray meets the release plane, so its xy error is the answer's pixel error seen from the camera:
at the suite's camera (1.45 m from the board, ~41 deg down, f = 492 px at 640 px) one pixel is ~2.8 mm
on the table across the view and ~3.8 mm along it (the oblique view stretches it). Gaussian noise of
10 px per axis thus puts the release a mean 4.2 cm (90th percentile 7.2 cm) from the slot. The search
is bounded by the horizon before it is by that error: a probe (lift, shift, guarded descent) takes ~0.42 s,
and the ~17 s a 30 s horizon leaves after the ~8 s pick and carry (less the 5 s SEARCH_RESERVE_S) hold
~40 of them: spaced as execute.contact.SEARCH_PATTERN (7 mm in the first centimetre, 13 mm beyond; see
SEARCH_PATTERN_NOTE) they reach 4.5 cm (40 probes), uniformly 7 mm apart only ~2.5 cm.
Measured on dev seeds (3000:3010, 7000:7020, 10 px), uniform spacing: 2 cm at 5 mm 6-7/30, 3-5 cm at 10 mm 8-12/30,
4 cm at 7 mm 9/30; at 0 px 10 mm missed a tilted peg's narrow window (16/20 on 7000:7020), 7 mm 19/20 (seed 7017
fails in the earlier refined mode too: the peg falls over); the dense centre keeps 7 mm there (0 px: 10/10 on
3000:3010, 19/20 on 7000:7020)."""


CLOSE_NOTE = """Why the arm holds its posture from the descent to the release, and the fingers close on a ramp
(issue 25, the grip slip). The IK's posture task pulls the arm's one redundant DOF towards home dead-beat
(mink's gain 1), so wherever the redundancy is off home the QP swings it back at up to the joint velocity
limits. The arm cannot follow: on pick_up_block's dev seed 5005 joints 1 and 3 counter-rotated at ~0.5 rad/s
with their actuators at the +-87 N m limit (joints 5 and 7 at +-12 N m) for ~3 s during the descent and the
close, the TCP stood 10 mm off the grasp along the pads when they closed (18 mm later) and the hand was
tilted: each pad touched the 3.2 cm cube with one contact at its upper or lower edge (+-8-9 mm), often none,
with single-step normal forces of 4-7 N instead of a steady ~0.8 N; the gap chattered between 31.8 and 33.5 mm
and the cube walked 3 cm along the pads out of the grip in 0.6 s, then the fingers shut on nothing. With
`Waypoint.hold_posture` (each step's posture target is the IK's present configuration: no pull, the
redundancy stays) the TCP stays within 0.1 mm of the grasp, each pad keeps 2-4 contacts at ~0.8 N and the
cube lifts. Holding it only through the lift moved the swing into the carry (a block flung out as the
target jumped back to home: dev seed 5002 of put_block_in_bowl_and_open_drawer), so it lasts until the
object is let go; the home target comes back with the empty hand. The close ramps the opening command
over `close_ramp_s` (the fingers meet the object at ~10 cm/s instead of ~20 cm/s) and then squeezes
`close_time` before the lift (0.4 + 0.2 s: the 0.6 s of the step close before); a 0.8 s ramp alone
(without the posture hold) did not save seed 5005."""


@dataclass(frozen=True)
class GraspGeometry:
    """Object seen from above: top centre (x, y) [m], grasp yaw [rad], height [m], support z [m]."""

    center_xy: np.ndarray
    yaw: float
    height: float
    support_z: float


def grasp_offset(height: float, p: PickPlaceParams) -> float:
    """TCP height above the support at the grasp [m]."""
    z = height * p.grasp_height_frac if p.grasp_from_top_m is None else height - p.grasp_from_top_m
    return float(max(z, p.min_grasp_height_m))


def hold_posture(plan, start: int, stop: int) -> Plan:
    """`plan` with waypoints start..stop-1 holding the arm's posture (`Waypoint.hold_posture`): from the descent
    to the grasp until the object is let go the IK's redundancy does not swing (CLOSE_NOTE)."""
    return tuple(w._replace(hold_posture=start <= k < stop) for k, w in enumerate(plan))


def close_waypoint(grasp: np.ndarray, q: np.ndarray, p: PickPlaceParams) -> Waypoint:
    """The close at the grasp pose: the opening command ramps from open to shut over `close_ramp_s` (the
    fingers meet the object slowly), then holds shut `close_time` (the squeeze before the lift)."""
    return Waypoint(grasp, q, CLOSED, p.descend_speed, p.close_time, gripper_ramp_s=p.close_ramp_s)


def pick_place_plan(geom: GraspGeometry, via_xy, release_xy, p: PickPlaceParams, *,
                    retreat_world, guarded: bool = False, release_yaw: float | None = None) -> tuple[Plan, np.ndarray]:
    """Plan (ending at `retreat_world` [m]) and the TCP polyline the trace shows: [grasp, via points
    at carry height, release]. `guarded` (mode "insert"): the insertion is contact-terminated with
    a spiral search for the opening (`insert_stop_force_n`, `insert_search_radius_m`), from a hover
    `insert_guard_clear_m` higher (`compliant_radius_m` > 0: a fine search in every mode, skills.insert).
    `release_yaw` [rad]: the wrist turns to it over the release (a peg lined up with its hole); None keeps
    the grasp's."""
    q = top_down_quat(wrap_yaw(geom.yaw))
    g = wrap_yaw(geom.yaw)
    r = g if release_yaw is None else wrap_yaw(release_yaw, g)  # the gripper's turn nearest the grasp's
    q_rel = q if release_yaw is None else top_down_quat(r)
    s = geom.support_z
    off = grasp_offset(geom.height, p)
    gx, gy = (float(v) for v in geom.center_xy)
    rx, ry = (float(v) for v in release_xy)
    z_grasp, z_carry = s + off, s + p.carry_height_m
    z_release = s + p.place_height_m + off
    z_above = max(s + geom.height + p.approach_m, z_grasp + p.approach_m)
    grasp = np.array([gx, gy, z_grasp])
    release = np.array([rx, ry, z_release])
    vias = [np.array([x, y, z_carry]) for x, y in np.asarray(via_xy, float).reshape(-1, 2)]
    plan = [
        Waypoint(np.array([gx, gy, z_above]), q, OPEN, p.move_speed, 0.0),
        Waypoint(grasp, q, OPEN, p.descend_speed, 0.3),
        close_waypoint(grasp, q, p),
        Waypoint(np.array([gx, gy, z_carry]), q, CLOSED, p.lift_speed, 0.0),
    ]
    if release_yaw is None:
        plan += [Waypoint(v, q, CLOSED, p.carry_speed, 0.0) for v in vias]
    else:  # the wrist turns in step with the carry's travel (a turn on the spot at full rate flings a held peg)
        legs = np.linalg.norm(np.diff(np.array([[gx, gy], *(v[:2] for v in vias), [rx, ry]]), axis=0), axis=1)
        share = np.cumsum(legs) / max(float(legs.sum()), 1e-9)
        plan += [Waypoint(v, top_down_quat(g + (r - g) * f), CLOSED, p.carry_speed, 0.0) for v, f in zip(vias, share)]
    plan.append(Waypoint(np.array([rx, ry, z_carry]), q_rel, CLOSED, p.carry_speed, 0.2))
    if p.mode == "insert":
        plan += insert.descent(release, q_rel, z_carry, p, guarded, CLOSED)
    else:
        plan.append(Waypoint(release, q_rel, CLOSED, p.descend_speed, 0.2))
    plan.append(Waypoint(release, q_rel, OPEN, p.descend_speed, p.release_time))
    plan.append(Waypoint(np.array([rx, ry, z_carry]), q_rel, OPEN, p.descend_speed, 0.0))
    plan.append(retreat(retreat_world, q_rel, OPEN, p.move_speed))
    trace = np.vstack([grasp, np.array([gx, gy, z_carry]), *vias, np.array([rx, ry, z_carry]), release])
    return hold_posture(plan, 1, len(plan) - 2), trace  # from the descent to the grasp to the release's opening


def release_yaw_for(grasp_yaw: float, p: PickPlaceParams) -> float | None:
    """The wrist's yaw over the release [rad]: the one nearest `grasp_yaw` that is `release_yaw_deg` modulo
    `release_yaw_period_deg` (a peg grasped across its flats turns with the wrist, so it lines up with a
    hole of that symmetry); None when the period is 0 (the grasp's yaw is kept)."""
    if p.release_yaw_period_deg <= 0:
        return None
    period, target = np.radians(p.release_yaw_period_deg), np.radians(p.release_yaw_deg)
    return float(target + period * np.round((grasp_yaw - target) / period))


def grasp_geometry(obj: ObjectInBox) -> GraspGeometry:
    """Top centre and grasp yaw of the object found in the box (fingers across the short side of the
    top face's min-area rectangle; a square-ish top at the yaw nearest the home wrist)."""
    xy = obj.footprint_xy
    (cx, cy), (w, h), ang = cv2.minAreaRect((xy * 1000.0).astype(np.float32))
    # minAreaRect's side `w` lies along `ang` (deg); fingers close across the shorter side
    yaw = np.radians(ang) if w <= h else np.radians(ang) + np.pi / 2
    if max(w, h) < SQUARE_ASPECT * min(w, h):  # square-ish top: any side will do, turn the wrist least
        yaw = float(np.radians(ang)) % (np.pi / 2)
        yaw = yaw - np.pi / 2 if yaw > np.pi / 4 else yaw
    center = np.array([cx, cy]) / 1000.0
    if obj.from_top_face:  # the mean of the top face is steadier than the rectangle's centre
        center = 0.5 * center + 0.5 * obj.centre_xy
    return GraspGeometry(center, wrap_yaw(float(yaw)), obj.height, obj.support_z)


TOP_PATCH_LINK_M = 0.03
"""The top face of a picked object is one patch: its points link within this [m] (the depth points
are ~2-4 mm apart on it; a cup's rim, seen as arcs, links at 2.5 cm, not at 1.5); stray points farther
off are something behind it (`estimate_object_in_box`)."""


class PickPlaceSkill(Skill):
    name = "pick_place"
    params_class = PickPlaceParams
    refine_box_min_height_m = 0.006  # the object above the table

    def plan_refined(self, lift: LiftResult, p: PickPlaceParams, robot) -> SkillPlan:
        """`execution.assist=refined`: the box is already snapped (lift.refine); an insertion is guarded
        and searches for the opening around the answer's release point."""
        return self.plan_with(lift, p, robot, guarded=p.mode == "insert", top_fraction=REFINED_TOP_FRACTION)

    def plan_with(self, lift: LiftResult, p: PickPlaceParams, robot, guarded: bool = False,
                  top_fraction: float | None = None) -> SkillPlan:
        obj = estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m, min_height_m=p.min_object_height_m,
                                     top_fraction=p.top_fraction if top_fraction is None else top_fraction,
                                     top_cluster_m=TOP_PATCH_LINK_M, object_cluster_m=TOP_PATCH_LINK_M)
        flags = obj.flags
        if not obj.found:
            return SkillPlan.failed(Failure.INVALID_OUTPUT, flags)
        geom = grasp_geometry(obj)
        off = grasp_offset(geom.height, p)
        release = trace_points_world(lift, geom.support_z + p.place_height_m + off)[-1]
        vias = trace_points_world(lift, geom.support_z + p.carry_height_m)[1:-1]
        if not (np.all(np.isfinite(release)) and np.all(np.isfinite(vias))):
            return SkillPlan.failed(Failure.UNREACHABLE, (*flags, "ray_misses_plane"))
        plan, world = pick_place_plan(geom, vias[:, :2], release[:2], p, retreat_world=robot.retreat_position,
                                      guarded=guarded, release_yaw=release_yaw_for(geom.yaw, p))
        return SkillPlan(plan, world, (*flags, *(("guarded_insert",) if guarded else ())), Failure.NONE)


register(PickPlaceSkill())
