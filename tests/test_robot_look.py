"""robot.look=shells: the Panda drawn with generated link shells, its physics exactly as with plain."""

import mujoco
import numpy as np
import pytest

from sim2d3d.config import ConfigError, load_config
from sim2d3d.robot import load_robot
from sim2d3d.robot.look import PARTS, ROBOT_LOOKS, shell_meshes
from sim2d3d.robot.shells import lathe, rounded_box, rounded_profile, signed_volume, tube
from sim2d3d.tasks.registry import make_task

# Every compiled array that physics reads from the robot: kinematics, dynamics, actuation, coupling.
PHYSICS_PREFIXES = ("body_", "jnt_", "dof_", "actuator_", "tendon_", "eq_", "wrap_", "site_")
GEOM_COUNTS = ("body_geomadr", "body_geomnum", "body_bvhadr", "body_bvhnum",  # how many (visual) geoms a body has
               "dof_length")  # MuJoCo's "approx. length scale" of a dof, from all geoms' extent; no force uses it
COLLISION_FIELDS = ("type", "size", "pos", "quat", "friction", "contype", "conaffinity", "condim", "solref",
                    "solimp", "margin", "gap", "priority", "bodyid", "group", "rbound")


def _compiled(look):
    spec, _ = load_robot("ours", look=look)
    return spec.compile()


def _array_fields(model, prefixes):
    return sorted(n for n in dir(model) if n.startswith(prefixes) and isinstance(getattr(model, n), np.ndarray))


def _collision_ids(model):
    return [i for i in range(model.ngeom) if model.geom_contype[i] or model.geom_conaffinity[i]]


def test_generators_are_closed_outward_and_deterministic():
    meshes = [lathe(rounded_profile(0.05, -0.1, 0.1, 0.01, 0.02)), tube([(0, 0, 0), (0.1, 0, 0.1), (0.1, 0.1, 0.2)],
              [0.05, 0.04, 0.03]), rounded_box((0.03, 0.1, 0.02), 0.3)]
    for m in meshes:
        assert signed_volume(m) > 0  # faces point outwards
        edges = np.sort(np.concatenate([m.faces[:, [0, 1]], m.faces[:, [1, 2]], m.faces[:, [2, 0]]]), axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        assert np.all(counts == 2)  # closed: every edge is shared by exactly two faces
    assert signed_volume(lathe(rounded_profile(0.06, 0, 0.2), 64)) == pytest.approx(np.pi * 0.06 ** 2 * 0.2, rel=0.01)
    a, b = tube([(0, 0, 0), (0, 0, 0.2)], 0.05), tube([(0, 0, 0), (0, 0, 0.2)], 0.05)
    assert a.vertices.tobytes() == b.vertices.tobytes() and a.faces.tobytes() == b.faces.tobytes()


def test_shells_cover_every_link_and_are_visual_only():
    model = _compiled("shells")
    bodies = {model.body(model.geom_bodyid[i]).name for i in range(model.ngeom)
              if model.geom_type[i] == mujoco.mjtGeom.mjGEOM_MESH}
    assert bodies == set(PARTS)
    visual = [i for i in range(model.ngeom) if i not in _collision_ids(model)]
    assert visual and all(model.geom_type[i] == mujoco.mjtGeom.mjGEOM_MESH for i in visual)  # no primitive left
    assert all(model.geom_group[i] == 2 for i in visual)
    assert model.nmesh == len(shell_meshes()) and model.nmeshvert < 60_000  # affordable on llvmpipe


def test_shells_leave_the_physics_exactly_as_plain():
    plain, shells = _compiled("plain"), _compiled("shells")
    fields = [f for f in _array_fields(plain, PHYSICS_PREFIXES) if f not in GEOM_COUNTS]
    assert "body_mass" in fields and "jnt_range" in fields and "actuator_gainprm" in fields
    for f in fields:
        assert np.array_equal(getattr(plain, f), getattr(shells, f)), f
    cp, cs = _collision_ids(plain), _collision_ids(shells)
    assert len(cp) == len(cs) > 0
    for f in COLLISION_FIELDS:
        assert np.array_equal(getattr(plain, "geom_" + f)[cp], getattr(shells, "geom_" + f)[cs]), f
    assert [plain.geom(i).name for i in cp] == [shells.geom(i).name for i in cs]
    for f in ("opt", "key_qpos", "key_ctrl"):
        a, b = getattr(plain, f), getattr(shells, f)
        assert a == b if f == "opt" else np.array_equal(a, b), f


def test_a_scene_steps_bit_for_bit_the_same_with_either_look():
    task = make_task("put_in_bowl")
    eps = [task.build(2, robot_look=look) for look in ("plain", "shells")]
    rng = np.random.default_rng(0)
    ctrl = eps[0].data.ctrl + rng.normal(0, 0.2, (200, eps[0].model.nu))
    for ep in eps:
        for c in ctrl:
            ep.data.ctrl[:] = c
            mujoco.mj_step(ep.model, ep.data)
    assert eps[0].data.qpos.tobytes() == eps[1].data.qpos.tobytes()
    assert eps[0].data.ncon == eps[1].data.ncon


def test_the_scene_keeps_its_geom_ids_and_ground_truth_box():
    """The robot is attached last: the scene's geoms keep their ids; shells do not occlude the task object."""
    from sim2d3d.pipeline import prepare

    for scene in ("put_in_bowl", "open_drawer"):
        preps = [prepare(load_config([f"scene={scene}", "seed=1", f"robot.look={look}"])) for look in ("plain", "shells")]
        try:
            (a, b) = preps
            assert a.episode.affordance_geom_ids == b.episode.affordance_geom_ids
            assert np.array_equal(a.ground_truth.box, b.ground_truth.box)
            assert np.array_equal(a.frames.depth, b.frames.depth)  # the lift's depth does not see the robot
            assert not np.array_equal(a.frames.rgb, b.frames.rgb)  # but the picture does
        finally:
            for p in preps:
                p.renderer.close()


def test_bad_looks_are_one_clear_error():
    with pytest.raises(ValueError, match="not one of auto, plain, shells"):
        load_robot("ours", look="shiny")
    with pytest.raises(ValueError, match="not one of auto, plain, shells"):
        make_task("put_in_bowl").build(0, robot_look="shiny")
    with pytest.raises(ConfigError, match="robot.look: expected one of auto, plain, shells") as e:
        load_config(["robot.look=shiny"])
    assert "\n" not in str(e.value)
    with pytest.raises(ConfigError, match="robot=ours"):
        load_config(["robot=menagerie", "robot.path=/x", "robot.look=shells"])
    assert load_config(["robot=menagerie", "robot.path=/x"]).robot.look == "auto"  # the default: its own meshes


def test_the_shells_rebuild_bit_for_bit():
    first = shell_meshes()
    shell_meshes.cache_clear()
    again = shell_meshes()
    assert first is not again and len(first) == len(again)
    for (b1, m1, a), (b2, m2, b) in zip(first, again):
        assert (b1, m1) == (b2, m2)
        assert a.vertices.tobytes() == b.vertices.tobytes() and a.faces.tobytes() == b.faces.tobytes()
        assert signed_volume(a) > 0


def test_auto_is_shells_for_ours_and_plain_for_another_kind():
    """`robot.look=auto` (the default) draws our Panda with shells; menagerie keeps its own meshes."""
    from sim2d3d.config import load_config
    from sim2d3d.robot.look import resolve_look

    assert load_config(["scene=put_in_bowl"]).robot.look == "auto"
    assert resolve_look("ours", "auto") == "shells" and resolve_look("menagerie", "auto") == "plain"
    assert resolve_look("ours", "plain") == "plain" and resolve_look("ours", "shells") == "shells"
    for bad in ("", "Shells", "glossy"):
        with pytest.raises(ValueError, match="not one of auto, plain, shells"):
            resolve_look("ours", bad)
    from sim2d3d.robot.loader import load_robot

    auto, plain = load_robot("ours")[0].compile(), load_robot("ours", look="plain")[0].compile()
    shells = load_robot("ours", look="shells")[0].compile()
    assert auto.nmesh == shells.nmesh > plain.nmesh
