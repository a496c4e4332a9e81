"""The press skill's trace contract and the press_button scene's springs and decoys."""

import numpy as np

from skill_lifts import ROBOT, synthetic_lift
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.skills.press import PressParams, PressSkill, heights_on_vertical, press_plan
from sim2d3d.tasks.registry import make_task

P = PressParams()
XY, TOP = np.array([0.52, 0.08]), 0.05


def _lift(trace):
    return synthetic_lift(XY, TOP, (0.012, 0.012), trace, yaw=0.0, step=0.002)


def test_rays_are_lifted_onto_the_vertical_through_the_button():
    pts = np.array([[*XY, 0.11], [*XY, 0.045], [*XY, 0.2]])
    assert np.allclose(heights_on_vertical(_lift(pts), XY), pts[:, 2], atol=1e-9)


def test_press_goes_where_the_box_says_and_as_deep_as_the_trace_says():
    tcp_bottom = TOP - 0.01 + P.fingertip_below_tcp_m
    above = [XY[0] + 0.004, XY[1], TOP + 0.07]  # a slightly misplaced trace: the box fixes x, y
    sp = PressSkill().plan(_lift([above, [*XY, tcp_bottom], above]), {}, ROBOT)
    assert sp.failure == "none" and sp.flags == ()
    low = min(sp.plan, key=lambda w: w.position[2]).position
    assert np.allclose(low[:2], XY, atol=1e-3)
    assert abs(low[2] - tcp_bottom) < 1e-3
    assert all(w.gripper == 0.0 for w in sp.plan)


def test_a_trace_above_the_top_presses_nothing_and_a_deep_one_is_clamped():
    above = [*XY, TOP + 0.07]
    idle = PressSkill().plan(_lift([above, above, above]), {}, ROBOT)
    assert "trace_no_press" in idle.flags
    assert min(w.position[2] for w in idle.plan) - P.fingertip_below_tcp_m >= TOP
    deep = PressSkill().plan(_lift([above, [*XY, TOP - 0.1], above]), {}, ROBOT)
    assert "press_clamped" in deep.flags
    assert min(w.position[2] for w in deep.plan) - P.fingertip_below_tcp_m >= TOP - P.max_press_m - 1e-9
    empty = PressSkill().plan(synthetic_lift(XY, 0.0, (0.01, 0.01), [above, above]), {}, ROBOT)
    assert empty.failure == "invalid_output" and "no_object_in_box" in empty.flags


def _press(task, ep, k, depth):
    """Plan pressing button k `depth` below its cap top (privileged pose, like the expert)."""
    mj = ep.data.xpos[ep.state.button_body_ids[k]]
    top = float(mj[2]) + task.config.protrusion_m
    return press_plan(mj[:2].copy(), top, top - depth + P.fingertip_below_tcp_m,
                      retreat_world=ep.robot.retreat_position)[0]


def test_a_decoy_press_fails_even_with_the_right_one_and_buttons_spring_back():
    task = make_task("press_button")
    ep = task.build(3)
    s, t = ep.state, ep.state.target
    decoy = (t + 1) % len(s.colors)
    plan = _press(task, ep, decoy, 0.012)[:3] + _press(task, ep, t, 0.012)
    res = execute(ep.model, ep.data, plan, ep.robot, ExecConfig(max_time=task.horizon_s),
                  on_control_step=lambda m, d, _: task.on_control_step(ep))
    out = task.evaluate(ep)
    assert res.status == "ok"
    travel = s.max_travel.travel_m
    assert travel[t] >= task.config.threshold_m and travel[decoy] >= task.config.threshold_m
    assert not out.success and out.details["decoy_pressed"]
    assert np.all(-ep.data.qpos[s.button_qadr] < 1e-3)  # released buttons are back up


def test_a_shallow_press_is_not_a_press():
    task = make_task("press_button")
    ep = task.build(4)
    plan = _press(task, ep, ep.state.target, 0.5 * task.config.threshold_m)
    execute(ep.model, ep.data, plan, ep.robot, ExecConfig(max_time=task.horizon_s),
            on_control_step=lambda m, d, _: task.on_control_step(ep))
    out = task.evaluate(ep)
    assert not out.success and 0.2 < out.measure < 1.0
