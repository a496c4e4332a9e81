"""Make the simulated Panda follow a TCP `Plan`: interpolation + mink IK at control rate + physics.

The controller is made of small named parts:

- `interpolate.plan_segment`: the move towards a waypoint (linear position at <= waypoint speed,
  slerp orientation at <= `max_ang_speed`), one target per control step (`control_dt`, default
  0.02 s = `nsub` physics steps), the IK solving for the target at the END of the step;
- `servo.Servo.step`: IK solve, arm ctrl with velocity feed-forward, ``mj_step(nstep=nsub)``,
  instability check (non-finite state or a new MuJoCo warning), `on_control_step(model, data, t)`;
- `monitor.ReachMonitor`: when holding a waypoint may stop (reached, or the IK stalled);
- the dwell: `settle` seconds of holding.

Each waypoint: reach-sphere check (`ExecConfig.reach_radius`, default the robot's
`RobotInfo.reach_radius_m` around the shoulder joint) -> "unreachable"; move; reach (hold until
the physical TCP is within `reach_tol`/`ori_tol`, at most `reach_wait` s; the IK must converge to
the target within tolerance, otherwise -> "unreachable"); dwell `settle` s. A physical TCP that
cannot get there although the IK did (e.g. blocked by contact while pressing onto a surface) is not
a failure: the plan goes on after `reach_wait`, the miss shows in `waypoint_errors`.

Tracking error: at every control step, ``|p_tcp_physical(t) - p_target(t)|`` with the target the
IK was given for that instant; `tracking_error_mean/max` are over all control steps of the run
(moving and holding). `waypoint_errors[i]` is that error at the end of waypoint i's dwell.

Episode outcomes (IK failure, unreachable, unstable, timeout) come back in `ExecResult.status`;
code bugs raise (e.g. a `RobotInfo` name that is not in the model: ValueError naming it).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.execute.ik import TcpIK
from sim2d3d.execute.ik_cache import IKS
from sim2d3d.execute.interpolate import Pose, plan_segment
from sim2d3d.execute.contact import HandForce, guarded_move, spiral_search, wiggle_offsets
from sim2d3d.execute.monitor import Hold, ReachMonitor
from sim2d3d.execute.plan import Waypoint
from sim2d3d.execute.servo import ControlCallback, IKSettings, Servo, ServoLog, Stop, substeps
from sim2d3d.results import Failure
from sim2d3d.robot.loader import RobotInfo, require_names

STOPS = (Failure.UNREACHABLE, Failure.IK_FAILURE, Failure.UNSTABLE, Failure.TIMEOUT)
"""The failure categories the controller can stop a plan with."""
STATUSES = ("ok", *(f.value for f in STOPS))
IK_FALLBACK_FLAG = "ik_full_model_fallback"
"""`ExecResult.flags` entry: the IK ran on the whole scene model (see `TcpIK.fallback`)."""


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
    reach_radius: float | None = None  # [m] reach sphere around the shoulder; None: the robot's
    velocity_ff: float = 1.0  # velocity feed-forward gain (0 disables)
    ik_stall_steps: int = 10  # IK error > tol and not improving for this many steps -> unreachable
    # IK weights (see TcpIK)
    orientation_cost: float = 0.5
    posture_cost: float = 1e-3
    lm_damping: float = 1.0


class ExecResult(NamedTuple):
    status: str  # "ok", or the Failure (a str enum, one of STOPS) the plan stopped with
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
    flags: tuple[str, ...] = ()  # e.g. IK_FALLBACK_FLAG

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def failure(self) -> Failure:
        """The episode failure category of this run (Failure.NONE when the plan ran to its end)."""
        return Failure.NONE if self.ok else Failure.parse(self.status)


class _Run(NamedTuple):
    """What one `execute` call knows beyond its log, to build the result."""

    t_start: float  # data.time at the start [s]
    wall0: float  # perf_counter at the start [s]
    nsub: int  # physics steps per control step
    waypoint_errors: np.ndarray
    flags: tuple[str, ...]


def _result(data: mujoco.MjData, log: ServoLog, run: _Run, status: str, index: int, message: str) -> ExecResult:
    tp = np.array(log.tcp).reshape(-1, 3)
    gp = np.array(log.target).reshape(-1, 3)
    e = np.linalg.norm(tp - gp, axis=1) if len(tp) else np.zeros(0)
    finite = e[np.isfinite(e)]
    n = log.n_steps
    return ExecResult(
        status=status,
        failed_waypoint=index,
        message=message,
        tcp_path=tp,
        target_path=gp,
        times=np.array(log.times),
        tracking_error_mean=float(finite.mean()) if len(finite) else float("nan"),
        tracking_error_max=float(finite.max()) if len(finite) else float("nan"),
        waypoint_errors=run.waypoint_errors,
        ik_converged_fraction=log.n_converged / n if n else 0.0,
        n_ik_solves=int(log.n_solves),
        n_control_steps=int(n),
        n_physics_steps=int(n * run.nsub),
        sim_time=float(data.time) - run.t_start,
        time_ik_s=log.time_ik,
        time_physics_s=log.time_physics,
        wall_time_s=time.perf_counter() - run.wall0,
        flags=run.flags,
    )


def _valid_waypoint(wp: Waypoint) -> str | None:
    try:
        p = np.asarray(wp.position, dtype=float)
        q = np.asarray(wp.quat, dtype=float)
        g, v, s = float(wp.gripper), float(wp.speed), float(wp.settle)
    except (TypeError, ValueError) as exc:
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
    for name in ("stop_force_n", "search_radius_m", "search_step_m", "gripper_ramp_s"):
        if not (math.isfinite(float(getattr(wp, name))) and getattr(wp, name) >= 0):
            return f"{name} must be >= 0, got {getattr(wp, name)}"
    return None


def _goal(wp: Waypoint) -> tuple[Pose, np.ndarray]:
    """The waypoint's pose (unit quaternion) and its rotation matrix (3, 3)."""
    quat = np.asarray(wp.quat, dtype=float)
    quat = quat / np.linalg.norm(quat)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, quat)
    return Pose(np.asarray(wp.position, dtype=float), quat), R.reshape(3, 3)


def _check_reach_sphere(servo: Servo, shoulder_joint: int, i: int, goal: Pose, radius: float) -> None:
    dist = float(np.linalg.norm(goal.pos - servo.data.xanchor[shoulder_joint]))
    if dist > radius:
        raise Stop(Failure.UNREACHABLE, i, f"waypoint {i} is {dist:.3f} m from the shoulder (> {radius} m)")


def _reach(servo: Servo, i: int, goal: Pose, R: np.ndarray, cfg: ExecConfig) -> None:
    """Hold `goal` until reached, stalled or `reach_wait` is up; the IK must end within tolerance."""
    monitor = ReachMonitor(cfg.reach_tol, cfg.ori_tol, cfg.ik_stall_steps)
    for _ in range(max(1, int(math.ceil(cfg.reach_wait / servo.dt)))):
        res, p = servo.step(i, goal)
        e_pos, e_ori = servo.tcp_errors(p, goal.pos, R)
        if monitor.update(res.pos_err, res.ori_err, e_pos, e_ori) is not Hold.HOLD:
            break
    ik_pe, ik_oe = servo.ik.errors(goal.pos, R)
    if ik_pe > cfg.reach_tol or ik_oe > cfg.ori_tol:
        raise Stop(
            Failure.UNREACHABLE, i,
            f"waypoint {i}: IK stays {ik_pe * 1000:.1f} mm / {np.degrees(ik_oe):.1f} deg from the target",
        )


def _dwell(servo: Servo, i: int, goal: Pose, settle: float) -> float:
    """Hold `goal` for `settle` [s]; the physical TCP's distance to it at the end [m]."""
    p = servo.data.site_xpos[servo.site]
    for _ in range(int(round(settle / servo.dt))):
        _, p = servo.step(i, goal)
    return float(np.linalg.norm(p - goal.pos))


def _ramp_gripper(servo: Servo, i: int, goal: Pose, opening: float, ramp_s: float) -> None:
    """Hold `goal` while the gripper's command moves linearly from its present opening to `opening`
    over `ramp_s` [s] (one step per control step, the last one at `opening`)."""
    start, n = servo.gripper_opening(), max(1, int(round(ramp_s / servo.dt)))
    for k in range(1, n + 1):
        servo.set_gripper(start + (opening - start) * k / n)
        servo.step(i, goal)


def _guarded(servo: Servo, i: int, here: Pose, goal: Pose, wp: Waypoint, cfg: ExecConfig,
             force: HandForce) -> tuple[Pose | None, np.ndarray | None]:
    """A contact-terminated move (with its search, if any): the pose it stopped at (None: the goal
    was reached without contact) and the xy offset a search went through at (None: no search / none)."""
    if wp.search_radius_m > 0:
        fine = None
        if wp.search_step_m > 0:  # a fine wiggle, first across the fingers (the tcp's x axis)
            R = np.zeros(9)
            mujoco.mju_quat2Mat(R, goal.quat)
            fine = wiggle_offsets(float(wp.search_radius_m), float(wp.search_step_m), R.reshape(3, 3)[:2, 0])
        end, off = spiral_search(servo, i, here, goal, float(wp.speed), cfg.max_ang_speed, force,
                                 float(wp.stop_force_n), float(wp.search_radius_m), offsets=fine)
        return end, off
    return guarded_move(servo, i, here, goal, float(wp.speed), cfg.max_ang_speed, force, wp.stop_force_n), None


def _waypoints(servo: Servo, plan: Sequence[Waypoint], cfg: ExecConfig, info: RobotInfo, wp_err: np.ndarray) -> None:
    """Move, reach and dwell at every waypoint in turn (raises `Stop`)."""
    shoulder = servo.model.joint(info.arm_joints[1]).id
    radius = info.reach_radius_m if cfg.reach_radius is None else cfg.reach_radius
    here = servo.tcp_pose()
    force = HandForce(servo.model, info.hand_body) if any(wp.stop_force_n > 0 for wp in plan) else None
    shift = None  # (searched xy, offset found) of the last spiral search that went through
    before = None  # the posture target in force before a run of `hold_posture` waypoints
    for i, wp in enumerate(plan):
        if wp.hold_posture and not servo.hold_posture:
            before = servo.ik.posture_arm
        elif servo.hold_posture and not wp.hold_posture:
            servo.ik.set_posture(before)
        servo.hold_posture = bool(wp.hold_posture)
        if shift is not None and np.allclose(np.asarray(wp.position, float)[:2], shift[0]):
            wp = wp._replace(position=np.asarray(wp.position, float) + np.array([*shift[1], 0.0]))
        goal, R = _goal(wp)
        _check_reach_sphere(servo, shoulder, i, goal, radius)
        if wp.gripper_ramp_s <= 0:
            servo.set_gripper(wp.gripper)
        if wp.stop_force_n > 0:
            stopped, off = _guarded(servo, i, here, goal, wp, cfg, force)
            if off is not None:
                shift = (goal.pos[:2].copy(), off)
            if stopped is not None:  # contact: hold where the move stopped, no reach to the goal
                here = stopped
                wp_err[i] = _dwell(servo, i, stopped, float(wp.settle))
                continue
        else:
            for target in plan_segment(here, goal, float(wp.speed), cfg.max_ang_speed, servo.dt).poses():
                servo.step(i, target)
        here = goal
        _reach(servo, i, goal, R, cfg)
        if wp.gripper_ramp_s > 0:
            _ramp_gripper(servo, i, goal, float(wp.gripper), float(wp.gripper_ramp_s))
        wp_err[i] = _dwell(servo, i, goal, float(wp.settle))


def _ik_weights(cfg: ExecConfig) -> dict:
    return {"orientation_cost": float(cfg.orientation_cost), "posture_cost": float(cfg.posture_cost),
            "lm_damping": float(cfg.lm_damping)}


def make_ik(model: mujoco.MjModel, info: RobotInfo, cfg: ExecConfig) -> TcpIK:
    """The executor's IK with the weights of `cfg`."""
    return TcpIK(model, info, **_ik_weights(cfg))


def _kept_ik(model: mujoco.MjModel, info: RobotInfo, cfg: ExecConfig) -> TcpIK:
    """An IK an earlier plan on this robot with these weights used (`ik_cache.IKS`), else a new one."""
    w = _ik_weights(cfg)
    return IKS.get(model, info, tuple(sorted(w.items())), lambda: TcpIK(model, info, **w))


def execute(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    plan: Sequence[Waypoint],
    info: RobotInfo,
    cfg: ExecConfig | None = None,
    on_control_step: ControlCallback | None = None,
    *,
    ik: TcpIK | None = None,
) -> ExecResult:
    """Run `plan` from the current state of `data`; IK / reach / stability problems come back as
    `ExecResult.status`, code bugs (e.g. names of `info` not in `model`) raise. Pass a prebuilt
    `ik` (TcpIK on `model`) to reuse it across calls; without one, an IK kept from an earlier plan
    on the same robot is reset and used (`ik_cache`)."""
    cfg = cfg or ExecConfig()
    run = _Run(float(data.time), time.perf_counter(), substeps(model, cfg.control_dt), np.full(len(plan), np.nan), ())
    require_names(model, info)
    for i, wp in enumerate(plan):  # an invalid waypoint is an IK failure before anything moves
        why = _valid_waypoint(wp)
        if why is not None:
            return _result(data, ServoLog(), run, Failure.IK_FAILURE, i, f"waypoint {i}: {why}")
    ik = ik or _kept_ik(model, info, cfg)
    ik.reset(data)
    run = run._replace(flags=(IK_FALLBACK_FLAG,) if ik.fallback is not None else ())
    mujoco.mj_kinematics(model, data)
    servo = Servo(
        model, data, info, ik, control_dt=cfg.control_dt,
        ik_settings=IKSettings(cfg.ik_iters, cfg.ik_pos_tol, cfg.ik_ori_tol),
        velocity_ff=cfg.velocity_ff, max_time=cfg.max_time, on_control_step=on_control_step,
    )
    try:
        _waypoints(servo, plan, cfg, info, run.waypoint_errors)
    except Stop as stop:
        return _result(data, servo.log, run, stop.status, stop.index, stop.message)
    return _result(data, servo.log, run, "ok", -1, "")
