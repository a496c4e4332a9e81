"""Graspable library objects can be picked up where their file says, by fingers like the project's Panda's.

The hand here floats (three slide joints under position control, gravity compensated) so the test is
about the object, not the arm's reach. It copies assets/panda/panda.xml's hand, approaching from above:
pad boxes with the pads' friction, condim and solref, the fingers' and the housing's collision boxes
(so a tall object must be taken low enough for its top to clear the housing), slide joints of
0..0.04 m coupled by an equality, and the same weak tendon actuator (100 N/m towards the commanded
opening, at most 100 N): about 1-2 N per finger.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog
from sim2d3d.paths import assets_dir

GRASPABLE = [n for n in catalog.names() if catalog.load(n).grasp is not None]
PAD_HALF = (0.0085, 0.004, 0.0085)  # panda.xml's pad class
PAD_FACE = 0.0015  # the pad's inner face, off the finger joint's origin at opening 0 [m]
# The rest of panda.xml's hand collides too, pads pointing down: each finger's collision box and the
# hand housing, whose underside is 0.1029 m above the pads' centre (finger at 0.0584, pad at 0.0445).
FINGER_HALF, FINGER_POS = (0.0105, 0.007, 0.027), (0.0, 0.0165 - 0.0055 + PAD_FACE + PAD_HALF[1], 0.0445 - 0.027)
HOUSING_HALF, HOUSING_Z = (0.03, 0.105, 0.029), 0.0584 + 0.0445 + 0.029


def add_hand(spec: mujoco.MjSpec, point, axis) -> None:
    """A floating two-finger hand whose pads straddle `point`, closing along horizontal `axis`."""
    yaw = float(np.arctan2(axis[1], axis[0])) - np.pi / 2  # hand y along the grasp axis
    base = spec.worldbody.add_body(name="hand_base", pos=[point[0], point[1], point[2]],
                                   quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    hand = base
    for k, ax in enumerate(np.eye(3)):
        hand = hand.add_body(name=f"hand_{k}", gravcomp=1.0)
        hand.add_joint(name=f"hand_{'xyz'[k]}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=ax.tolist(), damping=50.0)
        hand.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01, 0, 0], mass=0.3, contype=0, conaffinity=0,
                      pos=[0, 0, 0.08])
        spec.add_actuator(name=f"move_{'xyz'[k]}", target=f"hand_{'xyz'[k]}", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[3000] + [0] * 9, biasprm=[0, -3000, -150] + [0] * 7,
                          biastype=mujoco.mjtBias.mjBIAS_AFFINE)
    hand.add_geom(name="housing", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(HOUSING_HALF), pos=[0, 0, HOUSING_Z],
                  mass=0.5)
    for name, quat in (("left", [1, 0, 0, 0]), ("right", [0, 0, 0, 1])):
        f = hand.add_body(name=f"{name}_finger", quat=quat, gravcomp=1.0)
        f.add_joint(name=f"{name}_joint", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0], range=[0, 0.04],
                    armature=0.1, damping=1.0)
        f.add_geom(name=f"{name}_finger", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(FINGER_HALF), pos=list(FINGER_POS),
                   mass=0.015)
        f.add_geom(name=f"{name}_pad", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(PAD_HALF),
                   pos=[0, PAD_FACE + PAD_HALF[1], 0], condim=4, friction=[1.5, 0.01, 0.0001], solref=[0.01, 1],
                   solimp=[0.95, 0.99, 0.001, 0.5, 2], mass=0.015)
    t = spec.add_tendon(name="split")
    t.wrap_joint("left_joint", 0.5)
    t.wrap_joint("right_joint", 0.5)
    eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1="left_joint", name2="right_joint")
    eq.solref, eq.solimp = [0.005, 1], [0.95, 0.99, 0.001, 0.5, 2]
    spec.add_actuator(name="grip", target="split", trntype=mujoco.mjtTrn.mjTRN_TENDON,
                      gainprm=[0.01568627451] + [0] * 9, biasprm=[0, -100, -10] + [0] * 7,
                      biastype=mujoco.mjtBias.mjBIAS_AFFINE, forcerange=[-100, 100], forcelimited=True,
                      ctrlrange=[0, 255], ctrllimited=True)


def lift(obj) -> tuple[float, float, bool]:
    """Close the fingers on `obj` (a name or ObjectDef) at its grasp point and raise the hand 6 cm:
    (finger opening [m], how far the object rose [m], whether both pads still touch it, whether the
    open hand started clear of it)."""
    spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
    b = catalog.build(spec, obj, name="obj", pos=(0.45, 0.0, 0.0), yaw=0.5)
    add_hand(spec, b.grasp.point, b.grasp.axis)
    model = spec.compile()
    data = mujoco.MjData(model)
    q = {n: model.jnt_qposadr[model.joint(n).id] for n in ("left_joint", "right_joint")}
    for j in q.values():
        data.qpos[j] = 0.04  # open wide
    act = {n: model.actuator(n).id for n in ("move_x", "move_y", "move_z", "grip")}
    data.ctrl[act["grip"]] = 255
    body = model.body(b.body).id

    def run(seconds, lift=0.0):
        steps = int(seconds / model.opt.timestep)
        z0 = data.ctrl[act["move_z"]]
        for k in range(steps):
            data.ctrl[act["move_z"]] = z0 + lift * (k + 1) / steps
            mujoco.mj_step(model, data)

    mujoco.mj_forward(model, data)
    hand_geoms = {model.geom(n).id for n in ("housing", "left_finger", "right_finger", "left_pad", "right_pad")}
    clear = not any({c.geom1, c.geom2} & hand_geoms and body in (model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2])
                    for c in data.contact[:data.ncon])  # the open hand fits round it
    run(0.3)
    z_rest = data.xpos[body, 2]
    data.ctrl[act["grip"]] = 0  # close
    run(0.8)
    opening = data.qpos[q["left_joint"]] + data.qpos[q["right_joint"]] + 2 * PAD_FACE
    run(1.0, lift=0.06)
    run(0.5)
    pads = {model.geom(n).id for n in ("left_pad", "right_pad")}
    touching = {g for c in data.contact[:data.ncon] for g in (c.geom1, c.geom2)
                if model.geom_bodyid[c.geom1] == body or model.geom_bodyid[c.geom2] == body}
    return float(opening), float(data.xpos[body, 2] - z_rest), pads <= touching, clear


@pytest.mark.parametrize("name", GRASPABLE)
def test_graspable_objects_lift_in_the_pandas_fingers(name):
    opening, rise, held, clear = lift(name)
    assert clear  # the open hand, housing included, fits round the object at its grasp point
    assert opening == pytest.approx(catalog.load(name).grasp.width, abs=0.008)  # the fingers stop on it
    assert rise > 0.05 and held  # lifted with the hand between both pads, not left behind


def test_the_lift_check_can_fail():
    """A block ten times too heavy for the weak gripper slips out: the check above measures something."""
    d = catalog.load("block_red")
    opening, rise, held, clear = lift(d._replace(mass=3.0))
    assert rise < 0.03 and clear
    high = d._replace(grasp=d.grasp._replace(point=(0.0, 0.0, -0.09)))  # a grasp point under the table
    assert not lift(high)[3]
