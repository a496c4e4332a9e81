"""The pick skills' grasp: the arm holds its posture from the descent to the release, and the fingers
close on a ramp, so a cube that slipped out of the grip before stays pinched by both pads."""

import mujoco
import numpy as np

from sim2d3d.execute import ExecConfig, execute
from sim2d3d.skills.pick_place import PickPlaceParams, GraspGeometry, pick_place_plan
from sim2d3d.tasks.registry import make_task

SLIPPED_SEED = 5005
"""pick_up_block's development seed whose cube left the grip as the fingers closed before the fix (the
IK's redundancy swung towards home during the descent: the TCP sat 1-2 cm off the cube and the pads
met it at their edges, docs/tasks.md "The grip slip")."""


def _pad_contacts(m: mujoco.MjModel, d: mujoco.MjData, item: int) -> tuple[int, int]:
    """Contacts of the left and the right pad with the body `item`."""
    pads = (m.geom("panda/left_pad").id, m.geom("panda/right_pad").id)
    n = [0, 0]
    for c in d.contact[: d.ncon]:
        for k, pad in enumerate(pads):
            if pad in (c.geom1, c.geom2) and item in (m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]):
                n[k] += 1
    return n[0], n[1]


def test_the_pick_plan_holds_the_posture_from_the_descent_to_the_release_and_ramps_the_close():
    geom = GraspGeometry(np.array([0.5, 0.1]), 0.3, 0.04, 0.0)
    plan, _ = pick_place_plan(geom, np.zeros((0, 2)), np.array([0.45, -0.1]), PickPlaceParams(),
                              retreat_world=np.array([0.3, 0.0, 0.5]))
    held = [k for k, w in enumerate(plan) if w.hold_posture]
    opening = next(k for k in range(3, len(plan)) if plan[k].gripper > 0.5)  # the release
    assert held == list(range(1, opening + 1))  # from the descent to the grasp to the release's opening
    assert not plan[0].hold_posture and np.allclose(plan[1].position, plan[2].position)
    close = plan[2]
    assert close.gripper == 0.0 and close.gripper_ramp_s == PickPlaceParams().close_ramp_s > 0
    assert all(w.gripper_ramp_s == 0 for k, w in enumerate(plan) if k != 2)


def test_both_pads_keep_the_cube_through_the_squeeze_and_the_lift_on_a_seed_that_slipped():
    task = make_task("pick_up_block")
    ep = task.build(SLIPPED_SEED)
    plan = task.expert(ep).plan
    grasp = np.asarray(plan[1].position, float)
    lift = plan[3]._replace(position=grasp + [0.0, 0.0, 0.04], settle=0.0)  # 4 cm of the lift
    item = ep.model.body("item").id
    z0 = float(ep.data.xpos[item][2])
    log = []

    def watch(m, d, t):
        log.append((*_pad_contacts(m, d, item), float(np.linalg.norm(d.site_xpos[m.site("panda/tcp").id] - grasp))))

    res = execute(ep.model, ep.data, (*plan[:3], lift), ep.robot, ExecConfig(max_time=task.horizon_s),
                  on_control_step=watch)
    assert res.status == "ok", res.message
    touching = np.array([(left > 0 and right > 0) for left, right, _ in log])
    first = int(np.argmax(touching))
    assert touching.any() and log[first][2] < 0.003  # the TCP sits on the grasp when the pads meet the cube
    assert touching[first:].all()  # no flicker: both pads on the cube from then on, the lift included
    assert float(ep.data.xpos[item][2]) - z0 > 0.035  # and the cube rose with the hand
