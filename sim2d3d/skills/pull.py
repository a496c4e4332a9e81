"""Pull: hook a vertical bar handle with the closed fingers and pull it along the trace (line or arc).

Contract (how the 2D answer maps to 3D; the expert's `trace_world` follows it):

- box: the handle. Its top height is the 98th percentile z of the depth points inside the box; the
  grasp height is `grasp_below_top_m` below it (params), so the fingers hold the bar, not a post.
- trace: the handle-axis path during the pull, at the grasp height (horizontal pulls): first point
  = the handle where the grasp starts, last point = where the handle ends. Key points are lifted by
  ray-plane intersection at the grasp height.
- shape: if the lifted points deviate from their chord by less than `straight_sagitta_m` or
  `straight_sagitta_ratio` x chord, the pull is the straight line first -> last (a drawer);
  otherwise a circle is fitted in the horizontal plane (a door about a vertical hinge; radius in
  [min_radius_m, max_radius_m], else a line) and the pull follows it from the first to the last angle.
  The pull direction at each point (the path tangent) is the direction the handle moves.

Grasp (enclosure): the gripper approaches horizontally against the pull direction, fingers open,
closing axis horizontal (across the vertical bar); the TCP sits `grasp_depth_m` beyond the bar axis
so the bar lies between the finger bodies and the pads close behind it. The pull is then carried by
contact (the pads' backs), not by the weak squeeze, and the bar may slide along / turn in the
fingers. The TCP orientation follows the tangent (a door's yaw), so the hand stays rigid w.r.t.
the handle. After the pull: open, back off along the last facing direction, lift, retreat top-down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, mat_to_quat, quat_angle, top_down_quat
from sim2d3d.lift.depth import LiftResult, trace_points_world
from sim2d3d.lift.object_estimate import estimate_object_in_box
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.results import Failure

OPEN, CLOSED = 1.0, 0.0


@dataclass(frozen=True)
class PullParams(SkillParams):
    """Geometry [m], speeds [m/s] and times [s] of the pull skill (tasks may override via skill_params)."""

    grasp_below_top_m: float = 0.025
    grasp_depth_m: float = 0.022
    pre_grasp_m: float = 0.09
    back_off_m: float = 0.05
    lift_after_m: float = 0.08
    straight_sagitta_m: float = 0.012
    straight_sagitta_ratio: float = 0.1  # sagitta / chord below this is a line (arcs < ~45 deg)
    min_radius_m: float = 0.12
    max_radius_m: float = 1.5
    arc_step_rad: float = 0.09
    move_speed: float = 0.4
    approach_speed: float = 0.12
    pull_speed: float = 0.12
    close_time: float = 0.5
    release_time: float = 0.4
    # the pull ends beside a cabinet: it retreats this far [m] from the robot's retreat position
    retreat_offset_m: tuple[float, float, float] = (0.0, 0.05, 0.0)
    approach_opening: float = 0.6  # gripper opening while approaching/releasing (narrower than open)
    handle_standoff_m: float = 0.0  # typical bar-to-front distance; turns an arc's tangent into the front normal

    positive = ("grasp_depth_m", "pre_grasp_m", "move_speed", "approach_speed", "pull_speed", "arc_step_rad")


def horizontal_quat(approach, sign: float = 1.0) -> np.ndarray:
    """TCP pointing along the horizontal `approach`, closing axis horizontal (across a vertical bar).

    tcp z = approach, tcp y = sign * (z_world x approach), tcp x = tcp y x tcp z (vertical).
    """
    z = np.array([approach[0], approach[1], 0.0])
    z /= np.linalg.norm(z)
    y = sign * np.array([-z[1], z[0], 0.0])
    x = np.cross(y, z)
    return mat_to_quat(np.column_stack([x, y, z]))


def fit_circle_xy(xy: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Least-squares (Kasa) circle through points (N, 2); None when ill-posed."""
    if len(xy) < 3:
        return None
    A = np.column_stack([2 * xy, np.ones(len(xy))])
    b = (xy**2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    c = sol[:2]
    r2 = sol[2] + c @ c
    if not np.isfinite(r2) or r2 <= 0:
        return None
    return c, float(np.sqrt(r2))


def pull_path(points: np.ndarray, p: PullParams) -> tuple[np.ndarray, np.ndarray, str]:
    """Handle path (M, 3) and unit facing directions (M, 3) from lifted key points (N, 3).

    The facing direction is the front's outward normal at the handle, the gripper approaches
    against it: the pull direction on a line; on an arc of radius r the tangent turned towards the
    outward radius by asin(standoff / r) (a bar standing off a door is not on the door's plane).
    Returns (path, facing, kind) with kind 'line', 'arc' or 'none' (no motion).
    """
    pts = np.asarray(points, float)
    a, b = pts[0], pts[-1]
    chord = b - a
    L = float(np.linalg.norm(chord[:2]))
    z = float(a[2])
    if L < 1e-6:
        return pts[:1].copy(), np.zeros((1, 3)), "none"
    u = np.array([chord[0], chord[1], 0.0]) / L
    off = (pts[:, :2] - a[:2]) @ np.array([-u[1], u[0]])
    sag = float(np.max(np.abs(off)))
    fit = fit_circle_xy(pts[:, :2]) if sag >= max(p.straight_sagitta_m, p.straight_sagitta_ratio * L) else None
    if fit is None or not (p.min_radius_m <= fit[1] <= p.max_radius_m):
        end = np.array([b[0], b[1], z])
        return np.array([[a[0], a[1], z], end]), np.vstack([u, u]), "line"
    c, r = fit
    ang = np.unwrap(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))
    a0, a1 = float(ang[0]), float(ang[-1])
    n = max(2, int(np.ceil(abs(a1 - a0) / p.arc_step_rad)) + 1)
    th = np.linspace(a0, a1, n)
    sgn = np.sign(a1 - a0)
    path = np.column_stack([c[0] + r * np.cos(th), c[1] + r * np.sin(th), np.full(n, z)])
    tang = np.column_stack([-np.sin(th) * sgn, np.cos(th) * sgn, np.zeros(n)])
    radial = np.column_stack([np.cos(th), np.sin(th), np.zeros(n)])
    beta = float(np.arcsin(np.clip(p.handle_standoff_m / r, 0.0, 0.5)))
    return path, np.cos(beta) * tang + np.sin(beta) * radial, "arc"


def front_pull_path(points: np.ndarray, bar: np.ndarray, plane: np.ndarray, p: PullParams
                    ) -> tuple[np.ndarray, np.ndarray, str] | None:
    """`pull_path` for a handle on a front whose plane (n, d) (4,) the depth shows (lift.plane): the
    path starts at the bar (3,) facing the front's horizontal normal; a line (the trace's shape, as in
    `pull_path`) runs along that normal (a drawer's rails) as far as the trace's last point lies out
    along it; an arc turns about a hinge in the front's plane, on the horizontal through the bar's foot
    on the front, at the distance that puts the trace's points (N, 3) nearest the circle through the
    bar (least squares), to the last point's angle, facing the front's normal turned with the door.
    None when the front is not upright (a normal under 45 deg from horizontal)."""
    n3 = np.asarray(plane[:3], float)
    if np.hypot(n3[0], n3[1]) < np.sqrt(0.5):
        return None
    nh = np.array([n3[0], n3[1], 0.0]) / np.hypot(n3[0], n3[1])
    h = np.asarray(bar, float)
    end = np.asarray(points, float)[-1]
    _, _, kind = pull_path(points, p)
    if kind == "arc":
        u = np.array([-nh[1], nh[0], 0.0])
        t = float(n3 @ h - plane[3]) / float(n3 @ nh)  # the bar's standoff from the front, horizontally
        q = np.asarray(points, float)[1:, :2] - (h - t * nh)[:2]
        a, b = (q**2).sum(axis=1) - t**2, 2 * q @ u[:2]
        s = float(a @ b / max(b @ b, 1e-12))  # the hinge's offset along the front from the bar's foot
        c = (h - t * nh + s * u)[:2]
        r = float(np.hypot(*(h[:2] - c)))
        if p.min_radius_m <= r <= p.max_radius_m:
            a0 = float(np.arctan2(*(h[:2] - c)[::-1]))
            da = float(np.angle(np.exp(1j * (np.arctan2(*(end[:2] - c)[::-1]) - a0))))
            th = a0 + np.linspace(0.0, da, max(2, int(np.ceil(abs(da) / p.arc_step_rad)) + 1))
            path = np.column_stack([c[0] + r * np.cos(th), c[1] + r * np.sin(th), np.full(len(th), h[2])])
            turn = th - a0
            facing = np.column_stack([nh[0] * np.cos(turn) - nh[1] * np.sin(turn),
                                      nh[0] * np.sin(turn) + nh[1] * np.cos(turn), np.zeros(len(th))])
            return path, facing, "arc"
    travel = float((end - h)[:2] @ nh[:2])
    if travel < 1e-6:
        return h[None].copy(), np.zeros((1, 3)), "none"
    return np.vstack([h, h + travel * nh]), np.vstack([nh, nh]), "line"


def pull_plan(path: np.ndarray, tangents: np.ndarray, p: PullParams, *, retreat_world) -> Plan:
    """Approach against the first facing direction, close around the bar, follow the path, release,
    back off, retreat to `retreat_world` + `retreat_offset_m` [m]. `tangents` (M, 3): the facing
    directions of `pull_path` (the gripper points against them)."""
    t0 = tangents[0]
    home = top_down_quat(0.0)
    sign = min((1.0, -1.0), key=lambda s: quat_angle(horizontal_quat(-t0, s), home))
    quats = [horizontal_quat(-t, sign) for t in tangents]
    tcp = path - p.grasp_depth_m * tangents  # the TCP sits beyond the bar along the approach
    pre = tcp[0] + p.pre_grasp_m * t0
    ajar = float(np.clip(p.approach_opening, 0.0, 1.0))
    plan = [
        Waypoint(pre + np.array([0, 0, 0.05]), quats[0], ajar, p.move_speed, 0.0),
        Waypoint(pre, quats[0], ajar, p.approach_speed, 0.0),
        Waypoint(tcp[0], quats[0], ajar, p.approach_speed, 0.1),
        Waypoint(tcp[0], quats[0], CLOSED, p.approach_speed, p.close_time),
    ]
    for k in range(1, len(tcp)):
        plan.append(Waypoint(tcp[k], quats[k], CLOSED, p.pull_speed, 0.0))
    last, q_last = tcp[-1], quats[-1]
    plan.append(Waypoint(last, q_last, ajar, p.pull_speed, p.release_time))
    back = last + p.back_off_m * tangents[-1]
    plan.append(Waypoint(back, q_last, ajar, p.approach_speed, 0.0))
    plan.append(Waypoint(back + np.array([0, 0, p.lift_after_m]), q_last, OPEN, p.move_speed, 0.0))
    plan.append(retreat(np.add(retreat_world, p.retreat_offset_m), home, OPEN, p.move_speed))
    return tuple(plan)


def handle_top_z(lift: LiftResult, percentile: float = 98) -> float:
    """Height of the handle's top: the `percentile` z of all depth points inside the box (the front
    around a handle is no support), NaN with fewer than 5 points."""
    return estimate_object_in_box(lift, min_height_m=None, top_percentile=percentile).top_z


class PullSkill(Skill):
    name = "pull"
    params_class = PullParams
    refine_box_min_height_m = 0.015  # the bar stands well out of the front it is mounted on
    refine_box_measure = "protrusion"

    def plan_refined(self, lift: LiftResult, p: PullParams, robot) -> SkillPlan:
        """`execution.assist=refined`: the box is snapped to the bar found by its protrusion in depth
        (lift.refine), and the pull starts at the bar (its points' median); where the depth shows the
        front's plane the pull follows it (`front_pull_path`), else the trace is moved to start at the bar."""
        if "refined_box" not in lift.flags:
            return self.plan_with(lift, p, robot)
        bar_xy = np.median(lift.box_points_world[:, :2], axis=0)
        plane = lift.front_plane_world

        def shape(pts):
            on_front = None if plane is None else front_pull_path(pts, np.array([*bar_xy, pts[0, 2]]), plane, p)
            if on_front is not None:
                return (*on_front, "front_plane")
            pts[:, :2] += bar_xy - pts[0, :2]
            return (*pull_path(pts, p), "no_front_plane")

        return self.plan_with(lift, p, robot, shape=shape)

    def handle_top(self, lift: LiftResult, p: PullParams) -> float:
        """The handle's top [m], the grasp `grasp_below_top_m` below it: `handle_top_z`."""
        return handle_top_z(lift)

    def plan_with(self, lift: LiftResult, p: PullParams, robot, shape=None) -> SkillPlan:
        top = self.handle_top(lift, p)
        if not np.isfinite(top):
            return SkillPlan.failed(Failure.INVALID_OUTPUT, ("no_handle_in_box",))
        z = top - p.grasp_below_top_m
        pts = trace_points_world(lift, z)
        if len(pts) < 2 or not np.all(np.isfinite(pts)):
            return SkillPlan.failed(Failure.UNREACHABLE, ("ray_misses_plane",))
        path, tang, kind, *how = pull_path(pts, p) if shape is None else shape(pts)
        flags = [f"pull_{kind}", *how]
        if kind == "none":  # no motion asked: grasp and let go (a do-nothing answer)
            tang = np.array([[*(lift.ray_origin[:2] - path[0, :2]), 0.0]])
            tang /= max(np.linalg.norm(tang), 1e-9)
            flags.append("no_pull_direction")
        plan = pull_plan(path, tang, p, retreat_world=robot.retreat_position)
        return SkillPlan(plan, path, tuple(flags), Failure.NONE)


register(PullSkill())
