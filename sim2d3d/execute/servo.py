"""One control step of the executor: IK, servo command with velocity feed-forward, physics.

`Servo.step(i, target)`:

1. the IK solves for the target pose (the pose at the END of the step);
2. arm ctrl = q_ik + ff * (kv/kp) * qdot_ik, qdot_ik the IK's joint velocity clipped to the robot's
   velocity limits (position servos with velocity feed-forward: the menagerie-style actuators are
   PD servos ``kp (ctrl - q) - kv qdot``; without the feed-forward a joint lags ``kv/kp = 0.1 s``
   behind a moving target, i.e. 1 cm at 0.1 m/s);
3. ``mujoco.mj_step(model, data, nstep=nsub)`` (no Python per physics step);
4. instability check (non-finite state or a new MuJoCo warning), recording, `on_control_step`.

A step that cannot go on raises `Stop` (timeout, IK failure, instability) with the waypoint index.
"""

from __future__ import annotations

import math
import time
from typing import Callable, NamedTuple

import mujoco
import numpy as np

from sim2d3d.execute.ik import IKResult, TcpIK
from sim2d3d.execute.interpolate import Pose
from sim2d3d.execute.qp import index_slice
from sim2d3d.results import Failure
from sim2d3d.robot.loader import RobotInfo

ControlCallback = Callable[[mujoco.MjModel, mujoco.MjData, float], None]
_clip = getattr(getattr(np, "_core", None), "umath", np).clip
"""numpy's clip ufunc itself (`np.clip` is a Python wrapper around it: the same result, 1 us more per call)."""


def substeps(model: mujoco.MjModel, control_dt: float) -> int:
    """Physics steps per control step: control_dt [s] rounded to a multiple of the timestep."""
    return max(1, int(round(control_dt / model.opt.timestep)))


class Stop(Exception):
    """The plan stops at waypoint `index` with `status`, the episode's failure category."""

    def __init__(self, status: Failure, index: int, message: str):
        super().__init__(message)
        self.status, self.index, self.message = status, index, message


class IKSettings(NamedTuple):
    max_iters: int  # QP solves per control step at most
    pos_tol: float  # [m] early stop below this position error ...
    ori_tol: float  # [rad] ... and this rotation error


class ServoLog:
    """What the control steps did: paths, times, counters, wall seconds in IK and physics."""

    def __init__(self) -> None:
        self.tcp: list[np.ndarray] = []  # physical TCP after each step [m]
        self.target: list[np.ndarray] = []  # IK target of that step [m]
        self.times: list[float] = []  # data.time after each step [s]
        self.n_steps = self.n_converged = self.n_solves = 0
        self.time_ik = self.time_physics = 0.0


class _Actuators(NamedTuple):
    """Arm and gripper actuator ids with their ranges and feed-forward gains."""

    arm: np.ndarray  # (7,) actuator ids
    lo: np.ndarray  # (7,) ctrl range
    hi: np.ndarray
    ff: np.ndarray  # (7,) velocity feed-forward [s]: velocity_ff * kv / kp
    gripper: int
    gripper_range: tuple[float, float]  # (closed, open) ctrl

    @classmethod
    def of(cls, model: mujoco.MjModel, info: RobotInfo, velocity_ff: float) -> "_Actuators":
        arm = np.array([model.actuator(n).id for n in info.arm_actuators])
        kp = model.actuator_gainprm[arm, 0]
        kv = -model.actuator_biasprm[arm, 2]
        ff = velocity_ff * np.where(kp > 0, kv / np.maximum(kp, 1e-12), 0.0)
        lo, hi = model.actuator_ctrlrange[arm, 0], model.actuator_ctrlrange[arm, 1]
        grip = model.actuator(info.gripper_actuator).id
        return cls(arm, lo, hi, ff, grip, tuple(info.gripper_ctrl_range))


class Servo:
    """Control steps of `dt` = nsub physics steps on (model, data), driven by `ik`."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        info: RobotInfo,
        ik: TcpIK,
        *,
        control_dt: float,
        ik_settings: IKSettings,
        velocity_ff: float,
        max_time: float,
        on_control_step: ControlCallback | None = None,
    ):
        self.model, self.data, self.ik, self.ik_settings = model, data, ik, ik_settings
        self.nsub = substeps(model, control_dt)
        self.dt = self.nsub * model.opt.timestep  # [s] actual control period
        self.site = model.site(info.tcp_site).id
        self.act = _Actuators.of(model, info, velocity_ff)
        self.vmax = np.array(info.joint_vel_limits, dtype=float)
        self._vmin = -self.vmax
        self.max_time, self.on_control_step = max_time, on_control_step
        self.t_start = float(data.time)
        self.warn0 = data.warning.number.copy()
        self.log = ServoLog()
        self.q_prev = ik.q_arm  # IK arm configuration of the previous step
        self.hold_posture = False  # True: each step's IK posture target is its present configuration
        # views into `data` read every step (the arrays live as long as `data`)
        self._tcp_pos, self._tcp_mat = data.site_xpos[self.site], data.site_xmat[self.site].reshape(3, 3)
        self._warnings, self._qpos, self._qvel = data.warning.number, data.qpos, data.qvel
        self._warn_bytes = self.warn0.tobytes()
        self._qd = np.empty(len(self.act.arm))  # the arm command, computed in place
        arm = index_slice(self.act.arm)
        self._ctrl_arm = data.ctrl[arm] if arm is not None else None  # the arm's ctrl entries, as a view

    def tcp_pose(self) -> Pose:
        """The physical TCP pose now."""
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, self.data.site_xmat[self.site])
        return Pose(self._tcp_pos.copy(), quat)

    def set_gripper(self, opening: float) -> None:
        """Gripper ctrl for an opening in [0, 1] (clipped): 0 closed, 1 open."""
        lo, hi = self.act.gripper_range
        self.data.ctrl[self.act.gripper] = lo + float(np.clip(opening, 0.0, 1.0)) * (hi - lo)

    def gripper_opening(self) -> float:
        """The gripper's commanded opening in [0, 1] (0 closed, 1 open)."""
        lo, hi = self.act.gripper_range
        return float((self.data.ctrl[self.act.gripper] - lo) / (hi - lo))

    def tcp_errors(self, tcp_pos: np.ndarray, goal_pos: np.ndarray, goal_R: np.ndarray) -> tuple[float, float]:
        """|tcp_pos - goal_pos| [m] and the angle between the physical TCP and goal_R [rad]."""
        Rp = self._tcp_mat
        e_ori = float(np.arccos(_clip((np.trace(Rp.T @ goal_R) - 1) * 0.5, -1.0, 1.0)))
        return float(np.linalg.norm(tcp_pos - goal_pos)), e_ori

    def _solve(self, i: int, target: Pose) -> IKResult:
        s, log = self.ik_settings, self.log
        t0 = time.perf_counter()
        res = self.ik.solve(target.pos, target.quat, self.dt, max_iters=s.max_iters, pos_tol=s.pos_tol, ori_tol=s.ori_tol)
        log.time_ik += time.perf_counter() - t0
        log.n_solves += res.n_solves
        if res.error is not None:
            raise Stop(Failure.IK_FAILURE, i, f"waypoint {i}: IK failed: {res.error}")
        log.n_converged += bool(res.converged)
        return res

    def _command(self, q_arm: np.ndarray) -> None:
        """Arm ctrl = IK position + velocity feed-forward, clipped to the ctrl range."""
        qd, a = self._qd, self.act
        np.subtract(q_arm, self.q_prev, out=qd)
        np.divide(qd, self.dt, out=qd)
        _clip(qd, self._vmin, self.vmax, out=qd)
        self.q_prev = q_arm
        np.multiply(a.ff, qd, out=qd)
        np.add(q_arm, qd, out=qd)
        if self._ctrl_arm is not None:  # the arm's ctrl entries are contiguous: written in place
            _clip(qd, a.lo, a.hi, out=self._ctrl_arm)
        else:
            self.data.ctrl[a.arm] = qd.clip(a.lo, a.hi)

    def _check_stable(self, i: int) -> None:
        # quick test first: no warning count changed, and a sum of squares is finite only when every
        # entry is; the exact test below decides whenever the quick one has any doubt
        q, v = self._qpos, self._qvel
        if self._warnings.tobytes() == self._warn_bytes and math.isfinite(q.dot(q) + v.dot(v)):
            return
        new = self._warnings > self.warn0
        if new.any() or not (np.isfinite(self._qpos).all() and np.isfinite(self._qvel).all()):
            names = [mujoco.mjtWarning(k).name for k in np.nonzero(new)[0]]
            raise Stop(Failure.UNSTABLE, i, f"waypoint {i}: simulation unstable {names or 'NaN state'}")

    def step(self, i: int, target: Pose) -> tuple[IKResult, np.ndarray]:
        """One control step towards `target` for waypoint i; returns the IK result and the
        physical TCP position after the physics (before `on_control_step`)."""
        d, log = self.data, self.log
        if d.time - self.t_start > self.max_time - 1e-9:
            raise Stop(Failure.TIMEOUT, i, f"plan exceeded max_time {self.max_time:.1f} s")
        if self.hold_posture:  # the redundancy stays where it is: no pull towards the posture target
            self.ik.set_posture(self.ik.q_arm)
        res = self._solve(i, target)
        self._command(res.q_arm)
        t0 = time.perf_counter()
        mujoco.mj_step(self.model, d, nstep=self.nsub)
        log.time_physics += time.perf_counter() - t0
        log.n_steps += 1
        self._check_stable(i)
        p = self._tcp_pos.copy()
        log.tcp.append(p)
        log.target.append(np.array(target.pos, dtype=float))
        log.times.append(float(d.time))
        if self.on_control_step is not None:
            self.on_control_step(self.model, d, float(d.time))
        return res, p
