"""wipe_table dressed from the object library: the library's dish towel (tinted, its box collider the
wiper) and clutter, no bare primitives, the library's words, a spill drawn in code whose cells the
tracker counts, objects in view matching segmentation, and the expert, oracle and a do-nothing answer."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.pipeline import run_episode
from answers import FixedAnswer, default_answer
from sim2d3d.render.renderer import SceneRenderer
from sim2d3d.tasks import palette
from sim2d3d.tasks.groundtruth import box_from_segmentation
from sim2d3d.tasks.library_objects import drawn_geom_ids, footprint
from sim2d3d.tasks.registry import make_task
from sim2d3d.tasks.spill import RIM_BAND, SPILLS, SpillLook, SpillShape
from sim2d3d.tasks.stain import CELL_PREFIX

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("wipe_table")
    return task, [task.build(s) for s in SEEDS]


def test_every_object_is_a_library_object(episodes):
    task, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        assert all(p.shape in task.config.distractor_objects for p in s.distractors)
        for name in ["towel", *(p.name for p in s.distractors)]:
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)  # the library's geoms only
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) < 0  # no bare primitive named after it
        free = [m.body(b).name for b in range(1, m.nbody) if m.body_jntnum[b] and m.body_rootid[b] == b
                and m.jnt_type[m.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE]
        assert sorted(free) == sorted(["towel", *(p.name for p in s.distractors)])  # nothing else loose
        wiper = m.geom("towel/collision0").id  # the library's box collider is what wipes
        assert ep.state.tracker.wiper_geom == wiper and m.geom_type[wiper] == mujoco.mjtGeom.mjGEOM_BOX
        np.testing.assert_allclose(s.towel_size, 2 * m.geom_size[wiper])
        assert m.body_subtreemass[m.body("towel").id] == pytest.approx(task.config.towel_mass)


def test_the_instruction_names_the_towel_with_the_librarys_words(episodes):
    _, eps = episodes
    d = catalog.load("towel")
    colours = set()
    for ep in eps:
        colour, phrase = ep.attributes["color"], ep.attributes["towel"]
        assert ep.instruction == f"Wipe the stain off the table with the {phrase}"
        assert phrase == f"{colour} {d.nouns[0]}" and d.nouns[0] == "dish towel" and colour in palette.COLORS
        colours.add(colour)
    assert len(colours) >= 3  # drawn per seed


def test_clutter_stays_off_the_wiping_area(episodes):
    task, eps = episodes
    for ep in eps:
        s = ep.state
        reach = float(np.hypot(*s.stain.semi_axes))
        for p in s.distractors:
            xy = np.asarray(p.xy)
            r = 0.5 * float(np.hypot(*footprint(p.shape)[:2]))
            assert np.hypot(*(xy - s.stain.center_xy)) > reach + 0.06 + r  # clear of the spill
            assert np.hypot(*(xy - s.towel_xy)) > 0.1 + r  # and of the towel
            assert footprint(p.shape)[2] <= 0.11  # nothing the arm's wrist sweeps over


def test_the_spill_is_the_cells_the_tracker_counts(episodes):
    _, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        xy, depth = s.stain.cells()
        cells = [g for g in range(m.ngeom) if m.geom(g).name.startswith(CELL_PREFIX)]
        assert len(cells) == len(xy) == s.tracker.wiped.size and len(cells) > 30
        np.testing.assert_allclose(s.tracker.cell_xy, xy)
        assert all(m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0 for g in cells)
        # inside the rectangle the expert's strokes sweep (test_wipe_expert checks they cover it)
        assert np.all(np.abs(xy - s.stain.center_xy) <= np.asarray(s.stain.semi_axes) + 0.15 * s.stain.cell_size)
        alpha = m.geom_rgba[cells, 3]
        assert np.all(alpha[depth >= RIM_BAND] == 1.0) and np.all(alpha[depth < RIM_BAND] < 1.0)  # a soft rim
        assert ep.state.spill in SPILLS


def test_spill_shape_is_seeded_irregular_and_coffee_dries_to_a_ring():
    a = SpillShape((0.5, 0.0), (0.06, 0.07), seed=3)
    b = SpillShape((0.5, 0.0), (0.06, 0.07), seed=4)
    assert np.array_equal(a.cell_centers(), SpillShape((0.5, 0.0), (0.06, 0.07), seed=3).cell_centers())
    assert not np.array_equal(a.cell_centers(), b.cell_centers())
    # not an ellipse: the main blob's border radius (normalised) varies by more than the grid allows
    xy, depth = a.depth()
    ax, ay = (a.main_share * s for s in a.semi_axes)
    edge = np.abs(depth) < 0.05
    r = np.hypot(xy[0, edge] / ax, xy[1, edge] / ay)
    assert np.ptp(r) > 0.2
    cxy, cdepth = a.cells()
    rgba = SpillLook("coffee", 3).cell_rgba(cxy, cdepth)
    ring, centre = rgba[(cdepth > 0.02) & (cdepth < 0.15), :3].sum(1), rgba[cdepth > 0.5, :3].sum(1)
    assert ring.mean() < 0.85 * centre.mean()  # darker at the rim: pigment piles up where it dries
    juice = SpillLook("orange juice", 3).cell_rgba(cxy, cdepth)
    assert juice[cdepth < RIM_BAND, 3].max() < 1.0 and juice[cdepth >= RIM_BAND, 3].min() == 1.0
    for bad in (dict(cell_size=0.0), dict(semi_axes=(0.01, 0.06)), dict(wobble=0.7)):
        with pytest.raises(ValueError, match="SpillShape"):
            SpillShape(**{**dict(center_xy=(0.5, 0.0), semi_axes=(0.06, 0.07), seed=1), **bad})
    with pytest.raises(ValueError, match="coffee"):
        SpillLook("milk", 0)


def test_affordance_box_is_the_visible_towel_mesh(episodes):
    _, eps = episodes
    for ep in eps[:3]:
        m = ep.model
        ids = set(ep.affordance_geom_ids)
        pieces = len(catalog.load("towel").visual)  # the cloth and its stripes
        assert ids == set(drawn_geom_ids(m, "towel")) == {m.geom(f"towel/visual{k}").id for k in range(pieces)}
        with SceneRenderer(m, 320, 240) as r:
            seg = r.render_all(ep.data, ep.camera, rgb=False).seg
        mask = np.isin(seg, list(ids))
        assert mask.sum() > 20
        rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
        assert np.array_equal(box_from_segmentation(seg, ids), [cols[0], rows[0], cols[-1] + 1, rows[-1] + 1])
        assert not any(m.geom_group[g] == catalog.COLLISION_GROUP for g in np.unique(seg[seg >= 0]))


def test_scene_objects_carry_the_library_categories(episodes):
    task, eps = episodes
    for ep in eps:
        objs = {o.name: o for o in task.scene_objects(ep)}
        assert objs["towel"].category == "towel" and objs["towel"].role == "task_object"
        assert objs["stain"].category == "stain" and objs["stain"].role == "reference"
        for p in ep.state.distractors:
            assert objs[p.name].category == catalog.load(p.shape).category and objs[p.name].role == "distractor"


def test_bad_choices_are_one_clear_error():
    from scenes.wipe_table.task import WipeTableConfig

    for kw, msg in ((dict(towel_object="bowl_blue"), "free library object with a box collider"),
                    (dict(towel_object="rag"), "unknown library object"),
                    (dict(spills=("milk",)), "spills must name"),
                    (dict(distractor_objects=("apple", "rock")), "distractor_objects must name"),
                    (dict(towel_mass=0.0), "towel_mass")):
        with pytest.raises(ValueError, match=msg):
            WipeTableConfig(**kw)


@pytest.mark.parametrize("seed", [11, 12])
def test_expert_and_oracle_wipe_and_a_do_nothing_answer_does_not(seed):
    runs = {}
    for policy in ("expert", "oracle"):
        cfg = load_config(["scene=wipe_table", f"policy={policy}", f"seed={seed}"])
        runs[policy] = r = run_episode(cfg).result
        assert r.success and r.measure >= 0.8, (policy, r.measure)
    objects = {o.name: o for o in runs["oracle"].objects}
    assert objects["towel"].category == "towel" and "stain" in objects

    def stay(req):
        gt = req.ground_truth
        return default_answer(gt.box, [gt.trace[0]] * 3)

    r = run_episode(load_config(["scene=wipe_table", f"seed={seed}"]), policy=FixedAnswer(stay)).result
    assert not r.success and r.measure < 0.8
