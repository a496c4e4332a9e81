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
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat
from sim2d3d.lift.depth import LiftResult
from sim2d3d.skills.base import Skill, SkillPlan, register
from sim2d3d.tasks.base import TABLE_TOP_Z

CLOSED = 0.0


@dataclass(frozen=True)
class PressParams:
    """Motion parameters of the press skill (distances [m], speeds [m/s], times [s])."""

    fingertip_below_tcp_m: float = 0.009  # closed fingertips' lowest point under the TCP
    approach_height_m: float = 0.06  # TCP above the button top before and after the press
    max_press_m: float = 0.015  # deepest fingertip travel below the top the skill will command
    top_band_m: float = 0.0015  # depth points this close to the highest one are the cap's top
    press_speed: float = 0.05
    move_speed: float = 0.4
    hold_s: float = 0.3
    yaw_rad: float = 0.0  # closing axis along world x: the narrow side of the fingers spans y
    retreat_position: tuple[float, float, float] = (0.35, 0.0, 0.45)

    def __post_init__(self):
        for k in ("approach_height_m", "max_press_m", "press_speed", "move_speed", "top_band_m"):
            if not getattr(self, k) > 0:
                raise ValueError(f"PressParams.{k} must be > 0, got {getattr(self, k)}")


def with_overrides(base: PressParams, overrides: dict) -> tuple[PressParams, list[str]]:
    """`base` with the task's skill_params that name its fields; other keys are flagged, not used."""
    names = {f.name for f in fields(base)}
    known = {k: v for k, v in (overrides or {}).items() if k in names}
    return replace(base, **known), [f"unknown_param:{k}" for k in sorted(set(overrides or {}) - names)]


def press_plan(xy, top_z: float, press_tcp_z: float, p: PressParams = PressParams()) -> tuple[Plan, np.ndarray]:
    """Plan: over the button, down to `press_tcp_z`, hold, back up, retreat.

    Returns the plan and the TCP polyline the trace shows (above -> pressed -> above).
    """
    q = top_down_quat(p.yaw_rad)
    above = np.array([*xy, top_z + p.fingertip_below_tcp_m + p.approach_height_m])
    down = np.array([*xy, press_tcp_z])
    plan = (
        Waypoint(above, q, CLOSED, p.move_speed, 0.1),
        Waypoint(down, q, CLOSED, p.press_speed, p.hold_s),
        Waypoint(above.copy(), q, CLOSED, p.press_speed * 2, 0.0),
        Waypoint(np.array(p.retreat_position), q, CLOSED, p.move_speed, 0.0),
    )
    return plan, np.array([above, down, above])


def estimate_top(lift: LiftResult, band_m: float) -> tuple[tuple | None, list[str]]:
    """(centre_xy, top_z) of the highest surface seen inside the box."""
    pts = lift.box_points_world
    support = lift.support_z if np.isfinite(lift.support_z) else TABLE_TOP_Z
    flags = [] if np.isfinite(lift.support_z) else ["support_unknown"]
    if len(pts) < 5:
        return None, [*flags, "no_object_in_box"]
    top_z = float(np.percentile(pts[:, 2], 98))
    if top_z < support + 0.003:
        return None, [*flags, "no_object_in_box"]
    top = pts[pts[:, 2] > top_z - band_m]
    return (top[:, :2].mean(axis=0), top_z), flags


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

    def __init__(self, params: PressParams = PressParams()):
        self.params = params

    def plan(self, lift: LiftResult, params: dict) -> SkillPlan:
        p, flags0 = with_overrides(self.params, params)
        if lift.trace_px is None or len(lift.trace_px) < 2:
            return SkillPlan((), np.zeros((0, 3)), ("trace_too_short",), "invalid_output")
        found, flags = estimate_top(lift, p.top_band_m)
        flags = flags0 + flags
        if found is None:
            return SkillPlan((), np.zeros((0, 3)), tuple(flags), "invalid_output")
        xy, top_z = found
        zs = heights_on_vertical(lift, xy)
        if not np.any(np.isfinite(zs)):
            return SkillPlan((), np.zeros((0, 3)), (*flags, "trace_not_liftable"), "unreachable")
        tip_z = float(np.nanmin(zs)) - p.fingertip_below_tcp_m  # deepest fingertip height
        if tip_z >= top_z:
            flags.append("trace_no_press")
        if tip_z < top_z - p.max_press_m:
            flags.append("press_clamped")
            tip_z = top_z - p.max_press_m
        tip_z = min(tip_z, top_z + p.approach_height_m)
        plan, world = press_plan(xy, top_z, tip_z + p.fingertip_below_tcp_m, p)
        return SkillPlan(plan, world, tuple(flags), "none")


register(PressSkill())
