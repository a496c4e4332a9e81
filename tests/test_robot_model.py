"""assets/panda/panda.xml: compiles cleanly, menagerie conventions, kinematics == menagerie."""

from __future__ import annotations


import numpy as np
import pytest

from sim2d3d.paths import assets_dir

import mujoco  # noqa: E402  (after sim2d3d: it picks the GL backend first)

PANDA_XML = assets_dir() / "panda" / "panda.xml"
from shared_paths import MENAGERIE_DIR, needs_menagerie  # noqa: E402

BODIES = ["link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand",
          "left_finger", "right_finger"]
MASSES = [0.629769, 4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522, 0.73,
          0.015, 0.015]
HOME_Q = [0, 0, 0, -1.57079, 0, 1.57079, -0.7853, 0.04, 0.04]
HOME_CTRL = [0, 0, 0, -1.57079, 0, 1.57079, -0.7853, 255]


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(PANDA_XML))


def test_compiles_and_steps_without_warnings(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_step(model, data, nstep=500)
    assert sum(w.number for w in data.warning) == 0
    # random control for a while (menagerie convention)
    rng = np.random.default_rng(0)
    lo, hi = model.actuator_ctrlrange.T
    for _ in range(40):
        data.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(model, data, nstep=25)
    assert sum(w.number for w in data.warning) == 0
    assert np.all(np.isfinite(data.qpos))
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_names_and_structure(model):
    assert [model.joint(i).name for i in range(model.njnt)] == [f"joint{i}" for i in range(1, 8)] + [
        "finger_joint1", "finger_joint2"]
    assert [model.actuator(i).name for i in range(model.nu)] == [f"actuator{i}" for i in range(1, 9)]
    assert [model.body(i).name for i in range(1, model.nbody)] == BODIES
    assert model.ntendon == 1 and model.tendon(0).name == "split"
    assert np.allclose(model.wrap_prm[model.tendon_adr[0]:model.tendon_adr[0] + 2], 0.5)
    assert model.neq == 1 and model.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT
    assert model.nexclude == 1
    pair = {model.body(model.exclude_signature[0] >> 16).name, model.body(model.exclude_signature[0] & 0xFFFF).name}
    assert pair == {"link0", "link1"}
    site = model.site("tcp")
    assert model.body(site.bodyid[0]).name == "hand"
    np.testing.assert_allclose(site.pos, [0, 0, 0.1034])
    np.testing.assert_allclose(model.body_mass[1:], MASSES, rtol=1e-6)
    assert np.all(model.body_inertia[1:] > 0)


def test_home_keyframe(model):
    key = model.key("home")
    np.testing.assert_allclose(key.qpos, HOME_Q)
    np.testing.assert_allclose(key.ctrl, HOME_CTRL)


def test_actuator_gains(model):
    kp = [4500, 4500, 3500, 3500, 2000, 2000, 2000]
    frc = [87, 87, 87, 87, 12, 12, 12]
    for i in range(7):
        assert model.actuator_gainprm[i, 0] == kp[i]
        np.testing.assert_allclose(model.actuator_biasprm[i, :3], [0, -kp[i], -kp[i] / 10])
        np.testing.assert_allclose(model.actuator_forcerange[i], [-frc[i], frc[i]])
        j = model.actuator_trnid[i, 0]
        np.testing.assert_allclose(model.actuator_ctrlrange[i], model.jnt_range[j])
    assert model.actuator_trntype[7] == mujoco.mjtTrn.mjTRN_TENDON
    np.testing.assert_allclose(model.actuator_gainprm[7, 0], 0.01568627451)
    np.testing.assert_allclose(model.actuator_biasprm[7, :3], [0, -100, -10])
    np.testing.assert_allclose(model.actuator_ctrlrange[7], [0, 255])
    np.testing.assert_allclose(model.actuator_forcerange[7], [-100, 100])
    np.testing.assert_allclose(model.dof_armature[:7], 0.1)
    np.testing.assert_allclose(model.dof_damping[:7], 1.0)


def test_visual_and_collision_groups(model):
    vis = model.geom_group == 2
    col = model.geom_group == 3
    assert vis.sum() > 30 and col.sum() >= 15
    assert np.all(vis | col)
    assert np.all(model.geom_contype[vis] == 0) and np.all(model.geom_conaffinity[vis] == 0)
    assert np.all(model.geom_contype[col] == 1) and np.all(model.geom_conaffinity[col] == 1)
    assert np.all(model.geom_type != mujoco.mjtGeom.mjGEOM_MESH)
    for b in range(1, model.nbody):  # every body has both kinds
        assert vis[model.geom_bodyid == b].any() and col[model.geom_bodyid == b].any(), model.body(b).name
    for side in ("left", "right"):
        pad = model.geom(f"{side}_pad")
        assert pad.type[0] == mujoco.mjtGeom.mjGEOM_BOX and pad.group[0] == 3
        assert pad.friction[0] >= 1.0
    # colours: Franka white and dark grey
    rgba = model.mat_rgba
    assert np.any(np.all(np.abs(rgba[:, :3] - 0.95) < 0.02, axis=1))
    assert np.any(np.all(np.abs(rgba[:, :3] - 0.25) < 0.02, axis=1))


def test_no_self_contact_at_home(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0


def test_tcp_between_pads(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    mid = 0.5 * (data.geom("left_pad").xpos + data.geom("right_pad").xpos)
    assert np.linalg.norm(mid - data.site("tcp").xpos) < 2e-3


@needs_menagerie
def test_kinematics_equal_menagerie(model):
    ref = mujoco.MjModel.from_xml_path(str(MENAGERIE_DIR / "panda.xml"))
    assert ref.nq == model.nq == 9
    np.testing.assert_allclose(model.jnt_range, ref.jnt_range)
    da, db = mujoco.MjData(model), mujoco.MjData(ref)
    rng = np.random.default_rng(1234)
    tcp = model.site("tcp").id
    hand = ref.body("hand").id
    for _ in range(50):
        q = rng.uniform(ref.jnt_range[:, 0], ref.jnt_range[:, 1])
        da.qpos[:] = q
        db.qpos[:] = q
        mujoco.mj_kinematics(model, da)
        mujoco.mj_kinematics(ref, db)
        for name in BODIES:
            np.testing.assert_allclose(da.body(name).xpos, db.body(name).xpos, atol=1e-6)
            np.testing.assert_allclose(da.body(name).xmat, db.body(name).xmat, atol=1e-6)
        ref_tcp = db.xpos[hand] + db.xmat[hand].reshape(3, 3) @ np.array([0, 0, 0.1034])
        np.testing.assert_allclose(da.site_xpos[tcp], ref_tcp, atol=1e-6)
        np.testing.assert_allclose(da.site_xmat[tcp], db.xmat[hand], atol=1e-6)
