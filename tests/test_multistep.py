"""Multi-step scenes (put_both_in_bowl, drawer_then_place): one trace per round with the same
instruction; the step, its skill and its ground truth follow the current state."""

import mujoco
import numpy as np
import pytest

from sim2d3d.camera import camera_intrinsics, camera_pose, project
from sim2d3d.config import load_config
from sim2d3d.parsing.coords import pixels_to_canonical
from sim2d3d.pipeline import run_episode
from sim2d3d.results import EpisodeResult
from sim2d3d.tasks.base import TABLE_TOP_Z, Task
from sim2d3d.tasks.library_objects import drawn_geom_ids
from sim2d3d.tasks.registry import make_task, scene_names, task_class

MULTI = ("put_both_in_bowl", "drawer_then_place")


def test_multi_step_scenes_need_two_rounds_and_the_others_one():
    steps = {s: len(task_class(s).config_class.steps) for s in scene_names()
             if getattr(task_class(s), "family", "") == "sequence"}
    assert {s: task_class(s).min_rounds for s in scene_names()} == {s: 2 if s in MULTI else steps.get(s, 1)
                                                                    for s in scene_names()}
    with pytest.raises(ValueError, match="min_rounds"):
        type("Bad", (task_class("put_in_bowl"),), {"min_rounds": 0}, name="bad_rounds")


def _canonical(ep, p_world, size=(640, 480)):
    """A world point [m] in the image of the episode's camera, canonical [0, 1000)."""
    K = camera_intrinsics(ep.model, ep.camera, *size)
    px, _ = project(np.asarray(p_world, float).reshape(1, 3), K, camera_pose(ep.model, ep.data, ep.camera))
    return pixels_to_canonical(px, size)[0]


def _inside(box, p) -> bool:
    return box[0] <= p[0] <= box[2] and box[1] <= p[1] <= box[3]


@pytest.mark.parametrize("scene", MULTI)
def test_one_round_does_the_first_step_only_and_two_finish(scene):
    one = run_episode(load_config([f"scene={scene}", "seed=1", "rounds=1"]), pictures=False).result
    first = {"put_both_in_bowl": 6, "drawer_then_place": 4}[scene]  # the first step's subgoals
    assert list(one.subgoals.values()) == [True] * first + [False] * (len(one.subgoals) - first), one.subgoals
    assert not one.success and one.progress == round(first / (len(one.subgoals) + 1), 6)  # success: the last stage
    assert 0.45 <= one.measure <= 0.55, one.measure  # one of two steps physically done
    two = run_episode(load_config([f"scene={scene}", "seed=1", "rounds=3"]), pictures=False).result
    assert two.success and two.success_round == 2 and len(two.rounds) == 2
    assert all(two.subgoals.values())
    steps = {"put_both_in_bowl": ["pick_place", "pick_place"], "drawer_then_place": ["pull", "pick_place"]}[scene]
    assert [r.skill for r in two.rounds] == steps  # the skill each round's state called for
    assert [r.skill for r in EpisodeResult.from_json(two.to_json()).rounds] == steps


@pytest.mark.parametrize("seed", [4, 5])
def test_each_rounds_box_is_the_object_its_step_acts_on(seed):
    """Round 1 boxes block_a / the handle, round 2 block_b / the block: the boxes hold the image of
    that object's centre (projected here from the poses `build` drew; round 2's objects had not moved)."""
    for scene, first, second in (("put_both_in_bowl", "block_a", "block_b"), ("drawer_then_place", "drawer_handle_bar",
                                                                              "block")):
        r = run_episode(load_config([f"scene={scene}", f"seed={seed}", "rounds=2"]), pictures=False).result
        assert r.success, (scene, seed, r.progress)
        ep = make_task(scene).build(seed)
        if scene == "put_both_in_bowl":  # library blocks: a block's centre is its body's centre of mass
            centre = {b: ep.data.xipos[ep.model.body(b).id] for b in (first, second)}
        else:  # the handle bar's geom; the library block's centre of mass
            centre = {first: ep.data.geom_xpos[ep.model.geom(first).id],
                      second: ep.data.xipos[ep.model.body(second).id]}
        b1, b2 = (np.asarray(rnd.ground_truth.box) for rnd in r.rounds)
        assert _inside(b1, _canonical(ep, centre[first])) and not _inside(b1, _canonical(ep, centre[second]))
        assert _inside(b2, _canonical(ep, centre[second])) and not _inside(b2, _canonical(ep, centre[first]))
        assert r.ground_truth.box == r.rounds[0].ground_truth.box


def _put(ep, body, xyz):
    """Moves a free body to `xyz` [m] (upright) and updates the kinematics."""
    adr = ep.model.jnt_qposadr[ep.model.body(body).jntadr[0]]
    ep.data.qpos[adr:adr + 7] = [*xyz, 1, 0, 0, 0]
    mujoco.mj_forward(ep.model, ep.data)


def test_put_both_plans_the_block_still_outside_from_where_it_lies():
    task = make_task("put_both_in_bowl")
    ep = task.build(2)
    s = ep.state
    side = np.sign(s.block_xy["block_b"][1] - s.bowl_xy[1])
    _put(ep, "block_b", [*(s.bowl_xy + [0, side * 0.03]), 0.03])  # the model put the second-named block in first
    assert task.affordance_for(ep) == drawn_geom_ids(ep.model, "block_a")
    assert task.evaluate(ep).details["block_b"]["inside"]
    moved = s.block_xy["block_a"] + [0.03, -0.02 * side]
    _put(ep, "block_a", [*moved, TABLE_TOP_Z])  # and nudged the other one (a library block's origin: its bottom)
    trace = task.expert(ep).trace_world
    np.testing.assert_allclose(trace[0, :2], moved, atol=1e-9)  # grasped where it lies now
    assert np.sign(trace[-1, 1] - s.bowl_xy[1]) == -side  # released on the bowl's free half
    assert np.hypot(*(trace[-1, :2] - s.bowl_xy)) < s.bowl_floor_radius
    start, now = (float(np.hypot(*(xy - s.bowl_xy))) for xy in (s.block_xy["block_a"], moved))
    out = task.outcome(ep)
    assert not out.success
    assert out.measure == pytest.approx(0.5 + 0.5 * np.clip((start - now) / (start - s.bowl_floor_radius), 0, 1))


def test_drawer_then_place_switches_skill_and_box_when_the_drawer_is_open():
    task = make_task("drawer_then_place")
    ep = task.build(3)
    c, m = task.config, ep.model
    adr = m.jnt_qposadr[m.joint("drawer_slide").id]
    handle = ep.affordance_geom_ids
    steps = ((0.0, "pull"), (0.5 * c.open_fraction * c.travel, "pull"), (c.open_fraction * c.travel, "pick_place"))
    for opening, skill in steps:
        ep.data.qpos[adr] = opening
        mujoco.mj_forward(m, ep.data)
        assert task.skill_for(ep) == skill
        trace = task.expert(ep).trace_world
        if skill == "pull":  # from the bar where it is now, to the expert's pull target
            assert task.affordance_for(ep) == handle
            bar = ep.data.geom_xpos[m.geom("drawer_handle_bar").id]
            np.testing.assert_allclose(trace[0, :2], bar[:2], atol=1e-9)
            np.testing.assert_allclose(np.linalg.norm(trace[-1] - trace[0]), c.pull_fraction * c.travel - opening,
                                       atol=1e-9)
        else:  # the block from where it lies into the drawer's open part
            assert task.affordance_for(ep) == drawn_geom_ids(m, "block")  # the library block's drawn meshes
            np.testing.assert_allclose(trace[0, :2], ep.data.xipos[m.body("block").id][:2], atol=1e-9)
            assert task.skill_params(ep)["place_height_m"] == c.release_height_m


def test_a_block_dropped_into_the_open_drawer_is_inside_and_one_beside_it_is_not():
    task = make_task("drawer_then_place")
    ep = task.build(0)
    m, c = ep.model, task.config
    ep.data.qpos[m.jnt_qposadr[m.joint("drawer_slide").id]] = c.pull_fraction * c.travel
    mujoco.mj_forward(m, ep.data)
    centre = task._open_part_centre(ep)
    _put(ep, "block", [*centre, 0.2])
    for _ in range(1500):  # 3 s of physics: it falls into the drawer's box and rests on its floor
        mujoco.mj_step(m, ep.data)
    out = task.evaluate(ep)
    assert out.success and out.details["block_in_drawer"]
    assert ep.data.xpos[m.body("block").id][2] > task.config.plinth[0]  # held by the floor, not on the table
    n = ep.state.cabinet.normal[:2]
    _put(ep, "block", [*(centre + 0.2 * n), TABLE_TOP_Z])  # on the table in front of it (its origin: its bottom)
    assert not task.evaluate(ep).success


def test_task_base_defaults_are_the_declared_skill_and_the_episode_affordance():
    task = make_task("put_in_bowl")
    ep = task.build(0)
    assert task.skill_for(ep) == task.skill == "pick_place" and task.affordance_for(ep) == ep.affordance_geom_ids
    assert Task.min_rounds == 1
