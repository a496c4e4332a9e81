"""put_in_bowl dressed from the object library: what it shows (library bowls, tinted toy blocks,
library clutter, no bare primitives), what it says (the library's words), and that its geometry —
rim, inside, affordance box — is the library object's, not constants."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog
from sim2d3d.pipeline.observe import distractor_geom_ids
from sim2d3d.render.renderer import SceneRenderer
from sim2d3d.tasks import palette
from sim2d3d.tasks.groundtruth import box_from_segmentation
from sim2d3d.tasks.library_objects import bowl_shape, describe, drawn_geom_ids
from sim2d3d.tasks.registry import make_task

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("put_in_bowl")
    return task, [task.build(s) for s in SEEDS]


def _library_bodies(ep):
    s = ep.state
    return ["block", "bowl", *(p.name for p in s.decoys), *(p.name for p in s.distractors)]


def test_every_object_is_a_library_object(episodes):
    _, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        assert catalog.load(s.block_object).category == "block" and catalog.load(s.bowl_object).category == "bowl"
        for p in (*s.decoys, *s.distractors):
            assert p.shape in catalog.names()  # the library object it is
        assert all(catalog.load(p.shape).category == "block" for p in s.decoys)
        assert all(catalog.load(p.shape).category not in ("block", "bowl") for p in s.distractors)
        for name in _library_bodies(ep):
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)  # the library's geoms only
            assert drawn_geom_ids(m, name)  # drawn by library meshes: `<name>/visual<k>`
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) < 0  # no bare primitive named after it


def test_the_instruction_names_them_with_the_librarys_words(episodes):
    _, eps = episodes
    bowls = set()
    for ep in eps:
        s, colour = ep.state, ep.attributes["color"]
        phrase = ep.attributes["bowl"]
        assert ep.instruction == f"Put the {colour} block in the {phrase}"
        d = catalog.load(s.bowl_object)
        assert phrase.endswith(d.nouns[0]) and any(w in phrase.split() for w in ("ceramic", "wooden"))
        assert set(phrase.split()[:-1]) <= set(d.adjectives) | set(palette.COLORS)
        bowls.add(phrase)
        colours = [colour, *(p.color for p in s.decoys)]
        assert len(set(colours)) == len(colours)  # the named block's colour is unique on the table
    assert len(bowls) >= 3  # bowls and glazes vary with the seed


def test_rim_and_inside_come_from_the_bowl(episodes):
    task, eps = episodes
    for ep in eps:
        s, m = ep.state, ep.model
        shape = bowl_shape(s.bowl_object)
        assert (s.bowl_radius, s.bowl_rim_height, s.bowl_floor_radius) == (
            shape.rim_radius, shape.rim_height, shape.inner_radius)
        built = catalog.build(mujoco.MjSpec(), s.bowl_object, pos=(0.0, 0.0, 0.0))  # its drawn mesh, measured
        assert shape.floor_height < shape.rim_height and 0.4 * shape.rim_radius < shape.inner_radius < shape.rim_radius
        assert task.skill_params(ep)["place_height_m"] == pytest.approx(shape.rim_height + task.config.release_above_rim_m)
        assert built.top_z == pytest.approx(shape.rim_height) and built.size[0] == pytest.approx(2 * shape.rim_radius)
        assert np.allclose(ep.data.xpos[m.body("bowl").id], [*s.bowl_xy, 0.0])  # stands on the table
        assert np.allclose(s.block_half * 2, catalog.build(mujoco.MjSpec(), s.block_object).size)


def test_bowl_shape_values_and_refusals():
    b = bowl_shape("bowl_blue")
    assert (b.rim_radius, b.rim_height, b.floor_height) == (0.07, 0.0609, 0.011)
    assert 0.0355 < b.inner_radius < 0.0594  # between the floor's edge and the inside at the rim
    with pytest.raises(ValueError, match="not a revolved container"):
        bowl_shape("mug_red")
    assert describe("bowl_blue") == "blue ceramic bowl" and describe("bowl_white", "green") == "green ceramic bowl"
    assert describe("bowl_wood") == "brown wooden bowl"


def _put(ep, body, xyz):
    adr = ep.model.jnt_qposadr[ep.model.body(body).jntadr[0]]
    ep.data.qpos[adr:adr + 3] = xyz
    ep.data.qpos[adr + 3:adr + 7] = [1, 0, 0, 0]
    mujoco.mj_forward(ep.model, ep.data)


def test_inside_reads_the_bowl_where_it_is_now():
    task = make_task("put_in_bowl")
    ep = task.build(3)
    s = ep.state
    floor = bowl_shape(s.bowl_object).floor_height
    _put(ep, "block", [*s.bowl_xy, floor])
    assert task._inside(ep)
    out = s.bowl_xy + [0, s.bowl_radius + s.block_half[1] + 0.01]
    _put(ep, "block", [*out, 0.0])  # beside the bowl on the table
    assert not task._inside(ep) and not task.evaluate(ep).success
    _put(ep, "block", [*s.bowl_xy, s.bowl_rim_height + 0.01])  # over it, above the rim
    assert not task._inside(ep)
    moved = s.bowl_xy + [0.06, 0.0]
    _put(ep, "bowl", [*moved, 0.0])  # the free bowl pushed 6 cm
    _put(ep, "block", [*s.bowl_xy, floor])  # where the bowl was: now on the table beside it
    assert not task._inside(ep)
    _put(ep, "block", [*moved, floor])
    assert task._inside(ep) and task.evaluate(ep).success
    assert np.allclose(task.replan_state(ep).bowl_xy, moved, atol=1e-9)  # a later round aims at it there


def test_affordance_box_is_the_visible_block_mesh_and_colliders_are_not_drawn(episodes):
    _, eps = episodes
    for ep in eps[:3]:
        m = ep.model
        block = catalog.load(ep.state.block_object)
        ids = set(ep.affordance_geom_ids)
        assert ids == set(drawn_geom_ids(m, "block")) == {m.geom(f"block/visual{k}").id for k in range(len(block.visual))}
        with SceneRenderer(m, 320, 240) as r:
            seg = r.render_all(ep.data, ep.camera, rgb=False).seg
        mask = np.isin(seg, list(ids))
        assert mask.sum() > 20
        rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
        assert np.array_equal(box_from_segmentation(seg, ids), [cols[0], rows[0], cols[-1] + 1, rows[-1] + 1])
        drawn = np.unique(seg[seg >= 0])
        assert not any(m.geom_group[g] == catalog.COLLISION_GROUP for g in drawn)
        for d, gids in zip(ep.state.distractors, distractor_geom_ids(ep)):  # ground truth boxes of the clutter
            assert set(gids) == set(drawn_geom_ids(m, d.name))


def test_bad_object_choices_are_one_clear_error():
    from scenes.put_in_bowl.task import PutInBowlConfig

    for kw, msg in ((dict(bowls=("mug_red",)), "not a revolved container"),
                    (dict(bowls=("bowl_blue:teal",)), "library bowl"),
                    (dict(bowls=("nope",)), "library bowl"),
                    (dict(blocks=("block_red", "rock")), "blocks must name library objects"),
                    (dict(distractor_objects=()), "distractor_objects must name"),
                    (dict(colors=("red", "blue")), r"colors needs 1 \+ n_decoy_blocks = 3")):
        with pytest.raises(ValueError, match=msg):
            PutInBowlConfig(**kw)


def test_scene_objects_carry_the_library_categories(episodes):
    """result.json's `objects`: each library object under its own category noun, never the fallback "object"."""
    task, eps = episodes
    for ep in eps:
        objs = {o.name: o for o in task.scene_objects(ep)}
        s = ep.state
        assert objs["block"].category == "block" and objs["bowl"].category == "bowl"
        for p in (*s.decoys, *s.distractors):
            assert objs[p.name].category == catalog.load(p.shape).category, p
        assert "object" not in {o.category for o in objs.values()}
