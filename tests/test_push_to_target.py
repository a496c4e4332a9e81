"""The push skill's trace contract and the push_to_target scene's decoy marks."""

import numpy as np
import pytest

from skill_lifts import ROBOT, synthetic_lift
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.execute.plan import quat_to_mat
from sim2d3d.skills.push import PushParams, PushSkill, push_plan
from sim2d3d.tasks.base import TABLE_TOP_Z
from sim2d3d.tasks.registry import make_task

P = PushParams()
Z = P.push_height_m


def test_push_starts_behind_the_block_centre_and_stops_at_the_trace_end():
    center, d = np.array([0.5, 0.05]), np.array([np.cos(2.2), np.sin(2.2)])
    end = center + 0.15 * d
    sloppy_start = center - 0.03 * d + [0.0, 0.01]  # a loosely drawn start: the box fixes it
    trace = [[*sloppy_start, Z], [*(center + 0.05 * d), Z], [*end, Z]]
    sp = PushSkill().plan(synthetic_lift(center, 0.045, (0.0225, 0.0225), trace, yaw=2.3), {}, ROBOT)
    assert sp.failure == "none" and sp.flags == ()
    start = center - d * (0.0225 + P.finger_half_thickness_m + P.clearance_m)
    down, pushed = sp.plan[1].position, sp.plan[2].position
    assert np.allclose(down, [*start, Z], atol=3e-3)
    assert np.allclose(pushed, [*end, Z], atol=1e-6)
    closing = quat_to_mat(sp.plan[2].quat)[:, 1]
    assert abs(closing[:2] @ d) < 1e-6  # the fingers' wide side faces the block
    assert all(w.gripper == 0.0 for w in sp.plan)


def test_a_trace_that_does_not_move_pushes_nothing():
    p = [0.45, 0.0, Z]
    sp = PushSkill().plan(synthetic_lift((0.5, 0.0), 0.045, (0.02, 0.02), [p, p, p]), {}, ROBOT)
    assert "trace_no_motion" in sp.flags and sp.failure == "none"
    assert min(w.position[2] for w in sp.plan) > 0.045 + 0.03  # stays well above the block


def test_bad_traces_are_classified_not_raised():
    one = PushSkill().plan(synthetic_lift((0.5, 0.0), 0.04, (0.02, 0.02), [[0.45, 0.0, Z]]), {}, ROBOT)
    assert one.failure == "invalid_output"
    up = [[0.45, 0.0, 1.5], [0.5, 0.0, 1.6]]  # rays that never come down to the pushing plane
    sky = PushSkill().plan(synthetic_lift((0.5, 0.0), 0.04, (0.02, 0.02), up), {}, ROBOT)
    assert sky.failure == "unreachable"


def test_pushing_to_a_decoy_mark_fails_and_the_expert_path_goes_through_the_block():
    task = make_task("push_to_target")
    seed = next(s for s in range(20) if task.build(s).state.decoys)
    ep = task.build(seed)
    s = ep.state
    trace = task.expert(ep).trace_world
    d = (trace[-1, :2] - trace[0, :2]) / np.linalg.norm(trace[-1, :2] - trace[0, :2])
    assert np.dot(s.block_xy0 - trace[0, :2], d) > s.block_size[0] / 2  # starts behind the block
    assert np.allclose(trace[:, 2], TABLE_TOP_Z + Z)
    decoy = np.array(s.decoys[0].xy)
    d = (decoy - s.block_xy0) / np.linalg.norm(decoy - s.block_xy0)
    half = s.block_size[0] / 2 + P.finger_half_thickness_m
    plan, _ = push_plan(s.block_xy0 - d * (half + P.clearance_m), decoy - d * half, 0.06, TABLE_TOP_Z,
                       retreat_world=ep.robot.retreat_position)
    res = execute(ep.model, ep.data, plan, ep.robot, ExecConfig(max_time=task.horizon_s))
    out = task.evaluate(ep)
    assert res.status == "ok" and not out.success
    assert np.linalg.norm(ep.data.xpos[s.block_body, :2] - decoy) < 0.03  # it did reach the decoy


def test_task_skill_params_override_the_pushing_height_and_unknown_keys_raise():
    trace = [[0.42, 0.0, 0.03], [0.5, 0.0, 0.03], [0.6, 0.0, 0.03]]
    lift = synthetic_lift((0.5, 0.0), 0.045, (0.02, 0.02), trace)
    sp = PushSkill().plan(lift, {"push_height_m": 0.03}, ROBOT)
    assert np.isclose(sp.plan[2].position[2], 0.03) and np.allclose(sp.plan[2].position[:2], [0.6, 0.0])
    with pytest.raises(ValueError, match=r"\['bogus'\].*valid:.*push_height_m"):
        PushSkill().plan(lift, {"push_height_m": 0.03, "bogus": 1}, ROBOT)


def test_the_push_ends_at_the_robots_retreat_position():
    trace = [[0.42, 0.0, Z], [0.6, 0.0, Z]]
    robot = ROBOT._replace(retreat_position=(0.3, -0.1, 0.5))
    sp = PushSkill().plan(synthetic_lift((0.5, 0.0), 0.045, (0.02, 0.02), trace), {}, robot)
    assert np.array_equal(sp.plan[-1].position, [0.3, -0.1, 0.5])
