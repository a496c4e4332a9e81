"""perturb.distractors: level 0 is the unperturbed episode; a level adds library objects clear of every
keepout, as distractors in view, and changes nothing of the task (its objects, poses, instruction); no
added object fits the instruction's words for the task object or the reference."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.perturb import distractors as axis
from sim2d3d.perturb.axis import axis_rng
from sim2d3d.perturb.context import building
from sim2d3d.pipeline.episode import run_episode
from sim2d3d.pipeline.observe import prepare
from sim2d3d.tasks.base import Placed
from sim2d3d.tasks.distractors import Keepout
from sim2d3d.tasks.library_objects import describe, footprint_radius

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
SMALL = ["render.width=160", "render.height=120"]
SCENES = ("put_in_bowl", "put_both_in_bowl", "push_to_target", "place_next_to", "press_button", "wipe_table",
          "drawer_then_place", "insert_round_peg", "open_door", "open_drawer")


def _record(scene, seed, overrides):
    out = run_episode(load_config([f"scene={scene}", f"seed={seed}", "policy=expert", *SMALL, *overrides]),
                      pictures=False)
    d = out.result.to_dict()
    d.pop("timings_s")
    return d


@pytest.mark.parametrize("scene", ["put_in_bowl", "open_door"])
def test_level_zero_is_the_unperturbed_record(scene):
    plain = _record(scene, 5003, [])
    assert _record(scene, 5003, ["perturb.distractors=0"]) == plain and plain["perturbation"] == []


def test_the_top_level_is_recorded_reproducible_and_solved():
    a = _record("put_in_bowl", 5003, ["perturb.distractors=3"])
    assert a == _record("put_in_bowl", 5003, ["perturb.distractors=3"])
    (p,) = a["perturbation"]
    v = p["values"]
    assert p["axis"] == "distractors" and p["level"] == 3 and v["asked"] == list(axis.SLOTS[3])
    assert v["placed"] == len(v["added"]) and v["placed"] + v["no_room"] == len(axis.SLOTS[3]) and v["placed"] > 0
    roles = {o["name"]: o["role"] for o in a["objects"]}
    assert all(roles.get(x["name"]) == "distractor" for x in v["added"])  # in view, as distractors
    assert a["success"]


def _prepared(scene, seed, level):
    prep = prepare(load_config([f"scene={scene}", f"seed={seed}", *SMALL, f"perturb.distractors={level}"]))
    prep.renderer.close()
    return prep


def _geom_poses(prep, objects):
    """Each geom of `objects` by name: its world pose, size, colour and its material's colour."""
    m, d = prep.episode.model, prep.episode.data
    mat = lambda g: m.mat_rgba[m.geom_matid[g]] if m.geom_matid[g] >= 0 else np.zeros(4)  # noqa: E731
    return {m.geom(g).name or f"{o.name}#{k}": np.r_[d.geom_xpos[g], d.geom_xmat[g], m.geom_size[g], m.geom_rgba[g],
                                                      mat(g)]
            for o in objects for k, g in enumerate(o.geom_ids)}


@pytest.mark.parametrize("scene", SCENES)
def test_a_level_adds_distractors_and_changes_nothing_of_the_task(scene):
    base, hit = _prepared(scene, 5001, 0), _prepared(scene, 5001, 3)
    assert hit.episode.instruction == base.episode.instruction
    assert hit.episode.attributes == base.episode.attributes
    own = base.task.own_objects(base.episode)
    own_hit = {o.name: o for o in hit.task.own_objects(hit.episode)}
    assert [(o.name, o.category, o.role) for o in own] == [(o.name, o.category, o.role) for o in own_hit.values()]
    before, after = _geom_poses(base, own), _geom_poses(hit, own_hit.values())
    assert before.keys() == after.keys()
    assert all(np.array_equal(before[k], after[k]) for k in before)  # every task object as and where it was
    scene_own = base.episode.state.distractors  # the scene's own clutter: the same draws
    assert hit.episode.state.distractors[:len(scene_own)] == scene_own
    (p,) = hit.episode.perturbation
    added = p.values["added"]
    assert [x.name for x in hit.episode.state.distractors[len(scene_own):]] == [x["name"] for x in added]
    in_view = {o.name: o.role for o in hit.objects}
    assert added and all(in_view.get(x["name"]) == "distractor" for x in added)
    _no_ambiguity(hit.episode.instruction, added)


def _no_ambiguity(instruction, added):
    """No added object fits the instruction's words: one that goes by a word the instruction uses is of
    a colour it does not name, and the instruction never has its description."""
    text = instruction.lower()
    words = lambda phrase: re.search(rf"\b{re.escape(phrase.lower())}\b", text) is not None  # noqa: E731
    colours_named = [c for c in ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan", "white",
                                 "brown", "grey", "black") if words(c)]
    for x in added:
        d = catalog.load(x["object"])
        if any(words(n) for n in (d.category, *d.nouns)):
            assert colours_named and x["colour"] not in colours_named, (instruction, x)
        assert not words(describe(x["object"], x["colour"])) and not words(f"{x['colour']} {d.nouns[0]}")


def test_the_levels_nest_on_the_same_draws():
    ones = _prepared("put_in_bowl", 5002, 1).episode.perturbation[0].values
    threes = _prepared("put_in_bowl", 5002, 3).episode.perturbation[0].values
    assert ones["seed"] == threes["seed"] == axis.draw(1, axis_rng(5002, "distractors"))["seed"]
    assert threes["added"][:len(ones["added"])] == ones["added"]  # level 1's objects are level 3's first ones
    assert len(axis.SLOTS[1]) < len(axis.SLOTS[2]) < len(axis.SLOTS[3])
    assert all(axis.SLOTS[k + 1][:len(axis.SLOTS[k])] == axis.SLOTS[k] for k in (1, 2))


def _spec_with_table():
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 0.1])
    return spec


def test_added_objects_clear_every_keepout_and_off_adds_nothing():
    named = axis.Named.of(["block_red"], "red", references=["bowl_blue"], named_colours=["blue"])
    keep = [Keepout(0.5, 0.0, 0.12), Keepout(0.4, 0.2, 0.08), Keepout(0.62, -0.2, 0.1)]
    spec = _spec_with_table()
    assert axis.extra_distractors(spec, list(keep), named) == () and spec.worldbody.first_body() is None
    bottle = Placed("distractor0", "bottle_water", "blue", (0.6, 0.2))  # the scene's own (tall) clutter
    cabinet = axis.Occluder(0.62, -0.15, 0.12, 0.35)  # near the camera: it hides a good part of the area
    keep += [Keepout(*bottle.xy, footprint_radius(bottle.shape)), Keepout(cabinet.x, cabinet.y, cabinet.radius)]
    cam = axis.CAMERA_VIEWS["near"].pos
    for seed in range(5):
        values = axis.draw(3, np.random.default_rng(seed))
        grown = list(keep)
        with building({"distractors": values}):
            placed = axis.extra_distractors(_spec_with_table(), grown, named, [bottle], [cabinet])
        assert len(placed) == values["placed"] == len(axis.SLOTS[3]) - values["no_room"]
        discs, items = [*keep], [axis.as_occluder(bottle)]
        for p in placed:
            xy, r = np.asarray(p.xy), footprint_radius(p.shape)
            assert all(np.hypot(*(xy - [o.x, o.y])) > o.radius + r for o in discs), (p, discs)
            discs.append(Keepout(*xy, r))  # and clear of the objects added before it
            me = axis.as_occluder(p)  # in sight: its top past the cabinet and the clutter, hiding no top
            assert not axis.hidden(cam, (*xy, me.height), [cabinet, *items])
            assert not any(axis.hidden(cam, (o.x, o.y, o.height), [me]) for o in items)
            items.append(me)
        kinds = {x["kind"] for x in values["added"]}
        for x in values["added"]:
            if x["kind"] == axis.LOOK_ALIKE:  # a block in a colour neither the target nor the bowl has
                assert catalog.load(x["object"]).category == "block" and x["colour"] not in ("red", "blue")
            elif x["kind"] == axis.SAME_COLOUR:
                assert x["colour"] == "red" and catalog.load(x["object"]).category not in ("block", "bowl")
            else:
                assert not {"block", "bowl"} & set(axis.goes_by(x["object"]))
        assert kinds <= {axis.CLUTTER, axis.LOOK_ALIKE, axis.SAME_COLOUR}
    full = [Keepout(0.5, 0.0, 1.0)]  # no room anywhere: every object left out, counted
    values = axis.draw(2, np.random.default_rng(0))
    with building({"distractors": values}):
        assert axis.extra_distractors(_spec_with_table(), full, named) == ()
    assert values["placed"] == 0 and values["no_room"] == len(axis.SLOTS[2])


def test_named_words_and_checks():
    cup = axis.Named.of(["cup_green"], "green", by_colour=False)
    assert cup.look_alikes == () and "cup" in cup.words
    assert "mug_white" not in axis.clutter_bank(cup)  # a mug is a "cup" too
    block = axis.Named.of(["block_red"], "red")
    assert "block_red" in block.look_alikes and all(catalog.load(o).category == "block" for o in block.look_alikes)
    assert "red" not in axis.free_colours(block)
    with pytest.raises(ValueError, match="palette"):
        axis.Named.of(["block_red"], "white")


def test_hidden_agrees_with_mujoco_ray_casting():
    """`hidden` (a segment through a vertical cylinder) against MuJoCo's own ray cast on a cylinder geom."""
    occ = axis.Occluder(0.45, -0.05, 0.12, 0.3)
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[occ.radius, occ.height / 2, 0],
                            pos=[occ.x, occ.y, occ.height / 2])
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    rng = np.random.default_rng(3)
    cam = np.array(axis.CAMERA_VIEWS["near"].pos)
    seen = {True: 0, False: 0}
    for _ in range(400):
        p = np.array([rng.uniform(0.2, 0.8), rng.uniform(-0.4, 0.4), rng.uniform(0.0, 0.12)])
        if np.hypot(p[0] - occ.x, p[1] - occ.y) <= occ.radius:
            continue
        gid = np.array([-1], np.int32)
        dist = mujoco.mj_ray(m, d, cam, p - cam, None, 1, -1, gid)  # along the segment: dist in [0, 1] hits
        truth = 0 <= dist <= 1
        assert axis.hidden(cam, p, [occ]) == truth, (p, dist)
        seen[truth] += 1
    assert min(seen.values()) > 20  # both cases met


def test_an_extra_object_is_welded_with_boxes_that_bound_its_drawn_mesh():
    """Every extra object's colliders are primitives (no hull to test each physics step), and a box that
    stands in for a hull holds every vertex of the visual mesh it replaced, as MuJoCo placed them."""
    prep = prepare(load_config(["scene=put_in_bowl", "seed=5007", *SMALL, "perturb.distractors=3"]))
    prep.renderer.close()
    ep = prep.episode
    m, d = ep.model, ep.data
    extra = [b for b in range(m.nbody) if m.body(b).name.startswith("extra_distractor")]
    assert len(extra) >= 5
    boxes = 0
    for b in extra:
        assert m.body_weldid[b] == 0  # welded to the world
        col = [g for g in range(m.ngeom) if m.geom_bodyid[g] == b and m.geom_contype[g]]
        assert col and all(m.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH for g in col)
        for g in range(m.ngeom):
            if m.geom_bodyid[g] != b or m.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH or m.geom_contype[g]:
                continue
            k = m.geom_dataid[g]
            v = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
            world = v @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
            inside = False
            for c in col:
                if m.geom_type[c] != mujoco.mjtGeom.mjGEOM_BOX:
                    continue
                local = (world - d.geom_xpos[c]) @ d.geom_xmat[c].reshape(3, 3)
                inside |= bool(np.all(np.abs(local) <= m.geom_size[c] + 1e-6))
            boxes += inside
    assert boxes >= 1  # at least one hull became a box on this seed (apples, mugs, cups are meshes)
