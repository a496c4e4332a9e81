"""sim2d3d.execute: mink IK + control loop on the Panda attached to a table scene."""

from __future__ import annotations


import numpy as np
import pytest

from sim2d3d.execute import (
    IK_FALLBACK_FLAG,
    PANDA_JOINT_VEL_LIMITS,
    ExecConfig,
    Hold,
    Pose,
    ReachMonitor,
    TcpIK,
    Waypoint,
    execute,
    plan_segment,
    quat_angle,
    quat_to_mat,
    top_down_quat,
    wrap_yaw,
)
from sim2d3d.execute.ik_cache import IKS
from sim2d3d.robot import attach_robot, load_robot, set_home

import mujoco  # noqa: E402

from shared_paths import MENAGERIE_DIR  # noqa: E402
from shared_paths import ROBOT_KINDS as KINDS  # noqa: E402
T = 0.4  # table top height; robot base on the table's near edge
DOWN = top_down_quat(0.0)


def build_scene(kind: str = "ours", box_xy=(0.5, 0.0), box_half=0.025, box_mass=0.2):
    robot_spec, info = load_robot(kind, MENAGERIE_DIR if kind == "menagerie" else None)
    s = mujoco.MjSpec()
    s.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    s.option.impratio = 10
    s.worldbody.add_light(pos=[0.5, 0, 2.0], dir=[0, 0, -1])
    s.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.1])
    s.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.35, 0.5, T / 2],
                         pos=[0.45, 0, T / 2])
    b = s.worldbody.add_body(name="box", pos=[box_xy[0], box_xy[1], T + box_half])
    b.add_freejoint(name="box_free")
    b.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[box_half] * 3, mass=box_mass, rgba=[1, 0, 0, 1])
    info = attach_robot(s, robot_spec, info, pos=(0, 0, T))
    m = s.compile()
    d = mujoco.MjData(m)
    set_home(m, d, info)
    return m, d, info


@pytest.fixture(scope="module")
def scene():
    return build_scene("ours", box_xy=(0.3, 0.35))  # box out of the way


def fresh(scene):
    m, _, info = scene
    d = mujoco.MjData(m)
    set_home(m, d, info)
    return m, d, info


def test_top_down_quat():
    for yaw in (0.0, 0.7, -2.0):
        R = quat_to_mat(top_down_quat(yaw))
        np.testing.assert_allclose(R[:, 2], [0, 0, -1], atol=1e-12)
        np.testing.assert_allclose(R[:, 1], [np.cos(yaw), np.sin(yaw), 0], atol=1e-12)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert abs(wrap_yaw(np.pi)) < 1e-12 and abs(wrap_yaw(3.0) - (3.0 - np.pi)) < 1e-12


def test_home_tcp_is_top_down_yaw0(scene):
    m, d, info = fresh(scene)
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, d.site(info.tcp_site).xmat)
    assert quat_angle(q, DOWN) < 1e-3


def test_square_tracking(scene):
    m, d, info = fresh(scene)
    c, h = np.array([0.5, 0.0, T + 0.2]), 0.1
    corners = [c + [h, h, 0], c + [h, -h, 0], c + [-h, -h, 0], c + [-h, h, 0], c + [h, h, 0]]
    plan = tuple(Waypoint(p, DOWN, 1.0, 0.1, 0.0) for p in corners)
    r = execute(m, d, plan, info, ExecConfig())
    assert r.status == "ok" and r.failed_waypoint == -1, r.message
    T_steps = r.n_control_steps
    assert r.tcp_path.shape == r.target_path.shape == (T_steps, 3) and r.times.shape == (T_steps,)
    assert r.n_physics_steps == T_steps * 10
    assert r.tracking_error_max < 0.01 and r.tracking_error_mean < 0.005
    assert np.all(r.waypoint_errors < 0.01)
    assert r.ik_converged_fraction > 0.9
    assert 0 < r.time_ik_s and 0 < r.time_physics_s
    assert r.flags == ()  # the IK ran on the robot-only copy
    print(f"\nsquare: track mean {r.tracking_error_mean * 1e3:.2f} mm max "
          f"{r.tracking_error_max * 1e3:.2f} mm, {1e3 * r.time_ik_s / r.n_ik_solves:.3f} ms/IK solve, "
          f"{r.n_ik_solves / T_steps:.2f} solves/step, wall {r.wall_time_s:.2f} s for "
          f"{r.sim_time:.1f} s sim")  # timings are benchmarks' business (scripts/bench_episode.py)
    # the path visits the corners, stays at height
    for p in corners:
        assert np.min(np.linalg.norm(r.tcp_path - p, axis=1)) < 0.01
    k0 = int(np.argmax(np.linalg.norm(r.tcp_path - corners[0], axis=1) < 0.01))
    assert k0 > 0 and np.abs(r.tcp_path[k0:, 2] - c[2]).max() < 0.01
    assert sum(w.number for w in d.warning) == 0


def test_gripper_close_open(scene):
    m, d, info = fresh(scene)
    fq = [m.joint(n).qposadr[0] for n in info.finger_joints]
    p = d.site(info.tcp_site).xpos.copy()
    seen = []
    plan = (Waypoint(p, DOWN, 0.0, 0.1, 1.0), Waypoint(p, DOWN, 1.0, 0.1, 1.0))
    r = execute(m, d, plan, info, on_control_step=lambda m_, d_, t: seen.append(d_.qpos[fq].copy()))
    assert r.status == "ok", r.message
    seen = np.array(seen)
    assert len(seen) == r.n_control_steps
    assert seen.min() < 0.003  # closed (nothing between the fingers)
    np.testing.assert_allclose(seen[-1], 0.04, atol=2e-3)  # open again
    assert np.abs(seen[:, 0] - seen[:, 1]).max() < 2e-3  # coupled fingers


def test_unreachable_far_target(scene):
    m, d, info = fresh(scene)
    p0 = d.site(info.tcp_site).xpos.copy()
    plan = (Waypoint(p0 + [0, 0, -0.05], DOWN, 1.0, 0.2, 0.0), Waypoint(np.array([1.5, 0, T + 0.2]), DOWN))
    r = execute(m, d, plan, info)
    assert r.status == "unreachable" and r.failed_waypoint == 1
    assert "shoulder" in r.message
    assert r.n_control_steps > 0  # the first waypoint ran


def test_unreachable_by_ik(scene):
    # inside the 0.855 m sphere but not reachable pointing straight down at shoulder height
    m, d, info = fresh(scene)
    sh = d.joint(info.arm_joints[1]).xanchor.copy()
    plan = (Waypoint(sh + [0.84, 0.0, 0.0], DOWN, 1.0, 0.5, 0.0),)
    r = execute(m, d, plan, info)
    assert r.status == "unreachable" and r.failed_waypoint == 0, (r.status, r.message)
    assert "IK stays" in r.message


def test_nan_and_invalid_targets(scene):
    m, d, info = fresh(scene)
    q0 = d.qpos.copy()
    p = d.site(info.tcp_site).xpos.copy()
    for bad in (Waypoint(np.array([np.nan, 0, 0.5]), DOWN),
                Waypoint(p, np.array([np.nan, 0, 0, 1.0])),
                Waypoint(p, np.zeros(4)),
                Waypoint(p, DOWN, speed=0.0),
                Waypoint(p, DOWN, settle=-1.0)):
        r = execute(m, d, (Waypoint(p, DOWN), bad), info)
        assert r.status == "ik_failure" and r.failed_waypoint == 1, r
        assert r.n_control_steps == 0 and r.tcp_path.shape == (0, 3)
    assert np.array_equal(d.qpos, q0)
    ik = TcpIK(m, info)
    ik.reset(d)
    res = ik.solve(np.array([np.nan, 0, 0]), DOWN, 0.02)
    assert res.error is not None and not res.converged


def test_unstable_classified(scene, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo's warning handler appends to ./MUJOCO_LOG.TXT
    m, d, info = fresh(scene)
    p = d.site(info.tcp_site).xpos.copy()

    def poison(m_, d_, t):
        if t > 0.1:
            d_.qvel[:] = np.nan

    r = execute(m, d, (Waypoint(p + [0, 0, -0.05], DOWN, 1.0, 0.1, 0.5),), info, on_control_step=poison)
    assert r.status == "unstable" and r.failed_waypoint == 0, r.message


def test_timeout(scene):
    m, d, info = fresh(scene)
    p = d.site(info.tcp_site).xpos.copy()
    r = execute(m, d, (Waypoint(p + [0, 0.2, 0], DOWN, 1.0, 0.05, 0.0),), info, ExecConfig(max_time=0.5))
    assert r.status == "timeout" and r.failed_waypoint == 0
    assert r.sim_time == pytest.approx(0.5, abs=0.03)


def test_ik_converges_and_matches_forward_kinematics(scene):
    m, d, info = fresh(scene)
    ik = TcpIK(m, info)
    ik.reset(d)
    check = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    lo, hi = m.jnt_range[[m.joint(n).id for n in info.arm_joints]].T
    for _ in range(5):
        target = np.array([0.45, 0.0, T + 0.15]) + rng.uniform(-0.15, 0.15, 3)
        quat = top_down_quat(rng.uniform(-1.0, 1.0))
        res = ik.solve_converged(target, quat, 0.02, max_steps=60)
        assert res.error is None and res.converged, res
        for _ in range(100):  # let the posture (null space) settle too
            res = ik.solve(target, quat, 0.02, pos_tol=0.0, ori_tol=0.0)
        # independent forward kinematics of the IK solution
        check.qpos[:] = d.qpos
        check.qpos[ik.scene_arm_qadr] = res.q_arm
        mujoco.mj_kinematics(m, check)
        assert np.linalg.norm(check.site(info.tcp_site).xpos - target) < 1e-3
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, check.site(info.tcp_site).xmat)
        assert quat_angle(q, quat) < 1e-2
        assert np.all(res.q_arm >= lo - 1e-9) and np.all(res.q_arm <= hi + 1e-9)
        # finite-difference consistency: a 1 mm target step moves the FK TCP by that step
        p0 = check.site(info.tcp_site).xpos.copy()
        delta = rng.normal(size=3)
        delta *= 1e-3 / np.linalg.norm(delta)
        res2 = ik.solve(p0 + delta, quat, 0.02, max_iters=1)
        check.qpos[ik.scene_arm_qadr] = res2.q_arm
        mujoco.mj_kinematics(m, check)
        moved = check.site(info.tcp_site).xpos - p0
        assert np.linalg.norm(moved - delta) < 2e-4


def test_ik_leaves_free_body_untouched(scene):
    m, d, info = fresh(scene)
    adr = m.joint("box_free").qposadr[0]
    box_q = d.qpos[adr:adr + 7].copy()
    d_before = d.qpos.copy()
    ik = TcpIK(m, info, robot_only=False)  # the freezing mechanism on the scene model itself
    ik.reset(d)
    fq = [m.joint(n).qposadr[0] for n in info.finger_joints]
    for k in range(30):
        ik.solve(np.array([0.4 + 0.005 * k, 0.1, T + 0.1]), top_down_quat(0.3), 0.02)
    assert np.array_equal(ik.q[adr:adr + 7], box_q)  # frozen exactly in the IK configuration
    assert np.array_equal(ik.q[fq], d.qpos[fq])  # fingers frozen too
    assert np.array_equal(d.qpos, d_before)  # and the simulation state was not touched
    assert np.abs(ik.q_arm - d.qpos[ik.scene_arm_qadr]).max() > 0.05  # while the arm did move
    # with physics: a resting box far from the arm stays put during a plan
    r = execute(m, d, (Waypoint(np.array([0.5, -0.1, T + 0.15]), DOWN, 1.0, 0.2, 0.2),), info, ik=ik)
    assert r.status == "ok"
    np.testing.assert_allclose(d.qpos[adr:adr + 3], box_q[:3], atol=1e-3)


@pytest.mark.parametrize("robot_only", [True, False])
def test_a_finger_just_past_its_limit_does_not_make_the_ik_infeasible(scene, robot_only):
    """After a plan the open fingers may rest a few um past their range (what a second round
    starts from): the IK clips the frozen DOFs into range, so the QP keeps a solution."""
    m, d, info = fresh(scene)
    fq = [m.joint(n).qposadr[0] for n in info.finger_joints]
    hi = m.jnt_range[[m.joint(n).id for n in info.finger_joints], 1]
    d.qpos[fq] = hi + 2e-6
    ik = TcpIK(m, info, robot_only=robot_only)
    ik.reset(d)
    assert np.all(ik.q[[ik.model.joint(n).qposadr[0] for n in info.finger_joints]] <= hi)
    res = ik.solve_converged(np.array([0.45, 0.05, T + 0.2]), top_down_quat(0.2), 0.02, max_steps=60)
    assert res.error is None and res.converged, res


@pytest.mark.parametrize("kind", KINDS)
def test_grasp_and_lift_box(kind):
    """5 cm, 0.2 kg box: top-down approach, close, lift 10 cm -> box rises > 8 cm."""
    m, d, info = build_scene(kind, box_xy=(0.5, 0.0))
    bx = np.array([0.5, 0.0, T + 0.025])
    z0 = d.body("box").xpos[2]
    plan = (
        Waypoint(bx + [0, 0, 0.15], DOWN, 1.0, 0.25, 0.0),  # above, open
        Waypoint(bx, DOWN, 1.0, 0.1, 0.2),  # descend, TCP at the box centre
        Waypoint(bx, DOWN, 0.0, 0.1, 0.8),  # close
        Waypoint(bx + [0, 0, 0.10], DOWN, 0.0, 0.1, 0.5),  # lift 10 cm
    )
    r = execute(m, d, plan, info)
    assert r.status == "ok", r.message
    dz = d.body("box").xpos[2] - z0
    fq = [m.joint(n).qposadr[0] for n in info.finger_joints]
    print(f"\n{kind}: box lifted {dz * 100:.2f} cm, fingers {d.qpos[fq]}")
    assert dz > 0.08
    assert np.all(d.qpos[fq] > 0.015)  # fingers stopped by the box
    assert np.linalg.norm(d.body("box").xpos[:2] - bx[:2]) < 0.01
    assert sum(w.number for w in d.warning) == 0


def test_robot_only_ik_model_matches_ik_on_the_scene_model(scene):
    """The default IK runs on a kinematic copy of the robot alone; it must solve the same problem."""
    m, d, info = fresh(scene)
    small, full = TcpIK(m, info), TcpIK(m, info, robot_only=False)
    assert not small.on_scene_model and full.on_scene_model
    assert small.model.nv < full.model.nv  # the free box is not in the copy
    small.reset(d)
    full.reset(d)
    p0 = d.site(info.tcp_site).xpos.copy()
    for k in range(20):  # a short path: the same IK steps on both models
        target = p0 + np.array([0.004 * k, -0.003 * k, -0.002 * k])
        a = small.solve(target, DOWN, 0.02)
        b = full.solve(target, DOWN, 0.02)
        assert a.error is None and b.error is None
        assert np.allclose(a.q_arm, b.q_arm, atol=1e-6), (k, a.q_arm - b.q_arm)
    assert np.allclose(small.tcp_pose()[0], full.tcp_pose()[0], atol=1e-7)


# -- the controller's parts ------------------------------------------------------------------------

def _rot_angle_ref(q1, q2):
    """Rotation angle between two quaternions from their matrices (independent of quat_angle)."""
    c = (np.trace(quat_to_mat(q1).T @ quat_to_mat(q2)) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


@pytest.mark.parametrize("dist, yaw1, speed", [(0.3, 0.0, 0.1), (0.01, 2.5, 0.2), (0.0, -1.0, 0.1), (0.2, 0.2, 0.05)])
def test_segment_interpolation(dist, yaw1, speed):
    dt, w = 0.02, 1.5
    start = Pose(np.array([0.4, -0.1, 0.6]), top_down_quat(0.0))
    goal = Pose(start.pos + dist * np.array([0.6, 0.8, 0.0]), top_down_quat(yaw1))
    seg = plan_segment(start, goal, speed, w, dt)
    ang = _rot_angle_ref(start.quat, goal.quat)
    expected_duration = max(dist / speed, ang / w)
    assert seg.duration == pytest.approx(expected_duration, abs=1e-9)
    assert seg.n_steps == max(1, int(np.ceil(expected_duration / dt - 1e-9)))
    poses = list(seg.poses())
    assert len(poses) == seg.n_steps
    np.testing.assert_allclose(poses[-1].pos, goal.pos, atol=1e-12)  # ends at the goal
    assert _rot_angle_ref(poses[-1].quat, goal.quat) < 1e-6
    prev = start
    from_start = []
    for p in poses:  # never faster than allowed (position and rotation per step)
        assert np.linalg.norm(p.pos - prev.pos) <= speed * dt + 1e-12
        assert _rot_angle_ref(prev.quat, p.quat) <= w * dt + 1e-6
        np.testing.assert_allclose(np.linalg.norm(p.quat), 1.0, atol=1e-12)
        from_start.append(_rot_angle_ref(start.quat, p.quat))
        prev = p
    if ang > 1e-6:  # slerp: the angle from the start grows monotonically to the total angle
        assert np.all(np.diff(from_start) > 0)
        assert from_start[-1] == pytest.approx(ang, abs=1e-6)
    # positions on the straight line, evenly spaced
    s = np.array([np.dot(p.pos - start.pos, goal.pos - start.pos) for p in poses]) / max(dist**2, 1e-300)
    if dist > 0:
        np.testing.assert_allclose(s, np.arange(1, seg.n_steps + 1) / seg.n_steps, atol=1e-9)


def test_segment_rejects_bad_speeds():
    p = Pose(np.zeros(3), DOWN)
    for speed, w, dt in ((0.0, 1.0, 0.02), (0.1, 0.0, 0.02), (0.1, 1.0, 0.0)):
        with pytest.raises(ValueError, match="must be > 0"):
            plan_segment(p, p, speed, w, dt)


def test_reach_monitor_reached_and_lagging_tcp():
    m = ReachMonitor(0.01, 0.05, stall_steps=3)
    # IK on target, physical TCP lagging 3 steps: hold, never counted as a stall
    seq = [(0.001, 0.0, 0.05, 0.0)] * 5 + [(0.001, 0.0, 0.009, 0.04)]
    got = [m.update(*e) for e in seq]
    assert got == [Hold.HOLD] * 5 + [Hold.REACHED]
    assert m.stall == 0
    m = ReachMonitor(0.01, 0.05, stall_steps=3)
    assert m.update(0.001, 0.0, 0.0, 0.06) is Hold.HOLD  # physical orientation out of tolerance
    assert m.stall == 0
    # IK orientation out of tolerance (position fine): counts towards a stall
    got = [m.update(0.001, 0.06, 0.0, 0.0) for _ in range(4)]
    assert got == [Hold.HOLD, Hold.HOLD, Hold.HOLD, Hold.STALLED]


def test_reach_monitor_stall_logic():
    # IK error improving by more than min_improvement each step: never a stall
    m = ReachMonitor(0.01, 0.05, stall_steps=3, min_improvement=1e-4)
    errs = 0.1 - 0.002 * np.arange(30)
    assert all(m.update(e, 0.0, 1.0, 1.0) is Hold.HOLD for e in errs)
    # then flat: the first flat step after a new best is the 1st non-improving one -> stall on the 3rd
    got = [m.update(errs[-1], 0.0, 1.0, 1.0) for _ in range(3)]
    assert got == [Hold.HOLD, Hold.HOLD, Hold.STALLED]
    # improvements smaller than min_improvement count as no improvement; a real one resets
    m = ReachMonitor(0.01, 0.05, stall_steps=3, min_improvement=1e-3)
    assert m.update(0.05, 0.0, 1.0, 1.0) is Hold.HOLD  # first value: a new best
    assert m.update(0.0495, 0.0, 1.0, 1.0) is Hold.HOLD  # -0.5 mm < 1 mm: stall 1
    assert m.update(0.045, 0.0, 1.0, 1.0) is Hold.HOLD  # -4.5 mm from best: reset
    assert m.stall == 0 and m.best == pytest.approx(0.045)
    assert [m.update(0.045, 0.0, 1.0, 1.0) for _ in range(3)][-1] is Hold.STALLED
    # the progress measure weighs the orientation error: pos + ori_weight * ori
    m = ReachMonitor(0.01, 0.05, stall_steps=2, ori_weight=0.1, min_improvement=1e-4)
    m.update(0.0, 0.5, 1.0, 1.0)  # IK position fine, orientation 0.5 rad out: measure 0.05
    assert m.best == pytest.approx(0.05)
    m.update(0.0, 0.499, 1.0, 1.0)  # 0.0499: improvement of 1e-4, not more -> stall 1
    assert m.stall == 1
    with pytest.raises(ValueError):
        ReachMonitor(0.01, 0.05, stall_steps=0)


def test_qp_assembly_matches_mink_solve_ik_bitwise(scene):
    """TcpQP is the same problem as mink.solve_ik: the velocity agrees to the bit."""
    import mink

    m, d, info = fresh(scene)
    rng = np.random.default_rng(1)
    for robot_only in (True, False):
        ik = TcpIK(m, info, robot_only=robot_only)
        ik.reset(d)
        assert ik._qp is not None
        cfg = ik.configuration
        for k in range(12):
            q = cfg.data.qpos.copy()
            q[ik.arm_qadr] = np.clip(q[ik.arm_qadr] + rng.normal(scale=0.3, size=7), ik.arm_lo, ik.arm_hi)
            cfg.update(q)
            target = np.array([0.45, 0.0, T + 0.2]) + rng.uniform(-0.2, 0.2, 3)
            ik.frame_task.set_target(mink.SE3(np.concatenate([top_down_quat(rng.uniform(-2, 2)), target])))
            h = (0.02, 0.0066, 0.02, 0.001)[k % 4]  # dt changes: the cached velocity bounds follow
            if k == 6:
                ik.posture_task.set_cost(5e-3)  # and so do the cached posture rows
            v_ref = mink.solve_ik(cfg, ik.tasks, h, "daqp", limits=ik.limits, constraints=ik.constraints)
            v = ik._qp.velocity(cfg, h)
            assert v.tobytes() == v_ref.tobytes(), (robot_only, k, np.abs(v - v_ref).max())
        assert np.abs(v).max() > 0  # a real solve, not a zero velocity


def test_bad_robot_name_raises_not_an_episode_outcome(scene):
    m, d, info = fresh(scene)
    bad = info._replace(arm_joints=info.arm_joints[:6] + ("panda/joint_typo",))
    p = d.site(info.tcp_site).xpos.copy()
    with pytest.raises(ValueError, match="panda/joint_typo"):
        execute(m, d, (Waypoint(p, DOWN),), bad)
    with pytest.raises(ValueError, match="panda/joint_typo"):
        TcpIK(m, bad)
    with pytest.raises(ValueError, match="actuator 'panda/nope'"):
        execute(m, d, (Waypoint(p, DOWN),), info._replace(gripper_actuator="panda/nope"))


def test_ik_fallback_is_flagged(scene, monkeypatch):
    import sim2d3d.execute.ik as ik_module

    m, d, info = fresh(scene)
    assert TcpIK(m, info).fallback is None and TcpIK(m, info, robot_only=False).fallback is None

    def broken(*args):
        raise ValueError("mesh file missing")

    monkeypatch.setattr(ik_module, "_robot_model", broken)
    IKS.clear()  # the executor builds its IK afresh (an IK kept from an earlier test has no fallback)
    ik = TcpIK(m, info)
    assert ik.on_scene_model and "did not build" in ik.fallback and "mesh file missing" in ik.fallback
    p = d.site(info.tcp_site).xpos.copy()
    r = execute(m, d, (Waypoint(p + [0.0, 0.05, 0.0], DOWN, 1.0, 0.2, 0.0),), info)
    assert r.status == "ok" and r.flags == (IK_FALLBACK_FLAG,)

    def bug(*args):
        raise TypeError("a code bug")

    monkeypatch.setattr(ik_module, "_robot_model", bug)
    with pytest.raises(TypeError, match="a code bug"):  # only build errors fall back
        TcpIK(m, info)


def test_ik_fallback_robot_not_on_the_world_body():
    robot_spec, info = load_robot("ours")
    s = mujoco.MjSpec()
    s.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.1])
    s.worldbody.add_body(name="pedestal", pos=[0, 0, T])
    info = attach_robot(s, robot_spec, info, parent_body="pedestal")
    m = s.compile()
    ik = TcpIK(m, info)
    assert ik.on_scene_model and ik.fallback == "robot base is not a child of the world body"


def test_robot_facts_from_robot_info(scene):
    m, d, info = fresh(scene)
    p = d.site(info.tcp_site).xpos.copy()
    dist = np.linalg.norm(p - d.joint(info.arm_joints[1]).xanchor)  # the TCP from the shoulder
    # reach radius: the robot's unless ExecConfig overrides it
    near = info._replace(reach_radius_m=0.9 * dist)
    r = execute(m, d, (Waypoint(p, DOWN),), near)
    assert r.status == "unreachable" and f"(> {0.9 * dist} m)" in r.message and r.n_control_steps == 0
    assert execute(m, d, (Waypoint(p, DOWN),), near, ExecConfig(reach_radius=1.1 * dist)).status == "ok"
    m, d, info = fresh(scene)
    # joint velocity limits: the IK's per-solve joint step stays within v_max * h
    slow = info._replace(joint_vel_limits=(0.1,) * 7)
    target = p + np.array([0.1, 0.1, -0.1])
    for inf, vmax in ((slow, 0.1), (info, max(info.joint_vel_limits))):
        ik = TcpIK(m, inf)
        ik.reset(d)
        q0 = ik.q_arm
        ik.solve(target, DOWN, 0.02, max_iters=1, pos_tol=0.0, ori_tol=0.0)
        step = np.abs(ik.q_arm - q0).max()
        assert step <= vmax * 0.02 + 1e-9
    assert step > 0.1 * 0.02 + 1e-6  # with the Panda's limits the same solve moves further
    with pytest.raises(ValueError, match="7 arm joints"):
        TcpIK(m, info._replace(joint_vel_limits=(1.0,) * 6))
    assert len(PANDA_JOINT_VEL_LIMITS) == 7 and tuple(info.joint_vel_limits) == tuple(PANDA_JOINT_VEL_LIMITS)


def test_ik_generic_path_gives_the_same_solves(scene):
    """TcpIK without the cached QP (mink.solve_ik, e.g. for another solver) follows the same path."""
    m, d, info = fresh(scene)
    fast, generic = TcpIK(m, info), TcpIK(m, info)
    generic._qp = None
    fast.reset(d)
    generic.reset(d)
    p0 = d.site(info.tcp_site).xpos.copy()
    for k in range(25):
        target = p0 + np.array([0.006 * k, -0.004 * k, -0.003 * k])
        a = fast.solve(target, top_down_quat(0.02 * k), 0.02)
        b = generic.solve(target, top_down_quat(0.02 * k), 0.02)
        assert a.q_arm.tobytes() == b.q_arm.tobytes() and a.n_solves == b.n_solves and a.error is None
    assert fast.n_solves == generic.n_solves > 25


def test_solve_reports_the_errors_of_the_configuration_it_leaves(scene, monkeypatch):
    """Whatever the iteration count, tolerance or a failing QP: pos_err / ori_err are `errors` at the
    configuration `solve` leaves, and `converged` says whether both are within tolerance."""
    import mink

    m, d, info = fresh(scene)
    ik = TcpIK(m, info)
    ik.reset(d)
    p0, R0 = ik.tcp_pose()
    q0 = np.zeros(4)
    mujoco.mju_mat2Quat(q0, R0.ravel())
    step, calls = TcpIK._step, [0]

    def flaky(self, h):
        calls[0] += 1
        if calls[0] % 5 == 0:
            raise mink.NoSolutionFound("daqp")
        return step(self, h)

    monkeypatch.setattr(TcpIK, "_step", flaky)
    rng = np.random.default_rng(7)
    failed = 0
    for k in range(120):
        scale = (0.002, 0.02, 0.2)[k % 3]
        pos, quat = p0 + rng.normal(0, scale, 3), q0 + rng.normal(0, scale, 4)
        pos_tol = (1e-4, 1e-3)[k % 2]
        r = ik.solve(pos, quat, 0.02, max_iters=(1, 2, 3, 6)[k % 4], pos_tol=pos_tol, ori_tol=1e-3)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, quat / np.linalg.norm(quat))  # the target rotation as solve makes it
        R = R.reshape(3, 3)
        assert (r.pos_err, r.ori_err) == ik.errors(pos, R)
        assert r.converged == (r.error is None and r.pos_err <= pos_tol and r.ori_err <= 1e-3)
        failed += r.error is not None
    assert 0 < failed < 120


def test_index_slice_selects_what_the_indices_select():
    from sim2d3d.execute.qp import index_slice

    x = np.arange(20.0) * 1.5
    for idx in ([3, 4, 5, 6], [0], list(range(20))):
        sl = index_slice(idx)
        assert sl is not None and np.array_equal(x[sl], x[idx]) and np.shares_memory(x[sl], x)
    for idx in ([], [3, 5, 6], [4, 3], [2, 2]):
        assert index_slice(idx) is None
