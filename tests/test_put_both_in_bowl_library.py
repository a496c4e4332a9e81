"""put_both_in_bowl dressed from the object library: library blocks, bowl and clutter (no bare
primitives), the library's words in the instruction, and the bowl's own rim and inside in the
success test, the release height and the release slots."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog
from sim2d3d.tasks import palette
from sim2d3d.tasks.library_objects import bowl_shape, drawn_geom_ids
from sim2d3d.tasks.registry import make_task

SEEDS = range(5)
BLOCKS = ("block_a", "block_b")


@pytest.fixture(scope="module")
def episodes():
    task = make_task("put_both_in_bowl")
    return task, [task.build(s) for s in SEEDS]


def test_every_object_is_a_library_object(episodes):
    _, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        assert catalog.load(s.bowl_object).category == "bowl"
        assert all(catalog.load(s.block_object[b]).category == "block" for b in BLOCKS)
        assert all(catalog.load(p.shape).category == "block" for p in s.decoys)
        assert all(catalog.load(p.shape).category not in ("block", "bowl") for p in s.distractors)
        for name in [*BLOCKS, "bowl", *(p.name for p in (*s.decoys, *s.distractors))]:
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)  # the library's geoms only
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) < 0  # no bare primitive named after it
            assert drawn_geom_ids(m, name)
        assert ep.affordance_geom_ids == drawn_geom_ids(m, "block_a")


def test_the_instruction_names_the_blocks_and_the_library_bowl(episodes):
    _, eps = episodes
    for ep in eps:
        a, b, phrase = (ep.attributes[k] for k in ("color_a", "color_b", "bowl"))
        assert ep.instruction == f"Put the {a} and the {b} block in the {phrase}"
        d = catalog.load(ep.state.bowl_object)
        assert phrase.endswith(d.nouns[0]) and set(phrase.split()[:-1]) <= set(d.adjectives) | set(palette.COLORS)
        colours = [a, b, *(p.color for p in ep.state.decoys)]
        assert len(set(colours)) == len(colours)  # each named block's colour is unique on the table


def test_rim_inside_and_blocks_come_from_the_library(episodes):
    task, eps = episodes
    for ep in eps:
        s = ep.state
        shape = bowl_shape(s.bowl_object)
        assert (s.bowl_radius, s.bowl_rim_height, s.bowl_floor_radius) == (
            shape.rim_radius, shape.rim_height, shape.inner_radius)
        assert task.skill_params(ep)["place_height_m"] == pytest.approx(shape.rim_height + task.config.release_above_rim_m)
        for b in BLOCKS:
            assert np.allclose(s.block_half[b] * 2, catalog.build(mujoco.MjSpec(), s.block_object[b]).size)
            assert task.expert(ep).trace_world is not None


def _put(ep, body, xyz):
    adr = ep.model.jnt_qposadr[ep.model.body(body).jntadr[0]]
    ep.data.qpos[adr:adr + 7] = [*xyz, 1, 0, 0, 0]
    mujoco.mj_forward(ep.model, ep.data)


def test_inside_reads_the_bowl_where_it_is_now():
    task = make_task("put_both_in_bowl")
    ep = task.build(3)
    s = ep.state
    floor = bowl_shape(s.bowl_object).floor_height
    _put(ep, "block_a", [*s.bowl_xy, floor])
    assert task._inside(ep, "block_a")
    _put(ep, "block_a", [*s.bowl_xy, s.bowl_rim_height + 0.01])  # over it, above the rim
    assert not task._inside(ep, "block_a")
    moved = s.bowl_xy + [0.08, 0.0]
    _put(ep, "bowl", [*moved, 0.0])  # the free bowl pushed 8 cm
    _put(ep, "block_a", [*s.bowl_xy, floor])  # where the bowl was
    assert not task._inside(ep, "block_a")
    _put(ep, "block_a", [*moved, floor])
    assert task._inside(ep, "block_a")
    release = task._release_xy(ep, "block_b")  # the second block goes into the bowl where it is now
    assert np.hypot(*(release - moved)) < s.bowl_floor_radius


def test_bad_object_choices_are_one_clear_error():
    from scenes.put_both_in_bowl.task import PutBothInBowlConfig

    for kw, msg in ((dict(bowls=("bowl_blue",)), "narrower inside than min_inner_radius_m"),
                    (dict(bowls=("mug_red",)), "not a revolved container"),
                    (dict(bowls=("bowl_wood:teal",)), "library bowl"),
                    (dict(bowls=()), "at least one library bowl"),
                    (dict(blocks=("block_red", "rock")), "blocks must name library objects"),
                    (dict(decoy_blocks=()), "decoy_blocks must name")):
        with pytest.raises(ValueError, match=msg):
            PutBothInBowlConfig(**kw)


def test_scene_objects_carry_the_library_categories(episodes):
    task, eps = episodes
    for ep in eps:
        objs = {o.name: o for o in task.scene_objects(ep)}
        assert objs["block_a"].category == objs["block_b"].category == "block" and objs["bowl"].category == "bowl"
        for p in (*ep.state.decoys, *ep.state.distractors):
            assert objs[p.name].category == catalog.load(p.shape).category, p
        assert "object" not in {o.category for o in objs.values()}
