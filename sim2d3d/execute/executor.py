"""Make the simulated Panda follow a TCP `Plan`: interpolation + mink IK at control rate + physics.

Per control step (`ExecConfig.control_dt`, default 0.02 s = `nsub` physics steps):

1. the TCP target moves along the current segment (linear position at <= waypoint speed, slerp
   orientation at <= `max_ang_speed`); the IK solves for the target at the END of the step;
2. arm ctrl = q_ik + ff * (kv/kp) * qdot_ik (position servos with velocity feed-forward: the
   menagerie-style actuators are PD servos ``kp (ctrl - q) - kv qdot``; without the feed-forward a
   joint lags ``kv/kp = 0.1 s`` behind a moving target, i.e. 1 cm at 0.1 m/s); gripper ctrl
   = gripper fraction * 255;
3. ``mujoco.mj_step(model, data, nstep=nsub)`` (no Python per physics step);
4. instability check (non-finite state or a new MuJoCo warning) and `on_control_step(model, data, t)`.

Each waypoint: move (interpolate to it), reach (hold until the physical TCP is within
`reach_tol`/`ori_tol`, at most `reach_wait` s; the IK must converge to the target within tolerance,
otherwise -> "unreachable"), then dwell `settle` s. A physical TCP that cannot get there although
the IK did (e.g. blocked by contact while pressing onto a surface) is not a failure: the plan goes
on after `reach_wait`, the miss shows in `waypoint_errors`.

Tracking error: at every control step, ``|p_tcp_physical(t) - p_target(t)|`` with the target the
IK was given for that instant; `tracking_error_mean/max` are over all control steps of the run
(moving and holding). `waypoint_errors[i]` is that error at the end of waypoint i's dwell.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.execute.ik import PANDA_JOINT_VEL_LIMITS, TcpIK
from sim2d3d.execute.plan import Waypoint, quat_angle, slerp
from sim2d3d.robot.loader import RobotInfo

STATUSES = ("ok", "unreachable", "ik_failure", "unstable", "timeout")


@dataclass
class ExecConfig:
    control_dt: float = 0.02  # [s] control period (rounded to a multiple of model.opt.timestep)
    ik_iters: int = 3  # max IK iterations (QP solves) per control step
    ik_pos_tol: float = 1e-4  # [m] IK iterations stop early below this error ...
    ik_ori_tol: float = 1e-3  # [rad] ... and this one
    reach_tol: float = 0.01  # [m] waypoint reached: TCP within this distance
    ori_tol: float = 0.05  # [rad] ... and within this rotation angle
    reach_wait: float = 1.0  # [s] max hold for the physical TCP to reach a waypoint
    max_ang_speed: float = 1.5  # [rad/s] max TCP rotation speed while interpolating
    max_time: float = 60.0  # [s] simulated time budget for the whole plan -> "timeout"
    reach_radius: float = 0.855  # [m] conservative reach sphere around the shoulder (joint 2)
    velocity_ff: float = 1.0  # velocity feed-forward gain (0 disables)
    ik_stall_steps: int = 10  # IK error > tol and not improving for this many steps -> unreachable
    # IK weights (see TcpIK)
    orientation_cost: float = 0.5
    posture_cost: float = 1e-3
    lm_damping: float = 1.0


class ExecResult(NamedTuple):
    status: str  # one of STATUSES
    failed_waypoint: int  # index of the waypoint that failed, -1 when ok
    message: str  # human-readable reason ("" when ok)
    tcp_path: np.ndarray  # (T, 3) physical TCP position after each control step [m]
    target_path: np.ndarray  # (T, 3) commanded TCP target for that instant [m]
    times: np.ndarray  # (T,) data.time after each control step [s]
    tracking_error_mean: float  # mean |tcp_path - target_path| over all control steps [m]
    tracking_error_max: float  # max of the same [m]
    waypoint_errors: np.ndarray  # (n_waypoints,) TCP error at the end of each dwell (nan: not run)
    ik_converged_fraction: float  # control steps whose IK ended within (ik_pos_tol, ik_ori_tol)
    n_ik_solves: int  # QP solves
    n_control_steps: int
    n_physics_steps: int
    sim_time: float  # simulated seconds spent by this call
    time_ik_s: float  # wall seconds in IK
    time_physics_s: float  # wall seconds in mj_step
    wall_time_s: float  # total wall seconds

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class _Abort(Exception):
    def __init__(self, status: str, index: int, message: str):
        super().__init__(message)
        self.status, self.index, self.message = status, index, message


def _valid_waypoint(wp: Waypoint) -> str | None:
    try:
        p = np.asarray(wp.position, dtype=float)
        q = np.asarray(wp.quat, dtype=float)
        g, v, s = float(wp.gripper), float(wp.speed), float(wp.settle)
    except Exception as exc:
        return f"malformed waypoint: {exc}"
    if p.shape != (3,) or q.shape != (4,):
        return f"waypoint shapes position {p.shape} quat {q.shape}, expected (3,) and (4,)"
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q)) and math.isfinite(g)):
        return "non-finite waypoint position / quat / gripper"
    if np.linalg.norm(q) < 1e-9:
        return "zero quaternion"
    if not (math.isfinite(v) and v > 0):
        return f"speed must be > 0, got {v}"
    if not (math.isfinite(s) and s >= 0):
        return f"settle must be >= 0, got {s}"
    return None


def execute(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    plan: Sequence[Waypoint],
    info: RobotInfo,
    cfg: ExecConfig | None = None,
    on_control_step: Callable[[mujoco.MjModel, mujoco.MjData, float], None] | None = None,
    *,
    ik: TcpIK | None = None,
) -> ExecResult:
    """Run `plan` from the current state of `data`; never raises for IK / reach / stability
    problems: they come back as `ExecResult.status`. Pass a prebuilt `ik` (TcpIK on `model`) to
    reuse it across calls."""
    cfg = cfg or ExecConfig()
    wall0 = time.perf_counter()
    t_start = float(data.time)
    nsub = max(1, int(round(cfg.control_dt / model.opt.timestep)))
    dt = nsub * model.opt.timestep

    site = model.site(info.tcp_site).id
    arm_u = np.array([model.actuator(n).id for n in info.arm_actuators])
    grip_u = model.actuator(info.gripper_actuator).id
    shoulder_j = model.joint(info.arm_joints[1]).id
    g_lo, g_hi = info.gripper_ctrl_range
    u_lo, u_hi = model.actuator_ctrlrange[arm_u, 0], model.actuator_ctrlrange[arm_u, 1]
    kp = model.actuator_gainprm[arm_u, 0]
    kv = -model.actuator_biasprm[arm_u, 2]
    ff = cfg.velocity_ff * np.where(kp > 0, kv / np.maximum(kp, 1e-12), 0.0)
    vmax = np.array(PANDA_JOINT_VEL_LIMITS)

    tcp_path: list[np.ndarray] = []
    target_path: list[np.ndarray] = []
    times: list[float] = []
    wp_err = np.full(len(plan), np.nan)
    counters = {"ik": 0.0, "phys": 0.0, "steps": 0, "conv": 0, "solves": 0}
    warn0 = data.warning.number.copy()

    def result(status: str, index: int, message: str) -> ExecResult:
        tp = np.array(tcp_path).reshape(-1, 3)
        gp = np.array(target_path).reshape(-1, 3)
        e = np.linalg.norm(tp - gp, axis=1) if len(tp) else np.zeros(0)
        finite = e[np.isfinite(e)]
        n = counters["steps"]
        return ExecResult(
            status=status,
            failed_waypoint=index,
            message=message,
            tcp_path=tp,
            target_path=gp,
            times=np.array(times),
            tracking_error_mean=float(finite.mean()) if len(finite) else float("nan"),
            tracking_error_max=float(finite.max()) if len(finite) else float("nan"),
            waypoint_errors=wp_err,
            ik_converged_fraction=counters["conv"] / n if n else 0.0,
            n_ik_solves=int(counters["solves"]),
            n_control_steps=int(n),
            n_physics_steps=int(n * nsub),
            sim_time=float(data.time) - t_start,
            time_ik_s=counters["ik"],
            time_physics_s=counters["phys"],
            wall_time_s=time.perf_counter() - wall0,
        )

    # Validate the whole plan first: an invalid waypoint is an IK failure before anything moves.
    for i, wp in enumerate(plan):
        why = _valid_waypoint(wp)
        if why is not None:
            return result("ik_failure", i, f"waypoint {i}: {why}")

    try:
        if ik is None:
            ik = TcpIK(
                model,
                info,
                orientation_cost=cfg.orientation_cost,
                posture_cost=cfg.posture_cost,
                lm_damping=cfg.lm_damping,
            )
        ik.reset(data)
    except Exception as exc:
        return result("ik_failure", 0 if len(plan) else -1, f"IK setup failed: {exc}")

    mujoco.mj_kinematics(model, data)
    cur_pos = data.site_xpos[site].copy()
    cur_quat = np.zeros(4)
    mujoco.mju_mat2Quat(cur_quat, data.site_xmat[site])
    q_prev = ik.q_arm

    def control_step(i: int, pos: np.ndarray, quat: np.ndarray, R: np.ndarray) -> tuple:
        nonlocal q_prev
        if data.time - t_start > cfg.max_time - 1e-9:
            raise _Abort("timeout", i, f"plan exceeded max_time {cfg.max_time:.1f} s")
        t0 = time.perf_counter()
        res = ik.solve(
            pos, quat, dt, max_iters=cfg.ik_iters, pos_tol=cfg.ik_pos_tol, ori_tol=cfg.ik_ori_tol
        )
        counters["ik"] += time.perf_counter() - t0
        counters["solves"] += res.n_solves
        if res.error is not None:
            raise _Abort("ik_failure", i, f"waypoint {i}: IK failed: {res.error}")
        counters["conv"] += bool(res.converged)
        qd = np.clip((res.q_arm - q_prev) / dt, -vmax, vmax)
        q_prev = res.q_arm
        data.ctrl[arm_u] = np.clip(res.q_arm + ff * qd, u_lo, u_hi)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=nsub)
        counters["phys"] += time.perf_counter() - t0
        counters["steps"] += 1
        warn = data.warning.number.copy()
        if np.any(warn > warn0) or not (
            np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
        ):
            names = [mujoco.mjtWarning(k).name for k in np.nonzero(warn > warn0)[0]]
            raise _Abort("unstable", i, f"waypoint {i}: simulation unstable {names or 'NaN state'}")
        p = data.site_xpos[site].copy()
        tcp_path.append(p)
        target_path.append(np.array(pos, dtype=float))
        times.append(float(data.time))
        if on_control_step is not None:
            on_control_step(model, data, float(data.time))
        e_pos = float(np.linalg.norm(p - pos))
        Rp = data.site_xmat[site].reshape(3, 3)
        e_ori = float(np.arccos(np.clip((np.trace(Rp.T @ R) - 1) * 0.5, -1.0, 1.0)))
        return res, e_pos, e_ori

    try:
        for i, wp in enumerate(plan):
            goal_p = np.asarray(wp.position, dtype=float)
            goal_q = np.asarray(wp.quat, dtype=float)
            goal_q = goal_q / np.linalg.norm(goal_q)
            shoulder = data.xanchor[shoulder_j]
            dist_sh = float(np.linalg.norm(goal_p - shoulder))
            if dist_sh > cfg.reach_radius:
                raise _Abort(
                    "unreachable",
                    i,
                    f"waypoint {i} is {dist_sh:.3f} m from the shoulder (> {cfg.reach_radius} m)",
                )
            data.ctrl[grip_u] = g_lo + float(np.clip(wp.gripper, 0.0, 1.0)) * (g_hi - g_lo)
            Rg = np.zeros(9)
            mujoco.mju_quat2Mat(Rg, goal_q)
            Rg = Rg.reshape(3, 3)
            # 1. move
            dist = float(np.linalg.norm(goal_p - cur_pos))
            ang = quat_angle(cur_quat, goal_q)
            duration = max(dist / float(wp.speed), ang / cfg.max_ang_speed)
            n_move = max(1, int(math.ceil(duration / dt - 1e-9)))
            for k in range(1, n_move + 1):
                s = k / n_move
                qk = slerp(cur_quat, goal_q, s) if ang > 1e-9 else goal_q
                Rk = np.zeros(9)
                mujoco.mju_quat2Mat(Rk, qk)
                control_step(i, cur_pos + s * (goal_p - cur_pos), qk, Rk.reshape(3, 3))
            cur_pos, cur_quat = goal_p, goal_q
            # 2. reach: hold until the physical TCP is there (IK must get there)
            n_wait = max(1, int(math.ceil(cfg.reach_wait / dt)))
            best, stall = np.inf, 0
            for _ in range(n_wait):
                res, e_pos, e_ori = control_step(i, goal_p, goal_q, Rg)
                ik_ok = res.pos_err <= cfg.reach_tol and res.ori_err <= cfg.ori_tol
                if ik_ok and e_pos <= cfg.reach_tol and e_ori <= cfg.ori_tol:
                    break
                if not ik_ok:
                    metric = res.pos_err + 0.1 * res.ori_err
                    if metric < best - 1e-4:
                        best, stall = metric, 0
                    else:
                        stall += 1
                    if stall >= cfg.ik_stall_steps:
                        break
            ik_pe, ik_oe = ik.errors(goal_p, Rg)
            if ik_pe > cfg.reach_tol or ik_oe > cfg.ori_tol:
                raise _Abort(
                    "unreachable",
                    i,
                    f"waypoint {i}: IK stays {ik_pe * 1000:.1f} mm / {np.degrees(ik_oe):.1f} deg "
                    "from the target",
                )
            # 3. dwell
            n_settle = int(round(float(wp.settle) / dt))
            e_pos = float(np.linalg.norm(data.site_xpos[site] - goal_p))
            for _ in range(n_settle):
                _, e_pos, _ = control_step(i, goal_p, goal_q, Rg)
            wp_err[i] = e_pos
    except _Abort as ab:
        return result(ab.status, ab.index, ab.message)
    return result("ok", -1, "")
