"""render.style=studio (sim2d3d.library.look): the same physics, records and task-object pixels as flat,
and a dressed scene (wood table with legs, tiled floor, walls, lights, shadows)."""

import json

import mujoco
import numpy as np
import pytest

from sim2d3d.config import ConfigError, load_config, to_dict
from sim2d3d.config.sections import RENDER_STYLES
from sim2d3d.library import look
from sim2d3d.pipeline import run_episode
from sim2d3d.render import SceneRenderer
from sim2d3d.tasks.compiled import ModelCache
from sim2d3d.tasks.registry import make_task
from scene_sample import SCENES

from shared_paths import MENAGERIE_DIR, needs_menagerie


# model arrays that define the physics (sized by the flat model's counts: studio adds only at the end)
PHYSICS = {
    "nbody": ("body_parentid", "body_pos", "body_quat", "body_ipos", "body_iquat", "body_mass", "body_inertia",
              "body_jntnum", "body_weldid", "body_contype", "body_conaffinity"),
    "ngeom": ("geom_type", "geom_contype", "geom_conaffinity", "geom_condim", "geom_bodyid", "geom_size",
              "geom_pos", "geom_quat", "geom_friction", "geom_solref", "geom_solimp", "geom_margin", "geom_gap",
              "geom_priority", "geom_rbound"),
    "njnt": ("jnt_type", "jnt_bodyid", "jnt_pos", "jnt_axis", "jnt_range", "jnt_stiffness"),
    "nv": ("dof_damping", "dof_armature", "dof_frictionloss"),
    "nu": ("actuator_gainprm", "actuator_biasprm", "actuator_ctrlrange", "actuator_trnid"),
}


def test_styles_are_the_config_choices():
    assert look.STYLES == RENDER_STYLES == ("flat", "studio")


@pytest.mark.parametrize("bad", ["photo", "", None, ["studio"], "Studio"])
def test_bad_style_is_rejected_with_the_valid_ones(bad):
    with pytest.raises(ValueError, match=r"not one of \('flat', 'studio'\)"):
        make_task("put_in_bowl").build(0, style=bad)
    with pytest.raises(ValueError, match="not one of"):
        look.apply_style(mujoco.MjSpec(), bad)


def test_bad_style_in_the_config_is_one_line():
    with pytest.raises(ConfigError, match="render.style: expected one of flat, studio") as e:
        load_config(["render.style=photo"])
    assert "\n" not in str(e.value)


def _pair(name, seed=1):
    task = make_task(name)
    return task.build(seed), task.build(seed, style="studio")


@pytest.mark.parametrize("name", SCENES)
def test_studio_keeps_the_physics(name):
    flat, studio = _pair(name)
    a, b = flat.model, studio.model
    assert (a.nq, a.nv, a.nu, a.njnt, a.neq, a.ntendon) == (b.nq, b.nv, b.nu, b.njnt, b.neq, b.ntendon)
    assert b.nbody == a.nbody + 1 and b.ngeom > a.ngeom and b.nlight > a.nlight
    for count, fields in PHYSICS.items():
        n = getattr(a, count)
        for f in fields:
            assert np.array_equal(getattr(a, f)[:n], getattr(b, f)[:n]), f
    assert np.array_equal(a.qpos0, b.qpos0) and np.array_equal(flat.data.qpos, studio.data.qpos)
    assert a.opt.timestep == b.opt.timestep and np.array_equal(a.stat.center, b.stat.center)
    assert a.stat.extent == b.stat.extent  # the depth's near/far planes
    new = np.arange(a.ngeom, b.ngeom)
    assert np.all(b.geom_contype[new] == 0) and np.all(b.geom_conaffinity[new] == 0)
    assert np.all(b.geom_group[new] == 1) and np.all(b.geom_bodyid[new] == b.nbody - 1)
    assert b.body_mass[-1] == 0 and b.body_parentid[-1] == 0 and b.body_jntnum[-1] == 0
    # the same motion, bit for bit: step both with the home controls
    assert np.array_equal(flat.data.ctrl, studio.data.ctrl)
    for data, model in ((flat.data, a), (studio.data, b)):
        for _ in range(100):
            mujoco.mj_step(model, data)
    assert np.array_equal(flat.data.qpos, studio.data.qpos) and np.array_equal(flat.data.qvel, studio.data.qvel)


@needs_menagerie
def test_studio_keeps_the_physics_of_the_menagerie_panda():
    task = make_task("put_in_bowl")
    flat = task.build(2, "menagerie", str(MENAGERIE_DIR))
    studio = task.build(2, "menagerie", str(MENAGERIE_DIR), style="studio")
    a, b = flat.model, studio.model
    assert b.nbody == a.nbody + 1
    for count, fields in PHYSICS.items():
        for f in fields:
            assert np.array_equal(getattr(a, f)[: getattr(a, count)], getattr(b, f)[: getattr(a, count)]), f


@pytest.mark.parametrize("name", SCENES)
def test_studio_hides_no_task_object(name):
    """From every camera of the scene, every geom but the floor and the table's legs (which the studio
    re-draws) covers the same pixels in the segmentation as in flat: the walls stand behind everything."""
    flat, studio = _pair(name, seed=2)
    table = flat.model.body("table").id
    floor = flat.model.geom("floor").id
    redrawn = {floor} | {g for g in range(flat.model.ngeom)
                         if flat.model.geom_bodyid[g] == table and flat.model.geom_contype[g] == 0}
    assert flat.model.ncam == studio.model.ncam >= 1
    with SceneRenderer(flat.model, 320, 240) as ra, SceneRenderer(studio.model, 320, 240) as rb:
        for cam in range(flat.model.ncam):
            seg_a, seg_b = ra.segmentation(flat.data, cam), rb.segmentation(studio.data, cam)
            for g in set(np.unique(seg_a)) - redrawn - {-1}:
                assert np.array_equal(seg_a == g, seg_b == g), (name, cam, flat.model.geom(int(g)).name)
            walls = seg_b >= flat.model.ngeom
            assert np.all(np.isin(seg_a[walls], [-1, *redrawn]))  # only over the background and the floor
        seg = rb.segmentation(studio.data, studio.camera)
        rgb = rb.rgb(studio.data, studio.camera)
    assert (seg >= flat.model.ngeom).mean() > 0.05  # the backdrop is in view
    assert rgb.std() > 20


def test_every_camera_is_inside_the_room():
    """The walls close the room off towards -x and -y: a camera behind one would see only the wall."""
    for name in SCENES:
        m = make_task(name).build(0, style="studio").model
        data = mujoco.MjData(m)
        mujoco.mj_forward(m, data)
        for cam in range(m.ncam):
            x, y, _ = data.cam_xpos[cam]
            assert x > look.BACK_WALL_X + 0.1 and y > look.SIDE_WALL_Y + 0.1, (name, m.camera(cam).name)


def test_studio_is_dressed():
    """Wood on the table top, tiles on the floor, plaster walls, a shadow-casting key light."""
    ep = make_task("put_in_bowl").build(0, style="studio")
    m = ep.model
    mat = {m.material(i).name for i in range(m.nmat)}
    assert {"studio_table_wood", "studio_floor", "studio_wall", "studio_leg_wood"} <= mat
    assert m.material(int(m.geom("table_top").matid[0])).name == "studio_table_wood"
    assert m.material(int(m.geom("floor").matid[0])).name == "studio_floor"
    assert m.nlight >= 3 and m.light_castshadow.sum() == 1
    assert m.vis.quality.shadowsize == look.SHADOW_SIZE
    flat = make_task("put_in_bowl").build(0)
    assert flat.model.nmat < m.nmat and flat.model.light_castshadow.sum() == 0  # flat is as it was


def test_studio_look_varies_per_seed_only():
    """Wood, wall and floor colours are drawn per seed (all of them over a few seeds), the same for the
    same seed, from their own generator: the scene's draws (instruction, poses) do not change."""
    looks = {look.studio_look(s) for s in range(60)}
    assert {lk.wood for lk in looks} == set(look.WOODS) and {lk.wall for lk in looks} == set(look.WALLS)
    assert {lk.floor for lk in looks} == set(look.FLOORS)
    assert look.studio_look(11) == look.studio_look(11)
    b = 0
    a = next(s for s in range(1, 60) if look.studio_look(s).wood != look.studio_look(b).wood)
    task = make_task("put_in_bowl")
    ep_a = task.build(a, style="studio")
    assert np.array_equal(ep_a.model.tex_data, task.build(a, style="studio").model.tex_data)

    def wood(ep):
        start = ep.model.tex_adr[ep.model.texture("studio_table_wood").id]
        return ep.model.tex_data[start : start + 3000]

    assert not np.array_equal(wood(ep_a), wood(task.build(b, style="studio")))
    assert ep_a.instruction == task.build(a).instruction
    assert np.array_equal(ep_a.data.qpos, task.build(a).data.qpos)


def test_studio_shadows_darken_the_table():
    ep = make_task("put_in_bowl").build(0, style="studio")
    with SceneRenderer(ep.model, 320, 240, shadows=True) as r:
        lit = r.rgb(ep.data, ep.camera).astype(int)
        plain = r.rgb(ep.data, ep.camera, shadows=False).astype(int)
    darker = (plain - lit).sum(axis=2) > 20
    assert darker.mean() > 0.005  # the robot and the objects cast (soft) shadows (~0.9% of the default near view)


def test_studio_model_cache_keys_the_style():
    cache = ModelCache(4)
    task = make_task("put_in_bowl")
    flat = task.build(0, models=cache)
    studio = task.build(0, models=cache, style="studio")
    again = task.build(0, models=cache, style="studio")
    assert flat.model.ngeom < studio.model.ngeom == again.model.ngeom
    assert cache.hits == 1 and cache.misses == 2


def _record(name, style):
    rounds = make_task(name).min_rounds
    cfg = load_config([f"scene={name}", "seed=3", f"render.style={style}", f"rounds={rounds}"])
    r = run_episode(cfg, config_dict=to_dict(cfg)).result.to_dict()
    r.pop("timings_s")
    r["config"]["render"].pop("style")
    objects = [r.pop("objects")] + [rnd.pop("objects") for rnd in r["rounds"]]  # the record's, each round's
    return json.dumps(r, sort_keys=True), objects


@pytest.mark.parametrize("name", SCENES)
def test_oracle_record_is_the_same_in_studio(name):
    """An oracle episode's record is identical under either style (apart from its timings and the
    style key itself); so are its objects in view (the record's and each round's), but for the table,
    whose studio legs and apron count as the table's (more of it is seen)."""
    (flat, flat_lists), (studio, studio_lists) = _record(name, "flat"), _record(name, "studio")
    assert flat == studio and len(flat_lists) == len(studio_lists) >= 2
    for flat_objects, studio_objects in zip(flat_lists, studio_lists):
        assert [o for o in flat_objects if o["name"] != "table"] == [o for o in studio_objects if o["name"] != "table"]
        tables = [[o for o in objs if o["name"] == "table"] for objs in (flat_objects, studio_objects)]
        assert all(len(t) == 1 for t in tables) and tables[1][0]["pixels"] >= tables[0][0]["pixels"]
