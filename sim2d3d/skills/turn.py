"""Turn: close the fingers round a lever's upright grip knob from above and carry it round its hinge
along the trace (an arc), e.g. a mixer tap's lever turned to one side.

Contract (how the 2D answer maps to 3D; the expert's `trace_world` follows it):

- box: the knob. Its top is the 98th percentile z of the depth points inside the box (`pull.handle_top_z`);
  the grasp height is `grasp_below_top_m` below it, where the fingers close round the knob.
- trace: the knob's axis during the turn, at the grasp height: first point = the knob where the grasp
  starts, last point = where it ends. Key points are lifted by ray-plane intersection at the grasp height.
- shape: `pull.pull_path`'s: a circle fitted in the horizontal plane when the points bow off their chord
  (radius in [min_radius_m, max_radius_m]), followed from the first point's angle to the last's; else the
  straight line first -> last. A lever's knob moves on a circle about the hinge, so the arc is the answer
  and a line is what a trace that does not bow asks for.

Grasp: top-down, fingers ajar round the knob, closing axis along the path's tangent (so the trailing
finger pushes the knob round), closed; the yaw follows the tangent while the knob is carried. Then open,
lift, retreat top-down. A trace that asks for no motion grasps the knob and lets go (a do-nothing answer).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint, top_down_quat, wrap_yaw
from sim2d3d.lift.depth import LiftResult, trace_points_world
from sim2d3d.results import Failure
from sim2d3d.skills.base import Skill, SkillParams, SkillPlan, register, retreat
from sim2d3d.skills.pull import CLOSED, handle_top_z, pull_path


@dataclass(frozen=True)
class TurnParams(SkillParams):
    """Geometry [m], the arc fit's bounds [m] / [rad], speeds [m/s] and times [s] of the turn skill."""

    grasp_below_top_m: float = 0.02
    approach_height_m: float = 0.06  # the TCP above the grasp before it goes down round the knob
    lift_after_m: float = 0.08
    straight_sagitta_m: float = 0.004  # the trace's bow off its chord below this is a line
    straight_sagitta_ratio: float = 0.05  # ... or below this times the chord (arcs under ~23 deg)
    min_radius_m: float = 0.04
    max_radius_m: float = 0.4
    arc_step_rad: float = 0.09
    handle_standoff_m: float = 0.0  # `pull_path`'s: the knob stands on the arc itself
    move_speed: float = 0.4
    approach_speed: float = 0.1
    turn_speed: float = 0.08
    close_time: float = 0.5
    release_time: float = 0.4
    approach_opening: float = 0.6  # gripper opening going down round the knob and letting go

    positive = ("approach_height_m", "min_radius_m", "arc_step_rad", "move_speed", "approach_speed", "turn_speed")


def turn_yaws(tangents: np.ndarray) -> np.ndarray:
    """The TCP yaw [rad] at each path point: the closing axis along the tangent, unwrapped, the first
    the one of yaw, yaw + pi nearest the home wrist."""
    yaw = np.unwrap(np.arctan2(tangents[:, 1], tangents[:, 0]))
    return yaw + (wrap_yaw(float(yaw[0])) - yaw[0])


def turn_plan(path: np.ndarray, tangents: np.ndarray, p: TurnParams, *, retreat_world) -> Plan:
    """Over the knob, down round it ajar, close, carry it along `path` (M, 3) (the TCP on the knob's
    axis, the yaw along `tangents` (M, 3)), open, lift, retreat to `retreat_world` [m]."""
    quats = [top_down_quat(y) for y in turn_yaws(tangents)]
    ajar = float(np.clip(p.approach_opening, 0.0, 1.0))
    up = np.array([0.0, 0.0, p.approach_height_m])
    plan = [Waypoint(path[0] + up, quats[0], ajar, p.move_speed, 0.0),
            Waypoint(path[0], quats[0], ajar, p.approach_speed, 0.1),
            Waypoint(path[0], quats[0], CLOSED, p.approach_speed, p.close_time)]
    plan += [Waypoint(path[k], quats[k], CLOSED, p.turn_speed, 0.0) for k in range(1, len(path))]
    plan += [Waypoint(path[-1], quats[-1], ajar, p.turn_speed, p.release_time),
             Waypoint(path[-1] + [0.0, 0.0, p.lift_after_m], quats[-1], 1.0, p.move_speed, 0.0),
             retreat(retreat_world, top_down_quat(0.0), 1.0, p.move_speed)]
    return tuple(plan)


def turn_path(points: np.ndarray, p: TurnParams) -> tuple[np.ndarray, np.ndarray, str]:
    """The knob's path (M, 3), its unit tangents (M, 3) and kind ('arc', 'line', 'none') for lifted
    key points (N, 3): `pull_path`'s shape (its facing is the tangent when the standoff is 0)."""
    path, tangents, kind = pull_path(points, p)
    if kind == "none":
        tangents = np.array([[1.0, 0.0, 0.0]])
    return path, tangents, kind


class TurnSkill(Skill):
    name = "turn"
    params_class = TurnParams
    refine_box_min_height_m = 0.015  # the knob stands well up off the lever and the tap

    def path(self, points: np.ndarray, p: TurnParams) -> tuple[np.ndarray, np.ndarray, str]:
        """The knob's path, tangents and kind for the lifted key points: `turn_path`."""
        return turn_path(points, p)

    def plan_with(self, lift: LiftResult, p: TurnParams, robot) -> SkillPlan:
        top = handle_top_z(lift)
        if not np.isfinite(top):
            return SkillPlan.failed(Failure.INVALID_OUTPUT, ("no_knob_in_box",))
        pts = trace_points_world(lift, top - p.grasp_below_top_m)
        if len(pts) < 2 or not np.all(np.isfinite(pts)):
            return SkillPlan.failed(Failure.UNREACHABLE, ("ray_misses_plane",))
        path, tangents, kind = self.path(pts, p)
        flags = (f"{self.name}_{kind}",) + ((f"no_{self.name}_direction",) if kind == "none" else ())
        return SkillPlan(turn_plan(path, tangents, p, retreat_world=robot.retreat_position), path, flags, Failure.NONE)


register(TurnSkill())
