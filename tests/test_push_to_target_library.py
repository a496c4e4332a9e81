"""push_to_target dressed from the object library: what it shows (a tinted toy block, a library mat or
coaster as the target, decoy mats/coasters and library clutter, no bare primitives), what it says (the
library's words), where the objects are (the push lane clear, the target flat and welded, boxes from
segmentation) and what counts (the block's centre within the success radius of the target's centre)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.pipeline import run_episode
from sim2d3d.pipeline.observe import prepare
from sim2d3d.tasks import palette
from sim2d3d.tasks.groundtruth import box_from_segmentation
from sim2d3d.tasks.library_objects import drawn_geom_ids, footprint
from sim2d3d.tasks.registry import make_task

SEEDS = range(10)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("push_to_target")
    return task, [task.build(s) for s in SEEDS]


def _library_bodies(ep):
    s = ep.state
    return ["block", "target", *(p.name for p in s.decoys), *(p.name for p in s.distractors)]


def test_every_object_is_a_library_object(episodes):
    task, eps = episodes
    for ep in eps:
        m, s = ep.model, ep.state
        assert catalog.load(s.block_object).category in ("block", "box") and s.block_object in task.config.objects
        assert s.target_object in task.config.targets and all(p.shape in task.config.targets for p in s.decoys)
        assert all(p.shape in task.config.distractor_objects for p in s.distractors)
        for name in _library_bodies(ep):
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)  # the library's geoms only
            assert drawn_geom_ids(m, name)
        tops = {m.body(b).name for b in range(1, m.nbody) if m.body_parentid[b] == 0}
        assert tops == {"table", ep.robot.root_body, *_library_bodies(ep)}  # nothing else stands on the table
        assert np.allclose(s.block_size, footprint(s.block_object))


def test_the_instruction_names_them_with_the_librarys_words(episodes):
    _, eps = episodes
    nouns = set()
    for ep in eps:
        s, colour = ep.state, ep.attributes["color"]
        thing, phrase = ep.attributes["object"], ep.attributes["target"]
        assert ep.instruction == f"Push the {thing} onto the {phrase}"
        pushed = catalog.load(s.block_object)
        assert thing.split() == [colour, *(a for a in pushed.adjectives if a in ("wooden", "cardboard")), pushed.nouns[0]]
        d = catalog.load(s.target_object)
        target_colour, noun = phrase.split(" ", 1)
        assert noun == d.nouns[0] and target_colour in palette.COLORS
        colours = [colour, target_colour, *(p.color for p in s.decoys)]
        assert len(set(colours)) == len(colours)  # block, target and each decoy differ in colour
        nouns.update((noun, pushed.nouns[0]))
    assert nouns == {"mat", "coaster", "block", "box"}  # what is pushed and onto what vary with the seed


def test_targets_are_flat_welded_and_the_decoys_and_clutter_keep_off_the_push_lane(episodes):
    task, eps = episodes
    c = task.config
    for ep in eps:
        m, s = ep.model, ep.state
        for name in ("target", *(p.name for p in s.decoys)):
            assert m.body(name).jntnum[0] == 0 and m.body(name).weldid[0] == 0  # welded to the world
        assert _edge_slope_deg(s.target_object) < 20.0 and footprint(s.target_object)[2] < 0.006
        a, b = s.block_xy0, s.target_xy
        for p in (*s.decoys, *s.distractors):
            t = np.clip(np.dot(np.asarray(p.xy) - a, b - a) / np.dot(b - a, b - a), 0, 1)
            lane = np.linalg.norm(np.asarray(p.xy) - (a + t * (b - a)))
            r = 0.5 * np.hypot(*footprint(p.shape)[:2])
            swept = 0.5 * np.hypot(*s.block_size[:2])  # the pushed object's half diagonal
            need = swept + c.lane_margin_m if p in s.decoys else c.clutter_lane_m
            assert lane > r + need, (p, lane)


def _edge_slope_deg(obj: str) -> float:
    """The rise of a target's bevelled edge [deg], across its side: a revolved frustum (profile: axis,
    foot, top edge, axis) of n segments has its sides cos(pi / n) of the radius from the axis."""
    (piece,) = catalog.load(obj).visual
    (_, _), (r0, z0), (r1, z1), (_, _) = piece.args["profile_rz"]
    n = piece.args["segments"]
    assert z0 == 0.0 and catalog.load(obj).collision[0].type == "mesh"  # the foot on the table, collides as drawn
    return float(np.degrees(np.arctan2(z1 - z0, (r0 - r1) * np.cos(np.pi / n))))


def _put_block(ep, xy):
    adr = ep.model.jnt_qposadr[ep.model.body("block").jntadr[0]]
    ep.data.qpos[adr:adr + 3] = [*xy, 0.0]
    ep.data.qpos[adr + 3:adr + 7] = [1, 0, 0, 0]
    mujoco.mj_forward(ep.model, ep.data)


def test_success_is_the_blocks_centre_within_the_radius_of_the_targets_centre():
    task = make_task("push_to_target")
    ep = task.build(3)
    s, r = ep.state, task.config.success_radius_m
    assert not task.evaluate(ep).success  # it starts off the target
    for dxy, inside in (((r - 0.002, 0.0), True), ((0.0, -(r - 0.002)), True), ((r + 0.002, 0.0), False)):
        _put_block(ep, s.target_xy + dxy)
        out = task.evaluate(ep)
        assert out.success == inside and out.details["distance_to_target_m"] == pytest.approx(np.hypot(*dxy), abs=1e-4)
    decoy = np.asarray(s.decoys[0].xy)
    _put_block(ep, decoy)  # right on a decoy: not the named one
    assert not task.evaluate(ep).success


def test_scene_objects_match_segmentation_with_the_librarys_categories():
    prep = prepare(load_config(["scene=push_to_target", "seed=2", "render.width=320", "render.height=240"]))
    try:
        seen = {o.name: o for o in prep.objects}
        s, seg = prep.episode.state, prep.frames.seg
        assert seen["block"].category == catalog.load(s.block_object).category and seen["block"].role == "task_object"
        assert seen["target"].category == catalog.load(s.target_object).category in ("mat", "coaster")
        for p in (*s.decoys, *s.distractors):
            assert seen[p.name].category == catalog.load(p.shape).category
        for o in seen.values():
            m = prep.episode.model
            ids = [g for g in np.unique(seg) if g >= 0 and m.geom(int(g)).name.startswith(o.name + "/")]
            if o.name != "table":
                assert np.array_equal(o.box_px, box_from_segmentation(seg, ids)), o.name
        ids = set(prep.episode.affordance_geom_ids)
        assert ids == set(drawn_geom_ids(prep.episode.model, "block"))  # the block's visible mesh
    finally:
        prep.renderer.close()


@pytest.mark.parametrize("policy,seeds", [("expert", (1, 4)), ("oracle", (2, 6))])
def test_the_expert_and_the_oracle_push_the_block_onto_the_target(policy, seeds):
    for seed in seeds:
        r = run_episode(load_config(["scene=push_to_target", f"seed={seed}", f"policy={policy}"]),
                        pictures=False).result
        assert r.success and r.outcome["distance_to_target_m"] <= 0.03, (seed, r.outcome)


def test_a_do_nothing_answer_fails():
    prep = prepare(load_config(["scene=push_to_target", "seed=5", "render.width=320", "render.height=240"]))
    box, (u, v) = prep.ground_truth.box, prep.ground_truth.trace[0]
    prep.renderer.close()
    still = default_answer(box, [(u, v), (u, v), (u, v)])  # a trace that stays put
    r = run_episode(load_config(["scene=push_to_target", "seed=5"]), policy=FixedAnswer(still), pictures=False).result
    assert not r.success and r.outcome["distance_to_target_m"] == r.outcome["initial_distance_m"]


def test_bad_object_choices_are_one_clear_error():
    from scenes.push_to_target.task import PushToTargetConfig

    for kw, msg in ((dict(targets=("rug",)), "targets must name library objects"),
                    (dict(objects=()), "objects must name library objects"),
                    (dict(colors=("red", "blue", "green")), r"colors needs 2 \+ n_decoys\[1\] = 4"),
                    (dict(n_decoys=(2, 1)), "n_decoys must be")):
        with pytest.raises(ValueError, match=msg):
            PushToTargetConfig(**kw)
