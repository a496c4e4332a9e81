"""open_drawer and drawer_then_place dressed from the object library: the seeded cabinet of
`tasks.cabinet` in the library cabinet's materials (`tasks.cabinet_look`) with its physics untouched,
library clutter and toy block, the library's words in the instruction, and episodes that still work."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from answers import FixedAnswer, default_answer

from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.pipeline import run_episode
from sim2d3d.render.renderer import SceneRenderer
from sim2d3d.tasks import palette
from sim2d3d.tasks.cabinet_look import (LIBRARY_OBJECT, METALS, PAINTS, WOODS, CabinetFinish, cabinet_words,
                                        check_finish, dress_cabinet, role_of)
from sim2d3d.tasks.library_objects import drawn_geom_ids
from sim2d3d.tasks.registry import make_task

SCENES = ("open_drawer", "drawer_then_place")
SEEDS = range(8)


@pytest.fixture(scope="module")
def episodes():
    return {s: (make_task(s), [make_task(s).build(k) for k in SEEDS]) for s in SCENES}


def _cabinet_geoms(m) -> list[int]:
    root = m.body("cabinet").id
    return [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == root]


@pytest.mark.parametrize("scene", SCENES)
def test_every_cabinet_geom_wears_a_library_material_of_its_role(episodes, scene):
    _, eps = episodes[scene]
    lib = catalog.load(LIBRARY_OBJECT)
    for ep in eps:
        m = ep.model
        for g in _cabinet_geoms(m):
            name = m.geom(g).name
            mat = m.geom_matid[g]
            assert mat >= 0 and m.material(mat).name == f"cabinet/{role_of(name)}", name
            assert np.allclose(m.geom_rgba[g], [0.5, 0.5, 0.5, 1.0])  # the material's colour shows
        textured = {r: int(m.mat_texid[m.material(f"cabinet/{r}").id, mujoco.mjtTextureRole.mjTEXROLE_RGB])
                    for r in ("carcass", "front", "handle")}
        assert all(t >= 0 for t in textured.values())  # wood or paint, wood grain, brushed metal
        handle = {m.geom(g).name for g in ep.affordance_geom_ids}
        assert handle and all(role_of(n) == "handle" for n in handle)
        assert lib.parts[0].visual[-1].material.texture == "brushed_metal"  # the library's handle finish


@pytest.mark.parametrize("scene", SCENES)
def test_clutter_and_block_are_library_objects(episodes, scene):
    _, eps = episodes[scene]
    assert all(ep.state.distractors for ep in eps)
    for ep in eps:
        m, s = ep.model, ep.state
        names = [p.name for p in s.distractors] + (["block"] if scene == "drawer_then_place" else [])
        assert all(p.shape in catalog.names() for p in s.distractors)
        for name in names:
            bid = m.body(name).id
            mine = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)
            assert drawn_geom_ids(m, name)
        if scene == "drawer_then_place":
            assert catalog.load(s.block_object).category == "block"
            assert np.allclose(2 * s.block_half, catalog.build(mujoco.MjSpec(), s.block_object).size)
            handle = {m.geom(g).name for g in _cabinet_geoms(m) if role_of(m.geom(g).name) == "handle"}
            assert {m.geom(g).name for g in ep.affordance_geom_ids} == handle  # step 1: the drawer's handle


def test_the_instructions_use_the_librarys_words(episodes):
    adjective, noun = cabinet_words()
    lib = catalog.load(LIBRARY_OBJECT)
    assert adjective in lib.adjectives and noun in lib.nouns and (adjective, noun) == ("wooden", "cabinet")
    task, eps = episodes["open_drawer"]
    which = set()
    for ep in eps:
        assert ep.instruction == f"Open the {ep.state.which} drawer of the wooden cabinet"
        assert ep.state.which in ep.state.joints
        which.add(ep.state.which)
    assert len(which) >= 3
    _, eps = episodes["drawer_then_place"]
    for ep in eps:
        colour = ep.attributes["block_color"]
        assert colour in palette.COLORS
        assert ep.instruction == f"Open the drawer of the wooden cabinet and put the {colour} block in it"


def test_finishes_vary_with_the_seed(episodes):
    finishes = [ep.state.finish for _, eps in episodes.values() for ep in eps]
    assert len({f.wood for f in finishes}) >= 3 and len({f.metal for f in finishes}) >= 2
    assert any(f.carcass == "wood" for f in finishes) and any(f.carcass in PAINTS for f in finishes)
    assert len({f.seed for f in finishes}) == len(finishes)


def _cabinet_spec(dress: bool):
    from sim2d3d.tasks.cabinet import CabinetSpec, DrawerSlot, HandleSpec, add_carcass, add_door, add_drawer

    spec = mujoco.MjSpec()
    cab = CabinetSpec(pos_xy=(0.5, -0.2), front_yaw_rad=0.3, width=0.3, depth=0.22, height=0.2)
    body = add_carcass(spec, cab)
    add_drawer(body, cab, DrawerSlot(0.0, 0.03, 0.276, 0.08), HandleSpec(), "drawer_a", 0.15, solid=True)
    door_cab = CabinetSpec(pos_xy=(0.5, 0.2), front_yaw_rad=0.0, width=0.3, depth=0.22, height=0.3)
    add_door(add_carcass(spec, door_cab, name="cupboard"), door_cab, HandleSpec(), "door", 1.5)
    if dress:
        d = dress_cabinet(spec, "cabinet", CabinetFinish("walnut", "sage", "brass", 3))
        assert set(d.roles.values()) == {"carcass", "front", "box", "handle"}
        dress_cabinet(spec, "cupboard", CabinetFinish("oak", "wood", "steel", 4))
    return spec.compile()


def test_dressing_changes_the_look_only_never_the_physics():
    """The same cabinets (a drawer unit, a door cupboard) with and without the finish: every size,
    pose, contact bit, friction, mass and joint is the same; only materials and colours differ."""
    a, b = _cabinet_spec(False), _cabinet_spec(True)
    assert a.ngeom == b.ngeom and a.nbody == b.nbody and a.njnt == b.njnt
    for field in ("geom_size", "geom_pos", "geom_quat", "geom_type", "geom_contype", "geom_conaffinity",
                  "geom_group", "geom_friction", "body_mass", "body_inertia", "jnt_range", "dof_damping",
                  "dof_frictionloss"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field
    assert (a.geom_matid < 0).all() and (b.geom_matid >= 0).all()
    door = {b.geom(g).name: b.material(b.geom_matid[g]).name for g in range(b.ngeom)
            if b.geom(g).name.startswith("door")}
    assert door["door_panel"] == "cupboard/front" and door["door_handle_bar"] == "cupboard/handle"


def test_roles_and_bad_finishes():
    assert [role_of(n) for n in ("cabinet_side_l", "drawer_top_front", "drawer_top_floor", "drawer_wall_b",
                                 "drawer_top_handle_bar", "door_handle_post_top", "door_panel", "cabinet_back")] == \
        ["carcass", "front", "box", "box", "handle", "handle", "front", "carcass"]
    for f, msg in ((CabinetFinish("teak", "wood", "steel", 0), "wood 'teak' not one of"),
                   (CabinetFinish("oak", "pink", "steel", 0), "carcass 'pink'"),
                   (CabinetFinish("oak", "wood", "gold", 0), "metal 'gold'")):
        with pytest.raises(ValueError, match=msg):
            check_finish(f)
    assert set(WOODS) and set(METALS)
    with pytest.raises(ValueError, match="no cabinet body 'nope'"):
        dress_cabinet(mujoco.MjSpec(), "nope", CabinetFinish("oak", "wood", "steel", 0))


@pytest.mark.parametrize("scene", SCENES)
def test_the_cabinet_stays_whole_in_the_near_view(scene):
    task = make_task(scene)
    for seed in (1, 6):
        ep = task.build(seed, camera="near")
        with SceneRenderer(ep.model, 160, 120) as r:
            seg = r.segmentation(ep.data, ep.camera)
        mask = np.isin(seg, _cabinet_geoms(ep.model))
        assert mask.sum() > 200, (scene, seed)
        assert not (mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any()), (scene, seed)


@pytest.mark.parametrize("scene", SCENES)
def test_expert_and_oracle_succeed_and_doing_nothing_fails(scene):
    for policy in ("expert", "oracle"):
        r = run_episode(load_config([f"scene={scene}", "seed=9", f"policy={policy}"]), pictures=False).result
        assert r.success, (scene, policy, r.failure)

    def stay(req):  # the arm goes to the handle and stays there: no pull
        gt = req.ground_truth
        return default_answer(list(map(float, gt.box)), [gt.trace[0], gt.trace[0]])

    r = run_episode(load_config([f"scene={scene}", "seed=9"]), policy=FixedAnswer(stay), pictures=False).result
    assert not r.success and r.measure < 0.5, (scene, r.measure)
