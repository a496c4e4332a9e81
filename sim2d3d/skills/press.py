"""Press: the closed gripper presses the object in the box (a button) straight down from above.

Trace contract (what the expert draws and this skill inverts):

- the first point is the TCP above the button (approach), the deepest point is the TCP at the
  bottom of the press, the last point is the TCP back up (release); all on the vertical line
  through the button's top centre;
- where to press comes from the box: the centre of the highest depth points inside it (the button
  cap's top face) gives the press (x, y) and the top height; the trace gives how deep: each trace
  ray is lifted to the point of that vertical line nearest to it, and the lowest of those is the
  press depth (clamped to `max_press_m` below the top, so a wild trace cannot ram the panel).

A trace that never goes below the button top presses nothing (flag `trace_no_press`).

`execution.assist=refined` (`plan_refined`): the box is snapped to the raised region nearest its
centre (lift.refine) and the press is a contact-terminated descent in place of the trace's depth:
the fingers go down towards `guarded_press_m` below the cap top and stop as soon as the hand's
contact force exceeds `stop_force_n` (the cap bottoming out on its stop, or the panel), as a wrist
F/T sensor would tell a real robot. The trace still has to be there, its depth is not used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat
from sim2d3d.lift.depth import LiftResult, model_points
from sim2d3d.lift.object_estimate import ObjectInBox, estimate_object_in_box
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.results import Failure

CLOSED = 0.0


@dataclass(frozen=True)
class PressParams(SkillParams):
    """Motion parameters of the press skill (distances [m], speeds [m/s], times [s])."""

    fingertip_below_tcp_m: float = 0.009  # closed fingertips' lowest point under the TCP
    approach_height_m: float = 0.06  # TCP above the button top before and after the press
    max_press_m: float = 0.015  # deepest fingertip travel below the top the skill will command
    top_band_m: float = 0.0015  # depth points this close to the highest one are the cap's top
    press_speed: float = 0.05
    move_speed: float = 0.4
    hold_s: float = 0.3
    yaw_rad: float = 0.0  # closing axis along world x: the narrow side of the fingers spans y
    fallback_support_z_m: float = 0.0  # support when the lift sees none around the box: the table
    guarded_press_m: float = 0.03  # refined: fingertip goal of the guarded descent below the cap top
    stop_force_n: float = 8.0  # refined: the descent ends when the hand's contact force exceeds this [N]

    positive = ("approach_height_m", "max_press_m", "press_speed", "move_speed", "top_band_m", "guarded_press_m",
                "stop_force_n")


def press_plan(xy, top_z: float, press_tcp_z: float, p: PressParams = PressParams(), *,
               retreat_world, stop_force_n: float = 0.0) -> tuple[Plan, np.ndarray]:
    """Plan: over the button, down to `press_tcp_z`, hold, back up, retreat to `retreat_world` [m].

    Returns the plan and the TCP polyline the trace shows (above -> pressed -> above). With
    `stop_force_n` > 0 the descent is contact-terminated (see the module docstring).
    """
    q = top_down_quat(p.yaw_rad)
    above = np.array([*xy, top_z + p.fingertip_below_tcp_m + p.approach_height_m])
    down = np.array([*xy, press_tcp_z])
    plan = (
        Waypoint(above, q, CLOSED, p.move_speed, 0.1),
        Waypoint(down, q, CLOSED, p.press_speed, p.hold_s, stop_force_n),
        Waypoint(above.copy(), q, CLOSED, p.press_speed * 2, 0.0),
        retreat(retreat_world, q, CLOSED, p.move_speed),
    )
    return plan, np.array([above, down, above])


def estimate_cap(lift: LiftResult, p: PressParams) -> ObjectInBox:
    """The button cap: the highest surface in the box (98th percentile of all its depth points, at
    least 3 mm above the support) and the centre of the points within `top_band_m` of it."""
    return estimate_object_in_box(lift, fallback_support_z=p.fallback_support_z_m, min_height_m=None,
                                  top_percentile=98, top_band_m=p.top_band_m, min_top_points=1,
                                  min_top_height_m=0.003)


def heights_on_vertical(lift: LiftResult, xy) -> np.ndarray:
    """z of the point of the vertical line through xy nearest to each trace ray (NaN if parallel)."""
    o, dirs = lift.ray_origin, lift.trace_dirs
    out = np.full(len(dirs), np.nan)
    v = np.array([0.0, 0.0, 1.0])
    p0 = np.array([*xy, 0.0])
    for i, d in enumerate(dirs):
        # minimise |o + t d - (p0 + s v)| over t, s
        a, b, c = d @ d, d @ v, v @ v
        w = o - p0
        den = a * c - b * b
        if abs(den) < 1e-9 or not np.all(np.isfinite(d)):
            continue
        s = (a * (v @ w) - b * (d @ w)) / den
        out[i] = s
    return out


class PressSkill(Skill):
    name = "press"
    params_class = PressParams
    refine_box_min_height_m = 0.003  # the cap stands out of the panel (or the panel out of the table)
    refine_box_max_area_ratio = 0.0  # every region is searched on top of: what stands on it (a cap on its panel) wins,
    # however large a noisy box is (a box 10 px off a 10 px cap is larger than the panel region around the cap)

    def plan_refined(self, lift: LiftResult, p: PressParams, robot) -> SkillPlan:
        """The cap from the (snapped) box, pressed with a contact-terminated descent (module docstring)."""
        cap = estimate_cap(lift, p)
        if not cap.found:
            return SkillPlan.failed(Failure.INVALID_OUTPUT, cap.flags)
        tcp_z = cap.top_z - p.guarded_press_m + p.fingertip_below_tcp_m
        plan, world = press_plan(cap.centre_xy, cap.top_z, tcp_z, p, retreat_world=robot.retreat_position,
                                 stop_force_n=p.stop_force_n)
        return SkillPlan(plan, world, (*cap.flags, "guarded_press"), Failure.NONE)

    def plan_with(self, lift: LiftResult, p: PressParams, robot) -> SkillPlan:
        cap = estimate_cap(lift, p)
        flags = list(cap.flags)
        if not cap.found:
            return SkillPlan.failed(Failure.INVALID_OUTPUT, flags)
        xy, top_z = cap.centre_xy, cap.top_z
        # the trace's heights: its points' own (lift.depth=model) or where its rays pass the cap's vertical
        pts = model_points(lift)
        zs = heights_on_vertical(lift, xy) if pts is None else pts[:, 2]
        if not np.any(np.isfinite(zs)):
            return SkillPlan.failed(Failure.UNREACHABLE, (*flags, "trace_not_liftable"))
        tip_z = float(np.nanmin(zs)) - p.fingertip_below_tcp_m  # deepest fingertip height
        if tip_z >= top_z:
            flags.append("trace_no_press")
        if tip_z < top_z - p.max_press_m:
            flags.append("press_clamped")
            tip_z = top_z - p.max_press_m
        tip_z = min(tip_z, top_z + p.approach_height_m)
        plan, world = press_plan(xy, top_z, tip_z + p.fingertip_below_tcp_m, p, retreat_world=robot.retreat_position)
        return SkillPlan(plan, world, tuple(flags), Failure.NONE)


register(PressSkill())
