"""pick_place skill: parameter validation and the trace -> plan contract (fast, no physics)."""

import numpy as np
import pytest

from skill_lifts import ROBOT
from sim2d3d.lift.depth import LiftResult
from sim2d3d.skills import get_skill
from sim2d3d.skills.pick_place import GraspGeometry, PickPlaceParams, grasp_offset, pick_place_plan


def _lift(trace_dirs, box_pts):
    return LiftResult(np.array([0, 0, 10, 10.0]), box_pts, 0.0, np.zeros((len(trace_dirs), 2)),
                      np.zeros((len(trace_dirs), 3)), np.array([1.0, 0.0, 1.0]), trace_dirs, ())


def test_params_validate_and_name_valid_choices():
    with pytest.raises(ValueError, match="place"):
        PickPlaceParams(mode="throw")
    with pytest.raises(ValueError, match="valid"):
        PickPlaceParams.resolve({"nope": 1})
    with pytest.raises(ValueError, match="valid"):
        get_skill("pick_place").plan(_lift(np.zeros((2, 3)), np.zeros((0, 3))), {"nope": 1}, ROBOT)


def test_release_lies_on_the_documented_plane_and_bad_input_is_flagged():
    xs, ys = np.meshgrid(np.linspace(0.43, 0.47, 9), np.linspace(-0.22, -0.18, 9))
    top = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.04)])
    target = np.array([0.5, 0.1, 0.0])
    p = PickPlaceParams(place_height_m=0.02)
    z_rel = 0.02 + grasp_offset(0.04, p)
    pts = np.array([[0.45, -0.2, grasp_offset(0.04, p)], [0.5, 0.1, z_rel]])
    dirs = pts - [1.0, 0.0, 1.0]
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    out = get_skill("pick_place").plan(_lift(dirs, top), {"place_height_m": 0.02}, ROBOT)
    assert out.failure == "none"
    np.testing.assert_allclose(out.path_world[-1], [target[0], target[1], z_rel], atol=1e-6)
    np.testing.assert_allclose(out.path_world[0][:2], [0.45, -0.2], atol=3e-3)
    assert get_skill("pick_place").plan(_lift(dirs[:1], top), {}, ROBOT).failure == "invalid_output"
    assert get_skill("pick_place").plan(_lift(dirs, np.zeros((0, 3))), {}, ROBOT).failure == "invalid_output"


def test_insert_mode_descends_slowly_before_release():
    geom = GraspGeometry(np.array([0.45, -0.2]), 0.0, 0.07, 0.0)
    p = PickPlaceParams(mode="insert", grasp_from_top_m=0.014, insert_speed=0.02)
    plan, _ = pick_place_plan(geom, np.zeros((0, 2)), np.array([0.55, 0.05]), p,
                               retreat_world=ROBOT.retreat_position)
    slow = [w for w in plan if w.speed == 0.02]
    assert len(slow) == 1 and slow[0].gripper == 0.0
