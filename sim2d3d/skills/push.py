"""Push: the closed gripper pushes the object in the box along the trace, through its centre.

Trace contract (what the expert draws and this skill inverts):

- every key point is a TCP position on the horizontal *pushing plane*
  ``z = support_z + push_height_m`` (support_z: the table height the lift measures around the box),
  so the skill lifts the trace by intersecting its rays with that plane;
- the first point is where the TCP starts acting: behind the object, on the side away from the
  goal; the last point is where the TCP stops, touching the object's back face when the object
  has arrived; the points in between lie on the straight pushing line.

The skill re-derives the start from the box, so a loosely drawn start still pushes through the
object's centre: it estimates the object's centre and footprint from the depth points inside the
box, takes the push direction from that centre to the trace's last point, starts
``extent + finger half-thickness + clearance`` behind the centre and pushes until the TCP reaches
the last point. The fingers' wide side (closing axis) faces the object, so a yawed block turns
flat against them instead of spinning away. With `execution.assist=refined` the box is first snapped
to the block the depth shows (lift.refine), so the centre and the start behind it come from the
block's top face (above 90 % of its height, as a refined grasp: not the upper side wall the camera
sees), not from the part of it a noisy box covers; the target (the trace's last point) stays the model's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat, wrap_yaw
from sim2d3d.lift.depth import LiftResult, trace_points_world
from sim2d3d.lift.object_estimate import REFINED_TOP_FRACTION, estimate_object_in_box
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.results import Failure

CLOSED = 0.0


@dataclass(frozen=True)
class PushParams(SkillParams):
    """Motion parameters of the push skill (distances [m], speeds [m/s], times [s])."""

    push_height_m: float = 0.02  # TCP above the support while pushing (fingertips ~9 mm lower)
    finger_half_thickness_m: float = 0.0105  # closed fingers, along the push direction
    clearance_m: float = 0.025  # gap between fingers and object at the start of the push
    approach_clearance_m: float = 0.06  # above the object's top when moving over to the start
    min_travel_m: float = 0.02  # a trace moving less than this pushes nothing
    push_speed: float = 0.06
    descend_speed: float = 0.15
    move_speed: float = 0.4
    back_off_m: float = 0.03  # retreat along -push before lifting, so the fingers don't drag it
    default_half_extent_m: float = 0.025
    fallback_support_z_m: float = 0.0  # support when the lift sees none around the box: the table

    positive = ("push_height_m", "finger_half_thickness_m", "push_speed", "descend_speed", "move_speed")


def push_yaw(direction_xy) -> float:
    """Gripper yaw whose closing axis (the fingers' wide side) is perpendicular to the push."""
    d = np.asarray(direction_xy, float)
    return wrap_yaw(float(np.arctan2(d[1], d[0])) + np.pi / 2)


def push_start_xy(centre_xy, direction_xy, half_extent_m: float, p: PushParams) -> np.ndarray:
    """TCP start of a push through the object's centre along the unit `direction_xy`: behind the
    face of half extent `half_extent_m` [m], by the fingers' half thickness and the clearance."""
    return centre_xy - direction_xy * (half_extent_m + p.finger_half_thickness_m + p.clearance_m)


def push_stop_xy(target_xy, direction_xy, half_extent_m: float, p: PushParams) -> np.ndarray:
    """TCP stop of a push that leaves the object's centre on `target_xy`: fingers on its back face."""
    return target_xy - direction_xy * (half_extent_m + p.finger_half_thickness_m)


def push_plan(
    start_xy, end_xy, object_top_z: float, support_z: float, p: PushParams = PushParams(), *, retreat_world
) -> tuple[Plan, np.ndarray]:
    """Plan: over the start, down to the pushing plane, push to the end, back off, lift, retreat
    to `retreat_world` [m]. Returns the plan and the TCP polyline the trace shows (start -> end on
    the pushing plane).
    """
    s, e = np.asarray(start_xy, float), np.asarray(end_xy, float)
    d = (e - s) / max(float(np.linalg.norm(e - s)), 1e-9)
    q = top_down_quat(push_yaw(d))
    z = support_z + p.push_height_m
    z_over = max(object_top_z, z) + p.approach_clearance_m
    back = e - d * p.back_off_m
    plan = (
        Waypoint(np.array([*s, z_over]), q, CLOSED, p.move_speed, 0.0),
        Waypoint(np.array([*s, z]), q, CLOSED, p.descend_speed, 0.1),
        Waypoint(np.array([*e, z]), q, CLOSED, p.push_speed, 0.2),
        Waypoint(np.array([*back, z]), q, CLOSED, p.descend_speed, 0.0),
        Waypoint(np.array([*back, z_over]), q, CLOSED, p.move_speed, 0.0),
        retreat(retreat_world, q, CLOSED, p.move_speed),
    )
    return plan, np.array([[*s, z], [*e, z]])


def half_extent_along(axes_var: np.ndarray, axes_xy: np.ndarray, d: np.ndarray) -> float:
    """Half size of the face pushed along d: a uniform box side a has variance a^2/12 along it.

    `axes_var`, `axes_xy`: the footprint's principal variances and axes (`ObjectInBox`).
    """
    k = int(np.argmax(np.abs(axes_xy.T @ d)))
    return float(np.sqrt(3.0 * max(axes_var[k], 0.0)))


class PushSkill(Skill):
    name = "push"
    params_class = PushParams
    refine_box_min_height_m = 0.006  # the object above the table

    def plan_refined(self, lift: LiftResult, p: PushParams, robot) -> SkillPlan:
        """`execution.assist=refined`: the box is already snapped (lift.refine); the centre and the face
        pushed come from the top face alone, as a refined grasp's (not the upper side wall the camera sees)."""
        return self.plan_with(lift, p, robot, top_fraction=REFINED_TOP_FRACTION)

    def plan_with(self, lift: LiftResult, p: PushParams, robot, top_fraction: float = 0.75) -> SkillPlan:
        obj = estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m, top_fraction=top_fraction)
        support = obj.support_z
        path = trace_points_world(lift, support + p.push_height_m)
        first, last = path[0, :2], path[-1, :2]
        if not (np.all(np.isfinite(first)) and np.all(np.isfinite(last))):
            return SkillPlan.failed(Failure.UNREACHABLE, ("ray_misses_table",))
        flags = list(obj.flags)
        if not obj.found:  # nothing seen in the box: push along the trace as drawn
            center, top_z, half = first + 0.0, support + 0.05, p.default_half_extent_m
            d = last - first
        else:
            center, top_z = obj.centre_xy, obj.top_z
            d = last - center
        travel = float(np.linalg.norm(last - first))
        if travel < p.min_travel_m or np.linalg.norm(d) < 1e-6:
            flags.append("trace_no_motion")  # hover over the start and leave: nothing is pushed
            q = top_down_quat(0.0)
            z_over = top_z + p.approach_clearance_m
            plan = (Waypoint(np.array([*first, z_over]), q, CLOSED, p.move_speed, 0.2),
                    retreat(robot.retreat_position, q, CLOSED, p.move_speed))
            return SkillPlan(plan, np.array([[*first, z_over]]), tuple(flags), Failure.NONE)
        d = d / np.linalg.norm(d)
        if obj.found:
            half = half_extent_along(obj.axes_var, obj.axes_xy, d)
            if np.dot(last - first, d) <= 0:
                flags.append("trace_against_push")
        start = push_start_xy(center, d, half, p)
        if np.dot(last - start, d) <= 0:
            flags.append("trace_ends_behind_object")
        plan, world = push_plan(start, last, top_z, support, p, retreat_world=robot.retreat_position)
        return SkillPlan(plan, world, tuple(flags), Failure.NONE)


register(PushSkill())
