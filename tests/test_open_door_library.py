"""open_door dressed from the object library: the cupboard is the library's `cabinet_door` at the seed's
sizes (its words, its materials in seeded finishes, generated meshes; nothing drawn is a bare
primitive), it collides and moves exactly as tasks.cabinet's proven cabinet, its drawn door never
stands in front of what the robot touches, library clutter stays off the door's swing, and the whole
cupboard stays in frame under camera=near, closed and opened."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.pipeline import run_episode
from sim2d3d.render import SceneRenderer
from sim2d3d.tasks.cabinet import FRONT_T, GAP, add_carcass, add_door
from sim2d3d.tasks.cupboard import CARCASS_FINISHES, LIBRARY_OBJECT, add_cupboard
from sim2d3d.tasks.library_objects import drawn_geom_ids, footprint_radius
from sim2d3d.tasks.registry import make_task, task_class
from sim2d3d.tasks.scene_objects import drawn_geoms

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("open_door")
    return task, [task.build(s) for s in SEEDS]


def _mine(m, root: str):
    bid = m.body(root).id
    return [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]


def test_every_object_is_a_library_object_and_nothing_drawn_is_a_primitive(episodes):
    _, eps = episodes
    for ep in eps:
        m = ep.model
        for name in ["cabinet", *(p.name for p in ep.state.distractors)]:
            mine = _mine(m, name)
            assert mine and all(m.geom(g).name.startswith(f"{name}/") for g in mine)
        drawn = [g for g in _mine(m, "cabinet") if m.geom_group[g] != catalog.COLLISION_GROUP]
        assert drawn and all(m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and m.geom_group[g] == catalog.VISUAL_GROUP
                             and m.geom_matid[g] >= 0 and m.mat_texid[m.geom_matid[g]].max() >= 0 for g in drawn)
        for p in ep.state.distractors:
            assert p.shape in catalog.names() and catalog.load(p.shape).base == "free"
        assert ep.affordance_geom_ids == (m.geom("cabinet/door/visual5").id,)  # the lofted bar, drawn


def test_the_instruction_names_the_cupboard_with_the_librarys_words(episodes):
    _, eps = episodes
    lib = catalog.load(LIBRARY_OBJECT)
    seen = set()
    for ep in eps:
        look = ep.state.look
        assert look.noun in lib.nouns and look.carcass.word in lib.adjectives
        assert ep.instruction == f"Open the door of the {look.carcass.word} {look.noun}"
        assert ep.attributes == {"cabinet": f"{look.carcass.word} {look.noun}"}
        seen.add((look.carcass.word, look.door.word, look.handle.word, look.noun))
    assert {w.word for w in CARCASS_FINISHES} <= set(lib.adjectives)
    assert len(seen) >= 4  # finishes and nouns vary with the seed


def _proven_model(cab, handle, inset, max_angle):
    spec = mujoco.MjSpec()
    add_door(add_carcass(spec, cab, "c"), cab, handle, "d", max_angle, handle_inset=inset)
    return spec.compile()


def _library_model(cab, handle, inset, max_angle, look):
    spec = mujoco.MjSpec()
    cup = add_cupboard(spec, cab, handle, inset, max_angle, look)
    return spec.compile(), cup


def _colliders(m):
    """Every colliding geom: (type, contype, conaffinity, condim, size (the entries its type uses), world
    pos and orientation, friction), sorted."""
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    used = {int(mujoco.mjtGeom.mjGEOM_CYLINDER): 2}
    rows = [(int(m.geom_type[g]), int(m.geom_contype[g]), int(m.geom_conaffinity[g]), int(m.geom_condim[g]),
             *np.round(m.geom_size[g][:used.get(int(m.geom_type[g]), 3)], 9), *np.round(d.geom_xpos[g], 9),
             *np.round(d.geom_xmat[g], 9), *np.round(m.geom_friction[g], 9))
            for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]]
    return sorted(rows)


def test_the_cupboard_collides_and_moves_as_the_proven_cabinet(episodes):
    """The library-dressed cupboard and tasks.cabinet's flat one, built from the same seeded specs:
    the same colliders (poses, sizes, contact bits, friction), the same door (mass, inertia, hinge)."""
    task, eps = episodes
    for ep in eps[:3]:
        s = ep.state
        inset = s.cabinet.width - GAP - s.handle_in_door[0]  # the door is GAP narrower than the carcass
        ref = _proven_model(s.cabinet, s.handle, inset, task.config.max_angle_rad)
        mine, cup = _library_model(s.cabinet, s.handle, inset, task.config.max_angle_rad, s.look)
        assert _colliders(mine) == _colliders(ref)
        a, b = mine.body("cabinet/door").id, ref.body("d").id
        np.testing.assert_allclose(mine.body_mass[a], ref.body_mass[b])
        np.testing.assert_allclose(mine.body_inertia[a], ref.body_inertia[b])
        np.testing.assert_allclose(mine.body_ipos[a], ref.body_ipos[b], atol=1e-12)
        ja, jb = mine.joint("cabinet/door/hinge"), ref.joint("d_hinge")
        for field in ("range", "solref", "axis", "pos"):
            np.testing.assert_allclose(getattr(ja, field), getattr(jb, field), atol=1e-12)
        for field in ("dof_damping", "dof_frictionloss", "dof_armature"):
            assert getattr(mine, field)[ja.dofadr[0]] == pytest.approx(getattr(ref, field)[jb.dofadr[0]])
        np.testing.assert_allclose(cup.handle_in_door, s.handle_in_door)


def test_the_drawn_door_stands_no_further_out_than_its_front_and_the_drawn_bar_is_the_bar(episodes):
    """What the depth lift sees is what the fingers touch: the frame-and-panel door ends at the
    collider's front; the drawn handle spans the collider bar's length and standoff."""
    _, eps = episodes
    for ep in eps:
        m, d, s = ep.model, ep.data, ep.state
        door = m.body("cabinet/door").id
        inv = d.xmat[door].reshape(3, 3).T
        for g in drawn_geom_ids(m, "cabinet/door"):
            mesh = m.geom_dataid[g]
            v = m.mesh_vert[m.mesh_vertadr[mesh]:m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
            local = (d.geom_xpos[g] + v @ d.geom_xmat[g].reshape(3, 3).T - d.xpos[door]) @ inv.T
            if g in ep.affordance_geom_ids:
                hx, hy, hz = s.handle_in_door
                assert local[:, 1].max() == pytest.approx(hy + s.handle.radius, abs=2e-4)
                assert local[:, 2].max() - local[:, 2].min() == pytest.approx(s.handle.length, abs=1e-3)
                assert local[:, 2].mean() == pytest.approx(hz, abs=2e-3)
                assert np.ptp(local[:, 0]) <= 2 * s.handle.radius + 1e-6
            else:
                assert local[:, 1].max() <= FRONT_T + 1e-9


def test_the_clutter_stays_off_the_doors_swing(episodes):
    _, eps = episodes
    placed = 0
    for ep in eps:
        s = ep.state
        reach = float(np.hypot(*s.handle_in_door[:2])) + 0.04  # the handle's circle and the fingers round it
        for p in s.distractors:
            placed += 1
            assert np.hypot(*(np.asarray(p.xy) - s.hinge_world[:2])) > reach + footprint_radius(p.shape)
    assert placed >= len(eps)


def test_the_whole_cupboard_stays_in_frame_under_the_near_camera_closed_and_opened():
    task = make_task("open_door")
    for seed in (0, 7, 10, 12):  # 7, 10, 12: the cupboard's back corner left the frame before front_x/y moved in
        ep = task.build(seed, camera="near")
        m, d = ep.model, ep.data
        ids = list(drawn_geoms(m, "cabinet"))
        adr = m.jnt_qposadr[m.joint(ep.state.joint).id]
        with SceneRenderer(m, width=320, height=240) as r:
            for angle in (0.0, task.config.pull_angle_rad):
                d.qpos[adr] = angle
                mujoco.mj_forward(m, d)
                mask = np.isin(r.segmentation(d, ep.camera), ids)
                assert mask.sum() > 500 and not (mask[0].any() or mask[-1].any() or mask[:, 0].any()
                                                 or mask[:, -1].any()), (seed, angle)


def test_the_oracle_opens_the_door_and_a_do_nothing_answer_does_not():
    for seed in (2, 9):
        r = run_episode(load_config(["scene=open_door", f"seed={seed}"])).result
        assert r.success and r.subgoals["handle_grasped"], (seed, r.failure)
        stay = FixedAnswer(lambda req: default_answer(req.ground_truth.box, [req.ground_truth.trace[0]] * 3))
        r = run_episode(load_config(["scene=open_door", f"seed={seed}"]), policy=stay).result
        assert not r.success and r.measure < 0.3


def test_bad_choices_are_one_clear_error():
    OpenDoorConfig = task_class("open_door").config_class
    with pytest.raises(ValueError, match="{cabinet}"):
        OpenDoorConfig(instruction="Open the cabinet door")
    with pytest.raises(ValueError, match="distractor_objects must name library objects"):
        OpenDoorConfig(distractor_objects=("apple", "rock"))
    cfg = dataclasses.replace(OpenDoorConfig(), n_distractors=0)
    assert make_task("open_door", cfg).build(0).state.distractors == ()


def test_scene_objects_carry_the_library_categories(episodes):
    task, eps = episodes
    lib = catalog.load(LIBRARY_OBJECT)
    for ep in eps:
        objs = {o.name: o for o in task.scene_objects(ep)}
        assert objs["cabinet"].category == lib.category and objs["door"].category == lib.parts[0].category
        assert objs["door_handle"].geom_ids == tuple(sorted(ep.affordance_geom_ids))
        assert set(ep.affordance_geom_ids) < set(objs["door"].geom_ids)
        for p in ep.state.distractors:
            assert objs[p.name].category == catalog.load(p.shape).category
