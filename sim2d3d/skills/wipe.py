"""Wipe: grasp the wiper at the affordance box, then drag it along the trace in table contact."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat
from sim2d3d.lift.depth import LiftResult, rays_to_plane
from sim2d3d.skills.base import Skill, SkillPlan, register
from sim2d3d.tasks.base import TABLE_TOP_Z

OPEN, CLOSED = 1.0, 0.0


@dataclass(frozen=True)
class WipeGeometry:
    """Where and how to hold the wiper: grasp centre (x, y) [m], yaw [rad], height [m], table z."""

    grasp_xy: np.ndarray
    yaw: float
    object_height: float
    support_z: float


@dataclass(frozen=True)
class WipeParams:
    """Motion parameters of the wipe skill (speeds [m/s], distances [m], times [s])."""

    approach_height: float = 0.10
    press_depth: float = 0.004
    move_speed: float = 0.5
    descend_speed: float = 0.2
    wipe_speed: float = 0.15
    close_time: float = 0.6
    release_time: float = 0.3
    default_height: float = 0.035
    retreat_position: tuple[float, float, float] = (0.35, 0.0, 0.45)  # out of the camera's way


def wipe_plan(geom: WipeGeometry, path_xy: np.ndarray, p: WipeParams = WipeParams()) -> tuple[Plan, np.ndarray]:
    """Plan: above grasp, descend, close, press, follow `path_xy` (N, 2) in contact, release, lift.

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
    plan.append(Waypoint(np.array(p.retreat_position), q, OPEN, p.move_speed, 0.0))
    trace = np.vstack([[gx, gy, z_grasp], np.column_stack([np.asarray(path_xy).reshape(-1, 2), np.full(len(path_xy), z_grasp)])])
    return tuple(plan), trace


def estimate_object(lift: LiftResult, p: WipeParams) -> tuple[WipeGeometry | None, list[str]]:
    """Grasp centre, yaw and height of the object seen in the box, from the lifted depth only."""
    flags: list[str] = []
    support = lift.support_z if np.isfinite(lift.support_z) else TABLE_TOP_Z
    if not np.isfinite(lift.support_z):
        flags.append("support_unknown")
    pts = lift.box_points_world
    above = pts[pts[:, 2] > support + 0.005] if len(pts) else pts
    if len(above) < 5:
        flags.append("no_object_in_box")
        return None, flags
    height = float(np.percentile(above[:, 2], 95) - support)
    top = above[above[:, 2] > support + 0.75 * height]
    xy = top[:, :2] if len(top) >= 5 else above[:, :2]
    center = xy.mean(axis=0)
    cov = np.cov((xy - center).T) if len(xy) > 2 else np.eye(2)
    evals, evecs = np.linalg.eigh(cov)
    major = evecs[:, 1]
    yaw = float(np.arctan2(major[1], major[0]) - np.pi / 2)  # fingers close across the long side
    yaw = (yaw + np.pi / 2) % np.pi - np.pi / 2  # a parallel gripper is symmetric under yaw + pi
    if evals[1] < 1.3 * max(evals[0], 1e-12):
        flags.append("yaw_ambiguous")
        yaw = 0.0
    return WipeGeometry(center, yaw, height, support), flags


class WipeSkill(Skill):
    name = "wipe"

    def __init__(self, params: WipeParams = WipeParams()):
        self.params = params

    def plan(self, lift: LiftResult, params: dict) -> SkillPlan:
        p = self.params
        geom, flags = estimate_object(lift, p)
        if lift.trace_px is None or len(lift.trace_px) < 2:
            return SkillPlan((), np.zeros((0, 3)), (*flags, "trace_too_short"), "invalid_output")
        if geom is None:  # nothing graspable in the box: aim at the box centre on the table
            support = lift.support_z if np.isfinite(lift.support_z) else TABLE_TOP_Z
            geom = WipeGeometry(np.full(2, np.nan), 0.0, p.default_height, support)
        z_grasp = geom.support_z + geom.object_height / 2
        path = rays_to_plane(lift, z_grasp)
        if np.isnan(geom.grasp_xy).any():
            geom = WipeGeometry(path[0, :2], geom.yaw, geom.object_height, geom.support_z)
        path_xy = path[1:, :2]
        if not np.all(np.isfinite(path_xy)) or not np.all(np.isfinite(geom.grasp_xy)):
            return SkillPlan((), np.zeros((0, 3)), (*flags, "ray_misses_table"), "unreachable")
        plan, world = wipe_plan(geom, path_xy, p)
        return SkillPlan(plan, world, tuple(flags), "none")


register(WipeSkill())
