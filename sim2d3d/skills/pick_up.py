"""Pick up: grasp the object in the affordance box and hold it lifted; nothing is released.

Contract between the 2D answer and 3D (the expert's `trace_world` follows it, see `pick_up_plan`):

- **Box** -> the object, grasped as by the pick_place skill (`grasp_geometry`, `grasp_offset`).
- **First trace point**: the TCP at the grasp (only the box is used for it).
- **Last trace point**: the TCP where it holds the object: straight above the grasp, at the height
  where the last pixel's ray passes nearest the vertical line through the grasp (with
  ``lift.depth=model``: that point's own height), at most `max_lift_m` above the grasp. A trace that
  does not rise in the picture holds the object where it stood.

Plan: above grasp -> grasp (open) -> close (ramped, then the squeeze: `pick_place.close_waypoint`) -> slow
straight lift to the hold -> hold `hold_s`; the arm holds its posture from the descent on
(`pick_place.CLOSE_NOTE`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat, wrap_yaw
from sim2d3d.lift.depth import LiftResult, model_points, rays_to_plane
from sim2d3d.lift.object_estimate import estimate_object_in_box
from sim2d3d.results import Failure
from sim2d3d.skills.base import Skill, SkillPlan, register
from sim2d3d.skills.pick_place import (CLOSED, OPEN, GraspGeometry, PickPlaceParams, close_waypoint, grasp_geometry,
                                      grasp_offset, hold_posture)

RAY_SPAN_M = 0.3
"""The two planes the last pixel's ray is read on are this far apart [m]."""


@dataclass(frozen=True)
class PickUpParams(PickPlaceParams):
    """The pick_place grasp parameters, plus the hold: at most `max_lift_m` above the grasp [m], held
    for `hold_s` [s]."""

    max_lift_m: float = 0.3
    hold_s: float = 1.0

    positive = (*PickPlaceParams.positive, "max_lift_m", "hold_s")


def pick_up_plan(geom: GraspGeometry, lift_m: float, p: PickUpParams) -> tuple[Plan, np.ndarray]:
    """Plan and the TCP polyline the trace shows, [grasp, hold]: the hold `lift_m` [m] straight above
    the grasp (clipped to [0, max_lift_m])."""
    q = top_down_quat(wrap_yaw(geom.yaw))
    off = grasp_offset(geom.height, p)
    gx, gy = (float(v) for v in geom.center_xy)
    z_grasp = geom.support_z + off
    z_above = max(geom.support_z + geom.height + p.approach_m, z_grasp + p.approach_m)
    grasp = np.array([gx, gy, z_grasp])
    hold = np.array([gx, gy, z_grasp + float(np.clip(lift_m, 0.0, p.max_lift_m))])
    plan = (Waypoint(np.array([gx, gy, z_above]), q, OPEN, p.move_speed, 0.0),
            Waypoint(grasp, q, OPEN, p.descend_speed, 0.3),
            close_waypoint(grasp, q, p),
            Waypoint(hold, q, CLOSED, p.lift_speed, p.hold_s))
    return hold_posture(plan, 1, len(plan)), np.vstack([grasp, hold])


def hold_lift_m(lift: LiftResult, grasp: np.ndarray) -> float:
    """How far above the grasp point (3,) [m] the answer's last trace point holds the object [m]: the
    height where its ray passes nearest the vertical through the grasp (NaN where the ray misses)."""
    pts = model_points(lift)
    if pts is not None:
        return float(pts[-1, 2] - grasp[2])
    a, b = rays_to_plane(lift, grasp[2])[-1], rays_to_plane(lift, grasp[2] + RAY_SPAN_M)[-1]
    d = b - a
    if not (np.all(np.isfinite(d)) and float(d[:2] @ d[:2]) > 1e-12):
        return float("nan")
    t = float((grasp[:2] - a[:2]) @ d[:2] / (d[:2] @ d[:2]))
    return float(a[2] + t * d[2] - grasp[2])


class PickUpSkill(Skill):
    name = "pick_up"
    params_class = PickUpParams
    refine_box_min_height_m = 0.006  # the object above the table

    def plan_with(self, lift: LiftResult, p: PickUpParams, robot) -> SkillPlan:
        obj = estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m,
                                     min_height_m=p.min_object_height_m)
        if not obj.found:
            return SkillPlan.failed(Failure.INVALID_OUTPUT, obj.flags)
        geom = grasp_geometry(obj)
        grasp = np.array([*geom.center_xy, geom.support_z + grasp_offset(geom.height, p)])
        up = hold_lift_m(lift, grasp)
        if not np.isfinite(up):
            return SkillPlan.failed(Failure.UNREACHABLE, (*obj.flags, "ray_misses_plane"))
        plan, world = pick_up_plan(geom, up, p)
        return SkillPlan(plan, world, obj.flags, Failure.NONE)


register(PickUpSkill())
