"""The compliant insertion (skills.insert): the wiggle's probes, a search that finds a hole off the release point
across the fingers, the plans that use it (the insert family) and those that keep the straight descent, and a
square peg released 5 mm off its hole's centre that still goes in."""

import numpy as np
import pytest
from contact_fakes import Board, FakeServo

from sim2d3d.execute.contact import spiral_search, wiggle_offsets
from sim2d3d.execute.interpolate import Pose
from sim2d3d.skills.insert import COMPLIANT_STEP_M


@pytest.mark.parametrize("across", [(1.0, 0.0), (0.6, -0.8)])
def test_the_wiggle_probes_every_grid_point_in_its_radius_once_the_row_across_the_fingers_first(across):
    r, step = 0.006, 0.0025
    off = wiggle_offsets(r, step, across)
    u = np.asarray(across) / np.linalg.norm(across)
    a, b = off @ u, off @ np.array([-u[1], u[0]])  # along / beside the row across the fingers
    assert np.allclose(off[0], 0.0) and np.all(np.linalg.norm(off, axis=1) <= r + 1e-12)
    assert np.allclose(a / step, np.round(a / step)) and np.allclose(b / step, np.round(b / step))
    brute = {(i, j) for i in range(-5, 6) for j in range(-5, 6) if np.hypot(i, j) * step <= r + 1e-12}
    assert sorted(zip(np.round(a / step).astype(int), np.round(b / step).astype(int))) == sorted(brute)
    row = np.isclose(b, 0.0)
    assert row[:int(row.sum())].all()  # the row first ...
    assert np.all(np.diff(np.abs(a[row])) >= -1e-12) and a[1] > 0 > a[2]  # ... nearest first, both sides
    assert np.all(np.diff(np.abs(np.round(b / step))) >= 0)  # then the rows beside it, nearer ones first


def test_the_search_finds_a_hole_off_the_release_across_the_fingers_within_its_radius():
    """A hole 4.5 mm off along the hand's axis across the fingers (1.2 mm wide a side): every probe stays in the
    radius about the goal, and the search ends at a descent that went through, the offset inside the hole."""
    q = np.array([0.0, 1.0, 0.0, 0.0])
    goal = Pose(np.array([0.5, 0.0, 0.05]), q)
    across = np.array([0.6, 0.8])
    hole = goal.pos[:2] - 0.0045 * across
    servo = FakeServo(max_time=30.0)
    board = Board(servo, 0.08, hole, 0.0012, floor_z=0.0)
    offsets = wiggle_offsets(0.006, COMPLIANT_STEP_M, across)
    end, off = spiral_search(servo, 0, Pose(goal.pos + [0.0, 0.0, 0.05], q), goal, 0.025, 1.0, board, 2.5, 0.006,
                             offsets=offsets)
    assert off is not None and np.linalg.norm(goal.pos[:2] + off - hole) < 0.0012
    assert np.allclose(end.pos, goal.pos + [*off, 0.0])
    t = np.array(servo.targets)
    assert np.all(np.linalg.norm(t[:, :2] - goal.pos[:2], axis=1) <= 0.006 + 1e-9)
    assert not any(np.allclose(off, o) for o in offsets[5:])  # found on the row across the fingers


def test_the_insert_family_descends_compliantly_and_insert_round_peg_straight():
    from skill_lifts import ROBOT, synthetic_lift

    from sim2d3d.skills import get_skill
    from sim2d3d.skills.pick_place import PickPlaceParams
    from sim2d3d.tasks.registry import make_task

    lift = synthetic_lift((0.45, 0.2), 0.07, (0.02, 0.02), [[0.45, 0.2, 0.03], [0.55, 0.0, 0.06]])
    skill = get_skill("pick_place")
    for scene, compliant in (("insert_square_peg", True), ("insert_peg_in_board", True), ("insert_round_peg", False)):
        task = make_task(scene)
        params = task.skill_params(None)  # task constants: the skill reads no state
        plan = skill.plan(lift, params, ROBOT).plan
        k = next(i for i, w in enumerate(plan) if w.gripper == 1.0 and i > 3) - 1  # the descent, before the open
        down, hover = plan[k], plan[k - 1]
        clear = PickPlaceParams().insert_guard_clear_m if compliant else 0.0
        assert hover.position[2] - down.position[2] == pytest.approx(params["insert_hover_m"] + clear)
        if compliant:
            assert down.stop_force_n > 0 and down.search_step_m == COMPLIANT_STEP_M
            assert down.search_radius_m == params["compliant_radius_m"] == task.config.search_radius_m
        else:
            assert down.stop_force_n == down.search_radius_m == down.search_step_m == 0.0
    refined = skill.plan(lift, params | {"compliant_radius_m": 0.006}, ROBOT, assist="refined").plan
    assert [w.search_step_m for w in refined if w.stop_force_n > 0] == [0.0]  # refined searches its own pattern
    with pytest.raises(ValueError, match="compliant_radius_m"):
        PickPlaceParams.resolve({"compliant_radius_m": -0.001})
    from sim2d3d.families.insert import InsertConfig

    with pytest.raises(ValueError, match="search_radius_m"):
        InsertConfig(search_radius_m=-0.001)


def test_a_square_peg_released_5_mm_off_its_hole_across_the_fingers_still_goes_in():
    """The expert's plan on one seed, its release (and what follows it there) moved 5 mm across the fingers (the
    clearance: 3.5 mm a side): with the descent made straight the peg wedges on the lid's edge, short of the band;
    the compliant descent's peg goes in."""
    from sim2d3d.execute import ExecConfig, execute
    from sim2d3d.execute.plan import quat_to_mat
    from sim2d3d.tasks.registry import make_task

    task = make_task("insert_square_peg")
    for compliant in (False, True):
        ep = task.build(5003)
        plan = task.expert(ep).plan
        k = next(i for i, w in enumerate(plan) if w.search_step_m > 0)
        shift = np.array([*(0.005 * quat_to_mat(plan[k].quat)[:2, 0]), 0.0])
        moved = [w._replace(position=np.asarray(w.position) + shift) if i >= k - 1 and np.allclose(
            w.position[:2], plan[k].position[:2]) else w for i, w in enumerate(plan)]
        if not compliant:
            moved[k] = moved[k]._replace(stop_force_n=0.0, search_radius_m=0.0, search_step_m=0.0)
        res = execute(ep.model, ep.data, moved, ep.robot, ExecConfig(max_time=task.horizon_s),
                      on_control_step=lambda m, d, t: task.control_step(ep))
        out = task.evaluate(ep)
        assert res.ok and out.success == compliant, out.details
        assert (out.details["depth_below_top_m"] >= task.config.insert_depth_m) == compliant
