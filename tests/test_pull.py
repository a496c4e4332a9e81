"""The pull skill (sim2d3d/skills/pull.py) and the articulated scenes' success predicates."""

import dataclasses

import numpy as np
import pytest

from skill_lifts import ROBOT
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.execute.plan import quat_to_mat
from sim2d3d.lift.depth import LiftResult
from sim2d3d.skills import get_skill
from sim2d3d.skills.pull import PullParams, fit_circle_xy, horizontal_quat, pull_path, pull_plan
from sim2d3d.tasks.registry import make_task


def test_straight_points_give_a_line_along_the_pull():
    pts = np.array([[0.5, -0.2, 0.1], [0.52, -0.14, 0.1], [0.541, -0.08, 0.1]])
    path, facing, kind = pull_path(pts, PullParams())
    assert kind == "line" and len(path) == 2
    d = (pts[-1] - pts[0]) / np.linalg.norm(pts[-1] - pts[0])
    assert np.allclose(facing, d, atol=0.02) and np.allclose(path[-1], pts[-1])


def test_arc_points_recover_the_hinge_and_turn_the_tangent_by_the_standoff():
    hinge, r, s = np.array([0.35, -0.18]), 0.26, 0.045
    th = np.radians([10, 30, 50, 70, 85])
    pts = np.column_stack([hinge[0] + r * np.cos(th), hinge[1] + r * np.sin(th), np.full(5, 0.15)])
    c, r_fit = fit_circle_xy(pts[:, :2])
    assert np.allclose(c, hinge, atol=1e-6) and abs(r_fit - r) < 1e-6
    path, facing, kind = pull_path(pts, PullParams(handle_standoff_m=s))
    assert kind == "arc" and np.allclose(path[0], pts[0]) and np.allclose(path[-1], pts[-1])
    radial = np.array([np.cos(th[0]), np.sin(th[0]), 0])
    tangent = np.array([-np.sin(th[0]), np.cos(th[0]), 0])
    assert np.isclose(facing[0] @ radial, s / r, atol=1e-6) and facing[0] @ tangent > 0.98


def test_horizontal_quat_points_along_the_approach_with_a_horizontal_closing_axis():
    a = np.array([0.3, -0.95, 0.0]) / np.hypot(0.3, 0.95)
    R = quat_to_mat(horizontal_quat(a))
    assert np.allclose(R[:, 2], a) and abs(R[2, 1]) < 1e-9 and abs(abs(R[2, 0]) - 1) < 1e-9
    assert np.isclose(np.linalg.det(R), 1.0)


def _lift(box_pts, trace_dirs):
    n = len(trace_dirs)
    return LiftResult(np.array([0, 0, 10, 10.0]), np.asarray(box_pts, float).reshape(-1, 3), 0.0,
                      np.zeros((n, 2)), np.full((n, 3), np.nan), np.array([1.45, 0.45, 1.0]),
                      np.asarray(trace_dirs, float).reshape(-1, 3), ())


def test_skill_flags_bad_input_instead_of_raising():
    skill = get_skill("pull")
    down = [[-0.6, -0.4, -0.7]] * 3
    assert skill.plan(_lift(np.zeros((0, 3)), down), {}, ROBOT).failure == "invalid_output"  # no handle seen
    assert skill.plan(_lift(np.ones((20, 3)) * 0.1, down[:1]), {}, ROBOT).failure == "invalid_output"  # 1 point
    up = [[0.0, 0.0, 1.0]] * 3  # rays that never reach the handle height
    assert skill.plan(_lift(np.ones((20, 3)) * 0.1, up), {}, ROBOT).failure == "unreachable"


def test_bad_params_raise_naming_the_field():
    down = [[-0.6, -0.4, -0.7]] * 3
    with pytest.raises(ValueError, match="pull_speed"):
        get_skill("pull").plan(_lift(np.ones((20, 3)) * 0.1, down), {"pull_speed": -1}, ROBOT)


def test_the_pull_retreats_beside_the_robots_retreat_position():
    pts = np.array([[0.5, -0.2, 0.1], [0.52, -0.14, 0.1]])
    path, facing, _ = pull_path(pts, PullParams())
    robot = ROBOT._replace(retreat_position=(0.3, -0.1, 0.5))
    plan = pull_plan(path, facing, PullParams(), retreat_world=robot.retreat_position)
    assert np.allclose(plan[-1].position, np.add(robot.retreat_position, PullParams().retreat_offset_m))
    default = pull_plan(path, facing, PullParams(), retreat_world=ROBOT.retreat_position)
    assert np.allclose(default[-1].position, [0.35, 0.05, 0.45])  # the pull's retreat before RobotInfo had one


def _run_expert(task, ep):
    res = execute(ep.model, ep.data, task.expert(ep).plan, ep.robot, ExecConfig(max_time=task.horizon_s))
    assert res.status == "ok", res.message
    return task.evaluate(ep)


def test_opening_the_wrong_drawer_fails():
    task = make_task("open_drawer")
    ep = task.build(1)
    named = ep.state.which
    other = next(k for k in ep.state.joints if k != named)
    ep.state = dataclasses.replace(ep.state, which=other)  # the expert pulls the other drawer...
    plan_other = task.expert(ep)
    ep.state = dataclasses.replace(ep.state, which=named)
    res = execute(ep.model, ep.data, plan_other.plan, ep.robot, ExecConfig(max_time=task.horizon_s))
    assert res.status == "ok"
    out = task.evaluate(ep)  # ...which is not the one the instruction names
    assert not out.success and out.details["opened_fraction"] < 0.05 and not out.details["others_closed"]


@pytest.mark.parametrize("angle_rad, opens", [(0.6, False), (1.3, True)])
def test_door_success_needs_the_threshold_angle(angle_rad, opens):
    task = make_task("open_door")
    task.config = dataclasses.replace(task.config, pull_angle_rad=angle_rad)
    out = _run_expert(task, task.build(3))
    assert out.success == opens, out.details
