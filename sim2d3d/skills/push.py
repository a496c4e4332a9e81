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
flat against them instead of spinning away.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat, wrap_yaw
from sim2d3d.lift.depth import LiftResult, rays_to_plane
from sim2d3d.skills.base import Skill, SkillPlan, register
from sim2d3d.tasks.base import TABLE_TOP_Z

CLOSED = 0.0


@dataclass(frozen=True)
class PushParams:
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
    retreat_position: tuple[float, float, float] = (0.35, 0.0, 0.45)

    def __post_init__(self):
        for k in ("push_height_m", "finger_half_thickness_m", "push_speed", "descend_speed", "move_speed"):
            if not getattr(self, k) > 0:
                raise ValueError(f"PushParams.{k} must be > 0, got {getattr(self, k)}")


def with_overrides(base: PushParams, overrides: dict) -> tuple[PushParams, list[str]]:
    """`base` with the task's skill_params that name its fields; other keys are flagged, not used."""
    names = {f.name for f in fields(base)}
    known = {k: v for k, v in (overrides or {}).items() if k in names}
    return replace(base, **known), [f"unknown_param:{k}" for k in sorted(set(overrides or {}) - names)]


def push_yaw(direction_xy) -> float:
    """Gripper yaw whose closing axis (the fingers' wide side) is perpendicular to the push."""
    d = np.asarray(direction_xy, float)
    return wrap_yaw(float(np.arctan2(d[1], d[0])) + np.pi / 2)


def push_plan(
    start_xy, end_xy, object_top_z: float, support_z: float, p: PushParams = PushParams()
) -> tuple[Plan, np.ndarray]:
    """Plan: over the start, down to the pushing plane, push to the end, back off, lift, retreat.

    Returns the plan and the TCP polyline the trace shows (start -> end on the pushing plane).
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
        Waypoint(np.array(p.retreat_position), q, CLOSED, p.move_speed, 0.0),
    )
    return plan, np.array([[*s, z], [*e, z]])


def estimate_footprint(lift: LiftResult) -> tuple[tuple | None, list[str]]:
    """(centre_xy, top_z, covariance 2x2) of the object seen in the box, from the depth points."""
    flags: list[str] = []
    support = lift.support_z if np.isfinite(lift.support_z) else TABLE_TOP_Z
    if not np.isfinite(lift.support_z):
        flags.append("support_unknown")
    pts = lift.box_points_world
    above = pts[pts[:, 2] > support + 0.005] if len(pts) else pts
    if len(above) < 5:
        return None, [*flags, "no_object_in_box"]
    top_z = float(np.percentile(above[:, 2], 95))
    top = above[above[:, 2] > support + 0.75 * (top_z - support)]
    xy = top[:, :2] if len(top) >= 5 else above[:, :2]
    center = xy.mean(axis=0)
    cov = np.cov((xy - center).T) if len(xy) > 2 else np.eye(2) * 1e-4
    return (center, top_z, cov), flags


def half_extent_along(cov: np.ndarray, d: np.ndarray) -> float:
    """Half size of the face pushed along d: a uniform box side a has variance a^2/12 along it."""
    evals, evecs = np.linalg.eigh(cov)
    k = int(np.argmax(np.abs(evecs.T @ d)))
    return float(np.sqrt(3.0 * max(evals[k], 0.0)))


class PushSkill(Skill):
    name = "push"

    def __init__(self, params: PushParams = PushParams()):
        self.params = params

    def plan(self, lift: LiftResult, params: dict) -> SkillPlan:
        p, flags0 = with_overrides(self.params, params)
        if lift.trace_px is None or len(lift.trace_px) < 2:
            return SkillPlan((), np.zeros((0, 3)), ("trace_too_short",), "invalid_output")
        support = lift.support_z if np.isfinite(lift.support_z) else TABLE_TOP_Z
        path = rays_to_plane(lift, support + p.push_height_m)
        first, last = path[0, :2], path[-1, :2]
        if not (np.all(np.isfinite(first)) and np.all(np.isfinite(last))):
            return SkillPlan((), np.zeros((0, 3)), ("ray_misses_table",), "unreachable")
        found, flags = estimate_footprint(lift)
        flags = flags0 + flags
        if found is None:  # nothing seen in the box: push along the trace as drawn
            center, top_z, half = first + 0.0, support + 0.05, p.default_half_extent_m
            d = last - first
        else:
            center, top_z, cov = found
            d = last - center
        travel = float(np.linalg.norm(last - first))
        if travel < p.min_travel_m or np.linalg.norm(d) < 1e-6:
            flags.append("trace_no_motion")  # hover over the start and leave: nothing is pushed
            q = top_down_quat(0.0)
            z_over = top_z + p.approach_clearance_m
            plan = (Waypoint(np.array([*first, z_over]), q, CLOSED, p.move_speed, 0.2),
                    Waypoint(np.array(p.retreat_position), q, CLOSED, p.move_speed, 0.0))
            return SkillPlan(plan, np.array([[*first, z_over]]), tuple(flags), "none")
        d = d / np.linalg.norm(d)
        if found is not None:
            half = half_extent_along(cov, d)
            if np.dot(last - first, d) <= 0:
                flags.append("trace_against_push")
        start = center - d * (half + p.finger_half_thickness_m + p.clearance_m)
        if np.dot(last - start, d) <= 0:
            flags.append("trace_ends_behind_object")
        plan, world = push_plan(start, last, top_z, support, p)
        return SkillPlan(plan, world, tuple(flags), "none")


register(PushSkill())
