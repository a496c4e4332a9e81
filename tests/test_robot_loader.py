"""sim2d3d.robot: load both robot kinds, attach to a scene spec, set_home by name, hold home."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from sim2d3d.robot import ROBOT_KINDS, RobotInfo, arm_qpos, attach_robot, load_robot, set_home

import mujoco  # noqa: E402

from shared_paths import MENAGERIE_DIR  # noqa: E402
from shared_paths import ROBOT_KINDS as KINDS  # noqa: E402
TABLE_Z = 0.4


def _load(kind: str):
    return load_robot(kind, MENAGERIE_DIR if kind == "menagerie" else None)


def build_scene(kind: str, box_before: bool = True, box_after: bool = True):
    robot_spec, info = _load(kind)
    s = mujoco.MjSpec()
    s.worldbody.add_light(pos=[0.5, 0, 2.0], dir=[0, 0, -1])
    s.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.1])
    s.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.4, TABLE_Z / 2],
                         pos=[0.55, 0, TABLE_Z / 2])
    if box_before:
        b = s.worldbody.add_body(name="box", pos=[0.5, 0.2, TABLE_Z + 0.025])
        b.add_freejoint(name="box_free")
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025] * 3, mass=0.2)
    info = attach_robot(s, robot_spec, info, pos=(0, 0, TABLE_Z))
    if box_after:
        b = s.worldbody.add_body(name="box2", pos=[0.6, -0.2, TABLE_Z + 0.025])
        b.add_freejoint(name="box2_free")
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02] * 3, mass=0.1)
    model = s.compile()
    return model, mujoco.MjData(model), info


def test_kind_validation():
    with pytest.raises(ValueError, match=r"robot kind 'x' not one of \('ours', 'menagerie'\)"):
        load_robot("x")
    with pytest.raises(ValueError, match="needs path"):
        load_robot("menagerie")
    with pytest.raises(FileNotFoundError, match="not found"):
        load_robot("menagerie", "/nonexistent/folder")
    assert ROBOT_KINDS == ("ours", "menagerie")


@pytest.mark.parametrize("kind", KINDS)
def test_load_info(kind):
    spec, info = _load(kind)
    assert isinstance(info, RobotInfo) and info.kind == kind and info.prefix == ""
    model = spec.compile()
    for n in info.arm_joints + info.finger_joints:
        model.joint(n)
    for n in info.arm_actuators + (info.gripper_actuator,):
        model.actuator(n)
    site = model.site(info.tcp_site)
    assert model.body(site.bodyid[0]).name == info.hand_body
    np.testing.assert_allclose(site.pos, [0, 0, 0.1034])
    assert info.gripper_ctrl_range == (0.0, 255.0)
    assert info.home_arm_qpos.shape == (7,) and not info.home_arm_qpos.flags.writeable
    assert info.geom_groups == (2, 3)
    assert np.all(model.body_gravcomp[1:] == 1.0)


@pytest.mark.parametrize("kind", KINDS)
def test_scene_holds_home(kind):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # attach must not raise conflict / empty-prefix warnings
        model, data, info = build_scene(kind)
    assert info.prefix == "panda/"
    assert info.arm_joints[0] == "panda/joint1" and info.tcp_site == "panda/tcp"
    for n in info.arm_joints + info.finger_joints:  # final names exist
        model.joint(n)
    model.actuator(info.gripper_actuator)
    model.site(info.tcp_site)
    assert model.body(info.root_body).id > 0
    assert model.key(info.prefix + "home").id >= 0
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    box0 = data.qpos[model.joint("box_free").qposadr[0]:][:7].copy()
    set_home(model, data, info)
    np.testing.assert_allclose(arm_qpos(model, data, info), info.home_arm_qpos)
    assert np.array_equal(data.qpos[model.joint("box_free").qposadr[0]:][:7], box0)
    np.testing.assert_allclose(data.ctrl[model.actuator(info.gripper_actuator).id], 255.0)
    for _ in range(10):
        mujoco.mj_step(model, data, nstep=100)  # 2 s
        assert np.abs(arm_qpos(model, data, info) - info.home_arm_qpos).max() < 1e-2
    assert sum(w.number for w in data.warning) == 0
    assert data.time == pytest.approx(2.0)
    # robot base where it was put, boxes resting on the table
    np.testing.assert_allclose(data.body(info.root_body).xpos, [0, 0, TABLE_Z], atol=1e-9)
    assert abs(data.body("box").xpos[2] - (TABLE_Z + 0.025)) < 2e-3
    assert abs(data.body("box2").xpos[2] - (TABLE_Z + 0.02)) < 2e-3
    fq = [model.joint(n).qposadr[0] for n in info.finger_joints]
    np.testing.assert_allclose(data.qpos[fq], 0.04, atol=2e-3)


def test_attach_errors():
    spec, info = _load("ours")
    s = mujoco.MjSpec()
    with pytest.raises(ValueError, match="prefix"):
        attach_robot(s, spec, info, prefix="")
    with pytest.raises(ValueError, match="base pose"):
        attach_robot(s, spec, info, pos=(0, np.nan, 0))
    with pytest.raises(ValueError, match="no body"):
        attach_robot(s, spec, info, parent_body="nope")
    info2 = attach_robot(s, spec, info)
    with pytest.raises(ValueError, match="already"):
        info2.with_prefix("x/")


def test_two_robots_and_scene_euler_upgrade():
    s = mujoco.MjSpec()
    assert s.option.integrator == mujoco.mjtIntegrator.mjINT_EULER
    s.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.1])
    a = attach_robot(s, *_load("ours"), pos=(0, -0.5, 0), prefix="left/")
    b = attach_robot(s, *_load("ours"), pos=(0, 0.5, 0), quat=(0, 0, 0, 1), prefix="right/")
    m = s.compile()
    d = mujoco.MjData(m)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    set_home(m, d, a)
    set_home(m, d, b)
    mujoco.mj_step(m, d, nstep=200)
    assert sum(w.number for w in d.warning) == 0
    assert abs(d.site(a.tcp_site).xpos[1] + 0.5) < 1e-3 and abs(d.site(b.tcp_site).xpos[1] - 0.5) < 1e-3
    assert d.site(b.tcp_site).xpos[0] < 0  # rotated 180 deg about z


def test_home_pose_is_the_keyframe(tmp_path):
    """One home pose: RobotInfo's comes from the MJCF's `home` keyframe; a robot without one is an error."""
    from sim2d3d.paths import assets_dir

    spec, info = load_robot("ours")
    key = next(k for k in spec.keys if k.name == "home")
    np.testing.assert_array_equal(np.r_[info.home_arm_qpos, info.home_finger_qpos], key.qpos)
    src = (assets_dir() / "panda" / "panda.xml").read_text()
    start = src.index("<keyframe>")
    end = src.index("</keyframe>") + len("</keyframe>")
    moved = src[:start] + src[start:end].replace("-0.7853", "-0.5") + src[end:]
    (tmp_path / "panda.xml").write_text(moved.replace('file="', f'file="{assets_dir() / "panda"}/'))
    _, info2 = load_robot("ours", tmp_path / "panda.xml")
    assert info2.home_arm_qpos[6] == -0.5
    (tmp_path / "nokey.xml").write_text(src[:start] + src[end:])
    with pytest.raises(ValueError, match="keyframe named 'home'"):
        load_robot("ours", tmp_path / "nokey.xml")


def test_a_loaded_robot_is_a_fresh_copy_that_compiles_as_a_first_load():
    """load_robot keeps our Panda's spec per process and hands out copies: changing one changes no other,
    and a copy compiles to the model a first, uncached load gives (every array, bit for bit)."""
    from sim2d3d.robot import loader

    a, info_a = loader.load_robot("ours")
    a.body(info_a.hand_body).pos = [9.0, 9.0, 9.0]
    b, info_b = loader.load_robot("ours")
    loader._LOADED.clear()
    first, info_first = loader.load_robot("ours")
    assert list(b.body(info_b.hand_body).pos) != [9.0, 9.0, 9.0] and not info_b.home_arm_qpos.flags.writeable
    mb, mf = b.compile(), first.compile()
    arrays = [k for k in dir(mf) if not k.startswith("_") and isinstance(getattr(mf, k), np.ndarray)]
    assert len(arrays) > 100 and all(np.array_equal(getattr(mb, k), getattr(mf, k)) for k in arrays)
    assert np.array_equal(info_b.home_arm_qpos, info_first.home_arm_qpos) and a is not b
