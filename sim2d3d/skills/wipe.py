"""Wipe: grasp the wiper at the affordance box, then drag it along the trace in table contact."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat
from sim2d3d.lift.depth import LiftResult, trace_points_world
from sim2d3d.lift.object_estimate import ObjectInBox, estimate_object_in_box
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.results import Failure

OPEN, CLOSED = 1.0, 0.0


@dataclass(frozen=True)
class WipeGeometry:
    """Where and how to hold the wiper: grasp centre (x, y) [m], yaw [rad], height [m], table z."""

    grasp_xy: np.ndarray
    yaw: float
    object_height: float
    support_z: float


@dataclass(frozen=True)
class WipeParams(SkillParams):
    """Motion parameters of the wipe skill (speeds [m/s], distances [m], times [s])."""

    approach_height: float = 0.10
    press_depth: float = 0.004
    move_speed: float = 0.5
    descend_speed: float = 0.2
    wipe_speed: float = 0.15
    close_time: float = 0.6
    release_time: float = 0.3
    default_height: float = 0.035
    fallback_support_z_m: float = 0.0  # support when the lift sees none around the box: the table

    positive = ("move_speed", "descend_speed", "wipe_speed")


def wipe_plan(geom: WipeGeometry, path_xy: np.ndarray, p: WipeParams = WipeParams(), *,
              retreat_world) -> tuple[Plan, np.ndarray]:
    """Plan: above grasp, descend, close, press, follow `path_xy` (N, 2) in contact, release, lift,
    retreat to `retreat_world` [m].

    Returns the plan and the TCP polyline (grasp + path at grasp height) the trace shows.
    """
    q = top_down_quat(geom.yaw)
    z_grasp = geom.support_z + geom.object_height / 2
    z_contact = z_grasp - p.press_depth
    gx, gy = (float(v) for v in geom.grasp_xy)
    above = np.array([gx, gy, geom.support_z + geom.object_height + p.approach_height])
    plan = [
        Waypoint(above, q, OPEN, p.move_speed, 0.0),
        Waypoint(np.array([gx, gy, z_grasp]), q, OPEN, p.descend_speed, 0.1),
        Waypoint(np.array([gx, gy, z_grasp]), q, CLOSED, p.descend_speed, p.close_time),
        Waypoint(np.array([gx, gy, z_contact]), q, CLOSED, p.descend_speed, 0.0),
    ]
    for x, y in np.asarray(path_xy, float).reshape(-1, 2):
        plan.append(Waypoint(np.array([x, y, z_contact]), q, CLOSED, p.wipe_speed, 0.0))
    last = plan[-1].position
    plan.append(Waypoint(last.copy(), q, OPEN, p.wipe_speed, p.release_time))
    plan.append(Waypoint(last + np.array([0, 0, p.approach_height]), q, OPEN, p.move_speed, 0.0))
    plan.append(retreat(retreat_world, q, OPEN, p.move_speed))
    trace = np.vstack([[gx, gy, z_grasp], np.column_stack([np.asarray(path_xy).reshape(-1, 2), np.full(len(path_xy), z_grasp)])])
    return tuple(plan), trace


@dataclass(frozen=True)
class StrokeParams(SkillParams):
    """How `stroke_plan` wipes known strokes with the weakly held wiper (distances [m], speeds [m/s])."""

    carry_lift_m: float = 0.03  # the wiper above the table while carried to the first stroke
    step_lift_m: float = 0.01  # ... and while stepping sideways to the next stroke
    press_m: float = 0.002  # TCP below the grasp height at the first stroke's start
    press_ramp_m: float = 0.004  # further descent spread over the strokes' length
    floor_m: float = 0.0105  # lowest TCP over the support: the fingers reach 9 mm below it
    carry_speed: float = 0.3  # moving over to a stroke's start, lifted
    set_down_speed: float = 0.02  # the last centimetre down to a stroke's start
    step_speed: float = 0.1  # lifting off a stroke's end

    positive = ("carry_lift_m", "step_lift_m", "floor_m", "carry_speed", "set_down_speed", "step_speed")

    def __post_init__(self):
        super().__post_init__()
        for k in ("press_m", "press_ramp_m"):
            if not getattr(self, k) >= 0:
                raise ValueError(f"StrokeParams.{k} must be >= 0, got {getattr(self, k)}")


def stroke_heights(strokes: np.ndarray, z_start: float, z_end: float) -> np.ndarray:
    """TCP z (K, 2) at each stroke's start and end: from `z_start` down to `z_end` linearly in the
    length wiped so far (`strokes`: (K, 2, 2) start/end xy [m])."""
    lengths = np.linalg.norm(strokes[:, 1] - strokes[:, 0], axis=1)
    done = np.concatenate([[0.0], np.cumsum(lengths)])
    share = done / max(float(done[-1]), 1e-9)
    z = z_start + (z_end - z_start) * share
    return np.column_stack([z[:-1], z[1:]])


def stroke_plan(geom: WipeGeometry, strokes, p: WipeParams = WipeParams(), s: StrokeParams = StrokeParams(), *,
                retreat_world) -> tuple[Plan, np.ndarray]:
    """Plan for wiping known straight `strokes` (K, 2, 2) (start, end xy [m]) with the wiper at `geom`:
    grasp, carry it lifted to the first stroke, set it down, wipe each stroke in contact, lifting it
    for the step to the next, release, lift, retreat to `retreat_world` [m].

    Why not `wipe_plan`'s one polyline at a fixed press: the gripper holds the wiper by friction
    alone (~2 N), so a press held by position relaxes as soon as the wiper moves (the pads slip, the
    wiper rides up in them and touches the table only part of the time), and a drag along the pads'
    faces slides it along the grip by centimetres. Here the wiper is never dragged off the strokes or
    between them, and the TCP descends steadily along the strokes (`press_ramp_m`, down to `floor_m`
    over the support), so the pads keep sliding down the wiper and their friction keeps it on the
    table. Returns the plan and the TCP polyline the trace shows: the same as `wipe_plan`'s for the
    path of the strokes' ends (grasp + each start and end, at grasp height).
    """
    strokes = np.asarray(strokes, float).reshape(-1, 2, 2)
    q = top_down_quat(geom.yaw)
    z_grasp = geom.support_z + geom.object_height / 2
    floor = geom.support_z + s.floor_m
    z0 = max(z_grasp - s.press_m, floor)
    heights = stroke_heights(strokes, z0, max(z0 - s.press_ramp_m, floor))
    gx, gy = (float(v) for v in geom.grasp_xy)
    carry = z_grasp + s.carry_lift_m
    plan = [
        Waypoint(np.array([gx, gy, geom.support_z + geom.object_height + p.approach_height]), q, OPEN, p.move_speed, 0.0),
        Waypoint(np.array([gx, gy, z_grasp]), q, OPEN, p.descend_speed, 0.1),
        Waypoint(np.array([gx, gy, z_grasp]), q, CLOSED, p.descend_speed, p.close_time),
        Waypoint(np.array([gx, gy, carry]), q, CLOSED, p.descend_speed, 0.0),
    ]
    for k, ((a, b), (za, zb)) in enumerate(zip(strokes, heights)):
        plan.append(Waypoint(np.array([*a, carry if k == 0 else za + s.step_lift_m]), q, CLOSED, s.carry_speed, 0.0))
        if k == 0:  # down from the carry height to where the wiper touches
            plan.append(Waypoint(np.array([*a, z_grasp]), q, CLOSED, p.descend_speed, 0.0))
        plan.append(Waypoint(np.array([*a, za]), q, CLOSED, s.set_down_speed, 0.0))
        plan.append(Waypoint(np.array([*b, zb]), q, CLOSED, p.wipe_speed, 0.0))
        if k < len(strokes) - 1:
            plan.append(Waypoint(np.array([*b, zb + s.step_lift_m]), q, CLOSED, s.step_speed, 0.0))
    last = plan[-1].position
    plan.append(Waypoint(last.copy(), q, OPEN, p.wipe_speed, p.release_time))
    plan.append(Waypoint(last + np.array([0, 0, p.approach_height]), q, OPEN, p.move_speed, 0.0))
    plan.append(retreat(retreat_world, q, OPEN, p.move_speed))
    ends = strokes.reshape(-1, 2)
    trace = np.vstack([[gx, gy, z_grasp], np.column_stack([ends, np.full(len(ends), z_grasp)])])
    return tuple(plan), trace


def stroke_path(stain, towel_size, yaw: float, start_xy) -> np.ndarray:
    """Boustrophedon strokes along x that cover the stain's bounding box (`stain`: a `tasks.spill.SpillShape`,
    its `center_xy` and `semi_axes`) with the towel footprint (full size x, y [m], its long side along y
    turned by `yaw` [rad], small): (2K, 2) xy [m], each stroke's start then end (`stroke_plan` wipes them),
    beginning at the end nearest `start_xy`."""
    hx, hy = towel_size[0] / 2, towel_size[1] / 2
    hy_eff = hy * np.cos(yaw) - hx * abs(np.sin(yaw))  # footprint half-width along y when yawed
    cx, cy = stain.center_xy
    ax, ay = stain.semi_axes
    inset = 0.7 * hy_eff  # strokes overlap: the outer ones reach 0.3 hy_eff past the stain edge
    n = min(4, max(1, int(np.ceil((2 * ay - 2 * inset) / (2 * inset))) + 1))
    ys = [cy] if n == 1 else np.linspace(cy - ay + inset, cy + ay - inset, n)
    if start_xy[1] > cy:  # begin with the stroke nearest the towel
        ys = ys[::-1]
    x0, x1 = cx - ax, cx + ax
    if abs(start_xy[0] - x1) < abs(start_xy[0] - x0):
        x0, x1 = x1, x0
    pts = []
    for k, y in enumerate(ys):
        a, b = (x0, x1) if k % 2 == 0 else (x1, x0)
        pts += [(a, y), (b, y)]
    return np.asarray(pts)


def wipe_geometry(obj: ObjectInBox) -> tuple[WipeGeometry | None, list[str]]:
    """Grasp centre, yaw (fingers across the footprint's long side) and height of the object in the box."""
    flags = list(obj.flags)
    if not obj.found:
        return None, flags
    evals, major = obj.axes_var, obj.axes_xy[:, 1]
    yaw = float(np.arctan2(major[1], major[0]) - np.pi / 2)  # fingers close across the long side
    yaw = (yaw + np.pi / 2) % np.pi - np.pi / 2  # a parallel gripper is symmetric under yaw + pi
    if evals[1] < 1.3 * max(evals[0], 1e-12):
        flags.append("yaw_ambiguous")
        yaw = 0.0
    return WipeGeometry(obj.centre_xy, yaw, obj.height, obj.support_z), flags


class WipeSkill(Skill):
    name = "wipe"
    params_class = WipeParams
    refine_box_min_height_m = 0.006  # the object above the table

    def flags_without_trace(self, lift: LiftResult, p: WipeParams) -> tuple[str, ...]:
        """What the box shows (support, object) is reported with a too-short trace."""
        return tuple(wipe_geometry(estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m))[1])

    def plan_with(self, lift: LiftResult, p: WipeParams, robot) -> SkillPlan:
        obj = estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m)
        geom, flags = wipe_geometry(obj)
        if geom is None:  # nothing graspable in the box: aim at the box centre on the table
            geom = WipeGeometry(np.full(2, np.nan), 0.0, p.default_height, obj.support_z)
        z_grasp = geom.support_z + geom.object_height / 2
        path = trace_points_world(lift, z_grasp)
        if np.isnan(geom.grasp_xy).any():
            geom = WipeGeometry(path[0, :2], geom.yaw, geom.object_height, geom.support_z)
        path_xy = path[1:, :2]
        if not np.all(np.isfinite(path_xy)) or not np.all(np.isfinite(geom.grasp_xy)):
            return SkillPlan.failed(Failure.UNREACHABLE, (*flags, "ray_misses_table"))
        plan, world = wipe_plan(geom, path_xy, p, retreat_world=robot.retreat_position)
        return SkillPlan(plan, world, tuple(flags), Failure.NONE)


register(WipeSkill())
