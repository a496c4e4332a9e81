"""place_next_to dressed from the object library: a library item, reference and decoy (no bare
primitives), the library's words, the footprints measured on the drawn meshes, the library grasp, and
the success test reading the reference where it is now (a lying item may roll on its side)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog
from sim2d3d.tasks import palette
from sim2d3d.tasks.library_objects import bowl_shape, drawn_geom_ids, foot_box, reach_radius
from sim2d3d.tasks.registry import make_task

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("place_next_to")
    return task, [task.build(s) for s in SEEDS]


def test_every_object_is_a_library_object(episodes):
    _, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        assert catalog.load(s.kind).grasp is not None
        assert catalog.load(s.target).category in ("bowl", "plate", "mug")
        for name in ["object", "target", "decoy", *(p.name for p in s.distractors)]:
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) < 0  # no bare primitive named after it
        assert ep.affordance_geom_ids == drawn_geom_ids(m, "object")


def test_the_instruction_uses_the_librarys_words_and_the_decoy_reads_differently(episodes):
    _, eps = episodes
    for ep in eps:
        s, a = ep.state, ep.attributes
        assert a["object"] == catalog.load(s.kind).nouns[0]
        assert ep.instruction == f"Move the {a['object']} next to the {a['target']}"
        d = catalog.load(s.target)
        assert a["target"].endswith(d.nouns[0]) and set(a["target"].split()[:-1]) <= set(d.adjectives) | set(palette.COLORS)
        assert s.decoy_words != a["target"] and s.decoy_words.endswith(catalog.load(s.decoy).nouns[0])


def test_footprints_come_from_the_drawn_meshes():
    mug, carrot, block = foot_box("mug_red"), foot_box("carrot"), foot_box("block_red")
    assert mug.centre[0] > 0.005 and mug.half[0] > mug.half[1]  # the handle shifts the mug's footprint
    assert carrot.half[0] > 4 * carrot.half[1] and abs(carrot.centre[0]) > 0.005
    np.testing.assert_allclose(block.half, [0.02, 0.02], atol=1e-6)  # a 4 cm cube, not its mesh's inertia box
    assert block.height == pytest.approx(0.04, abs=1e-6)
    assert reach_radius("bowl_blue") == bowl_shape("bowl_blue").rim_radius
    assert reach_radius("mug_red") == pytest.approx(np.hypot(*(np.abs(mug.centre) + mug.half)))


def test_the_expert_takes_the_item_at_the_librarys_grasp(episodes):
    task, eps = episodes
    for ep in eps:
        s = ep.state
        g = catalog.load(s.kind).grasp
        c, sn = np.cos(s.object_yaw), np.sin(s.object_yaw)
        point = s.object_xy + np.array([[c, -sn], [sn, c]]) @ np.asarray(g.point[:2])
        trace = task.expert(ep).trace_world
        np.testing.assert_allclose(trace[0, :2], point, atol=1e-9)
        assert trace[0, 2] == pytest.approx(g.point[2], abs=1e-6)  # the TCP at the grasp point's height
        assert task.skill_params(ep)["grasp_height_frac"] == task.config.grasp_height_frac  # answers: scene constants


def _put(ep, body, xyz, quat=(1, 0, 0, 0)):
    adr = ep.model.jnt_qposadr[ep.model.body(body).jntadr[0]]
    ep.data.qpos[adr:adr + 7] = [*xyz, *quat]
    mujoco.mj_forward(ep.model, ep.data)


def _lemon_seed(task):
    return next(s for s in range(100) if task.build(s).state.kind == "lemon")


def test_placement_reads_the_reference_where_it_is_now_and_a_lying_item_may_roll():
    task = make_task("place_next_to")
    ep = task.build(_lemon_seed(task))
    s = ep.state
    assert s.lying
    d = s.object_xy - s.target_xy
    spot = s.target_xy + d / np.linalg.norm(d) * (s.target_radius + 0.045 + 0.03)
    _put(ep, "object", [*spot, 0.0])
    gap, tilt, on_table = task._placement(ep)
    assert task.config.gap_band_m[0] <= gap <= task.config.gap_band_m[1] and tilt < 1 and on_table
    assert task._placed(ep)
    half = np.sqrt(0.5)
    _put(ep, "object", [*spot, 0.0], (half, half, 0, 0))  # rolled a quarter turn about its long axis: still lying
    assert task._placed(ep)
    # resting so, its origin (the unrolled lemon's bottom) stands half its width above the table: still on it
    lemon = foot_box("lemon")
    rolled_rest = lemon.half[1] - lemon.centre[1]  # body y turned to world z: its lowest point at the table
    assert rolled_rest > task.config.on_table_m
    _put(ep, "object", [*spot, rolled_rest], (half, half, 0, 0))
    assert task._placed(ep)
    _put(ep, "object", [*spot, rolled_rest + task.config.on_table_m + 0.005], (half, half, 0, 0))  # held above it
    assert not task._placed(ep)
    _put(ep, "object", [*spot, 0.0], (half, 0, half, 0))  # stood on its end: not lying any more
    assert not task._placed(ep)
    _put(ep, "object", [*spot, 0.0])
    _put(ep, "target", [*(s.target_xy - d / np.linalg.norm(d) * 0.1), 0.0])  # the free reference pushed 10 cm away
    assert not task._placed(ep)
    assert np.allclose(task.replan_state(ep).target_xy, ep.data.xpos[ep.model.body("target").id, :2])


def test_bad_object_choices_are_one_clear_error():
    from scenes.place_next_to.task import PlaceNextToConfig

    for kw, msg in ((dict(objects=("lemon", "rock")), "objects must name library objects"),
                    (dict(objects=("bowl_blue",)), "no library grasp"),
                    (dict(targets=("bowl_blue:teal",)), "library object"),
                    (dict(targets=()), "at least one library object"),
                    (dict(targets=("bowl_blue", "bowl_blue")), "at least two references"),
                    (dict(lying_objects=("rock",)), "lying_objects")):
        with pytest.raises(ValueError, match=msg):
            PlaceNextToConfig(**kw)


def test_scene_objects_carry_the_library_categories(episodes):
    task, eps = episodes
    for ep in eps:
        objs = {o.name: o for o in task.scene_objects(ep)}
        s = ep.state
        assert objs["object"].category == catalog.load(s.kind).category
        assert objs["target"].category == catalog.load(s.target).category
        assert objs["decoy"].category == catalog.load(s.decoy).category
        for p in s.distractors:
            assert objs[p.name].category == catalog.load(p.shape).category, p
        assert "object" not in {o.category for o in objs.values()}
