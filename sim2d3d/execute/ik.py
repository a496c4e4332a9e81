"""Differential IK for the Panda TCP: a thin wrapper over mink (daqp QP backend).

By default the IK runs on a *kinematic copy of the robot alone* (same MJCF, prefix and base pose
as in the scene, checked against the scene's TCP at build time), so its cost does not grow with the
objects in the scene; `robot_only=False` runs it on the scene model itself. When the copy does not
apply (robot base not a world child, no attach prefix, the copy does not build or puts the TCP
elsewhere) the IK runs on the scene model and `TcpIK.fallback` says why (never silently).
Only the 7 arm joints move: every other DOF (fingers, and on the scene model free objects and
other joints) is held exactly by a `mink.DofFreezingTask` passed as an equality *constraint*.
The IK never writes to the simulation's `MjData`; its arm state is its own (reset from the physical
state with `reset`).

Tasks: `FrameTask` on the TCP site (position cost 1, orientation cost 0.5 per rad, LM damping 1)
+ `PostureTask` towards home (cost 1e-3, resolves the 1-DOF redundancy). Limits:
`ConfigurationLimit` (gain 0.95) and the robot's joint velocity limits (`RobotInfo.joint_vel_limits`;
Franka: 2.175 rad/s joints 1-4, 2.61 rad/s joints 5-7) via `VelocityLimit`. With daqp the QP is
assembled by `qp.TcpQP` (the same problem as `mink.solve_ik`, constant blocks built once).
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple, Sequence

import mink
import mujoco
import numpy as np

from sim2d3d.execute.qp import QPBlocks, TcpQP, has_limited_ball_joint
from sim2d3d.robot.loader import JOINT_VEL_LIMITS as PANDA_JOINT_VEL_LIMITS  # noqa: F401 (re-exported)
from sim2d3d.robot.loader import RobotInfo, require_names

ROBOT_LIMITS = "robot"
"""`TcpIK(velocity_limits=ROBOT_LIMITS)`: the robot's own `RobotInfo.joint_vel_limits`."""


class IKResult(NamedTuple):
    q_arm: np.ndarray  # (7,) IK arm configuration after this call
    pos_err: float  # |p_tcp(q_ik) - p_target| [m]
    ori_err: float  # rotation angle between R_tcp(q_ik) and R_target [rad]
    converged: bool  # pos_err <= pos_tol and ori_err <= ori_tol
    n_solves: int  # QP solves done in this call
    error: str | None  # None, or why the IK failed (solver failure / invalid target)


class IKModel(NamedTuple):
    """The model the IK runs on, and why it is the scene model when the robot-only copy was asked."""

    model: mujoco.MjModel
    fallback: str | None  # None: as asked; else the reason the robot-only copy was not used


def _same_tcp(scene: mujoco.MjModel, small: mujoco.MjModel, info: RobotInfo, tol: float = 1e-9) -> bool:
    """True when the robot-only copy puts the TCP where the scene does, at a few arm poses."""
    ds, dm = mujoco.MjData(scene), mujoco.MjData(small)
    qs = [scene.jnt_qposadr[scene.joint(n).id] for n in info.arm_joints]
    qm = [small.jnt_qposadr[small.joint(n).id] for n in info.arm_joints]
    rng = np.random.default_rng(0)
    a, b = scene.site(info.tcp_site).id, small.site(info.tcp_site).id
    for q in [np.asarray(info.home_arm_qpos, float)] + [rng.uniform(-1, 1, 7) for _ in range(2)]:
        ds.qpos[qs] = q
        dm.qpos[qm] = q
        mujoco.mj_kinematics(scene, ds)
        mujoco.mj_kinematics(small, dm)
        if np.abs(ds.site_xpos[a] - dm.site_xpos[b]).max() > tol or np.abs(ds.site_xmat[a] - dm.site_xmat[b]).max() > tol:
            return False
    return True


def _finite(x: np.ndarray) -> bool:
    """`np.isfinite(x).all()` for a float vector: a finite sum of squares settles it at once (only a
    non-finite entry, or one beyond ~1e154, makes it non-finite; the exact test decides those)."""
    return math.isfinite(x.dot(x)) or bool(np.isfinite(x).all())


def _rot_angle(R1: np.ndarray, R2: np.ndarray) -> float:
    c = ((R1.T @ R2).trace() - 1.0) * 0.5
    return float(np.arccos(min(1.0, max(-1.0, c))))


@lru_cache(maxsize=16)
def _robot_model(kind: str, source: str, prefix: str, pos: tuple, quat: tuple) -> mujoco.MjModel:
    from sim2d3d.robot.loader import attach_robot, load_robot

    robot_spec, base = load_robot(kind, source if kind != "ours" else None)
    spec = mujoco.MjSpec()
    attach_robot(spec, robot_spec, base, pos=pos, quat=quat, prefix=prefix)
    return spec.compile()


def ik_model(model: mujoco.MjModel, info: RobotInfo, robot_only: bool = True) -> IKModel:
    """The robot alone at its base pose in `model` (a world child), or `model` with the reason.

    Only "could not build" errors of the copy (ValueError: MuJoCo compile / robot file problems,
    OSError: file not found) become a fallback; anything else is a bug and raises."""
    if not robot_only:
        return IKModel(model, None)
    root = model.body(info.root_body)
    if int(root.parentid[0]) != 0:
        return IKModel(model, "robot base is not a child of the world body")
    if not info.prefix:
        return IKModel(model, "robot has no attach prefix")
    path = str(Path(info.source).parent) if info.kind == "menagerie" else str(info.source)
    try:
        small = _robot_model(info.kind, path, info.prefix, tuple(map(float, root.pos)), tuple(map(float, root.quat)))
    except (ValueError, OSError) as exc:
        return IKModel(model, f"robot-only model did not build: {type(exc).__name__}: {exc}")
    if not _same_tcp(model, small, info):
        return IKModel(model, "robot-only model puts the TCP elsewhere than the scene")
    return IKModel(small, None)


class _ClipRange(NamedTuple):
    """qpos addresses and [lo, hi] of the limited hinge/slide joints outside the arm."""

    qadr: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def _other_limited(model: mujoco.MjModel, arm_jids: Sequence[int]) -> _ClipRange:
    # int(): a numpy integer is never `in` a tuple of mjtJoint values, so nothing was clipped (a second
    # execute call, rounds > 1, started with closed fingers a hair below 0: an infeasible QP)
    hinge_slide = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    lim = [
        j for j in range(model.njnt)
        if model.jnt_limited[j] and int(model.jnt_type[j]) in hinge_slide and j not in arm_jids
    ]
    qadr = np.array([model.jnt_qposadr[j] for j in lim], dtype=int)
    if not lim:
        return _ClipRange(qadr, np.zeros(0), np.zeros(0))
    return _ClipRange(qadr, model.jnt_range[lim, 0], model.jnt_range[lim, 1])


class TcpIK:
    """mink IK of the TCP site moving only the arm joints of `info` in `model`.

    `fallback` is None when the IK runs on the model asked for (the robot-only copy by default),
    else why it runs on the scene model instead (see `ik_model`). Raises ValueError when a name of
    `info` is not in `model`."""

    def __init__(
        self,
        model: mujoco.MjModel,
        info: RobotInfo,
        *,
        position_cost: float = 1.0,
        orientation_cost: float = 0.5,
        posture_cost: float = 1e-3,
        lm_damping: float = 1.0,
        solver: str = "daqp",
        limit_gain: float = 0.95,
        velocity_limits: Sequence[float] | str | None = ROBOT_LIMITS,
        robot_only: bool = True,
    ):
        require_names(model, info)
        if isinstance(velocity_limits, str) and velocity_limits != ROBOT_LIMITS:
            raise ValueError(f"velocity_limits must be a sequence, None or {ROBOT_LIMITS!r}, got {velocity_limits!r}")
        vmax = info.joint_vel_limits if velocity_limits == ROBOT_LIMITS else velocity_limits
        scene = model
        model, self.fallback = ik_model(scene, info, robot_only)
        self.model, self.info, self.solver = model, info, solver
        self.on_scene_model = model is scene
        robot_joints = (*info.arm_joints, *info.finger_joints)
        self._from_scene = (
            np.array([model.jnt_qposadr[model.joint(n).id] for n in robot_joints]),
            np.array([scene.jnt_qposadr[scene.joint(n).id] for n in robot_joints]),
        )
        self.scene_arm_qadr = self._from_scene[1][: len(info.arm_joints)]  # arm qpos in the scene
        self.site_id = model.site(info.tcp_site).id
        jids = [model.joint(n).id for n in info.arm_joints]
        self.arm_qadr = np.array([model.jnt_qposadr[j] for j in jids])  # in the IK model
        self.arm_vadr = np.array([model.jnt_dofadr[j] for j in jids])
        self.arm_lo = model.jnt_range[jids, 0] + 1e-6
        self.arm_hi = model.jnt_range[jids, 1] - 1e-6
        # Limited non-arm joints are clipped into range in the IK copy, so that a frozen DOF
        # outside its range cannot make the QP infeasible.
        self._other = _other_limited(model, jids)
        self.configuration = mink.Configuration(model)
        d = self.configuration.data  # views of the IK TCP, read every iteration (the data lives as long as the IK)
        self._tcp_pos, self._tcp_mat = d.site_xpos[self.site_id], d.site_xmat[self.site_id].reshape(3, 3)
        self.frame_task = mink.FrameTask(
            info.tcp_site, "site", position_cost=position_cost, orientation_cost=orientation_cost,
            lm_damping=lm_damping,
        )
        self.posture_task = mink.PostureTask(model, cost=posture_cost)
        self.tasks = [self.frame_task, self.posture_task]
        self.limits, self.constraints = self._limits(limit_gain, vmax)
        self._qp = self._make_qp()
        self._q = model.qpos0.copy()
        self._R9 = np.zeros(9)  # solve's buffers: the target rotation, pose and the last good configuration
        self._R = self._R9.reshape(3, 3)
        self._target = mink.SE3(wxyz_xyz=np.zeros(7))
        self._q_prev = np.empty(model.nq)
        self.n_solves = 0
        self._set_posture(np.asarray(info.home_arm_qpos, dtype=float))

    def _limits(self, gain: float, vmax: Sequence[float] | None) -> tuple[list, list]:
        """mink limits (joint range, optional velocity) and the freezing constraint of non-arm DOFs."""
        m, arm = self.model, self.info.arm_joints
        limits: list = [mink.ConfigurationLimit(m, gain=gain)]
        if vmax is not None:
            if len(vmax) != len(arm):
                raise ValueError(f"velocity_limits has {len(vmax)} entries for {len(arm)} arm joints")
            limits.append(mink.VelocityLimit(m, {n: float(v) for n, v in zip(arm, vmax)}))
        arm_dofs = set(int(v) for v in self.arm_vadr)
        frozen = [i for i in range(m.nv) if i not in arm_dofs]
        return limits, ([mink.DofFreezingTask(m, dof_indices=frozen)] if frozen else [])

    def _make_qp(self) -> TcpQP | None:
        """daqp's cached assembly of this problem; None: the generic `mink.solve_ik` is used (other
        solvers, limited ball joints, a mink without the stacked-residual objective of mink 1.x)."""
        stacked = hasattr(self.frame_task, "compute_qp_residual")
        if self.solver != "daqp" or has_limited_ball_joint(self.model) or not stacked:
            return None
        vel = self.limits[1] if len(self.limits) > 1 else None
        freeze = self.constraints[0] if self.constraints else None
        blocks = QPBlocks(self.frame_task, self.posture_task, self.limits[0], vel, freeze)
        return TcpQP(self.configuration, blocks)

    # -- state --------------------------------------------------------------------------------
    def _set_posture(self, q_arm: np.ndarray) -> None:
        q = self._q.copy()
        q[self.arm_qadr] = q_arm
        self.posture_task.set_target(q)

    @property
    def posture_arm(self) -> np.ndarray:
        """The posture task's target of the arm joints (7,) (home unless `set_posture` changed it)."""
        return np.asarray(self.posture_task.target_q, float)[self.arm_qadr]

    def set_posture(self, q_arm: np.ndarray) -> None:
        """Make `q_arm` (7,) the posture task's target (the redundancy resolves towards it)."""
        self._set_posture(np.asarray(q_arm, float))

    def reset(self, data: mujoco.MjData, posture_arm_q: np.ndarray | None = None) -> None:
        """Take the arm (and frozen DOFs) from the physical state; posture target = home by default."""
        if self.on_scene_model:
            q = data.qpos.copy()
        else:
            q = self.model.qpos0.copy()
            q[self._from_scene[0]] = data.qpos[self._from_scene[1]]
        o = self._other
        if len(o.qadr):
            q[o.qadr] = np.clip(q[o.qadr], o.lo, o.hi)
        q[self.arm_qadr] = np.clip(q[self.arm_qadr], self.arm_lo, self.arm_hi)
        self._q = q
        self.configuration.update(q)
        self._set_posture(
            np.asarray(self.info.home_arm_qpos if posture_arm_q is None else posture_arm_q, float)
        )

    @property
    def q_arm(self) -> np.ndarray:
        return self.configuration.data.qpos[self.arm_qadr]  # fancy indexing: a copy

    @property
    def q(self) -> np.ndarray:
        """Full IK configuration (nq,) (non-arm entries frozen at their `reset` values)."""
        return self.configuration.q

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (3,) and rotation matrix (3, 3) of the IK configuration."""
        d = self.configuration.data
        return d.site_xpos[self.site_id].copy(), d.site_xmat[self.site_id].reshape(3, 3).copy()

    def errors(self, pos: np.ndarray, R: np.ndarray) -> tuple[float, float]:
        """|p_tcp - pos| [m] and the rotation angle between R_tcp and R [rad] (IK configuration)."""
        return self._pos_err(pos), _rot_angle(self._tcp_mat, R)

    def _pos_err(self, pos: np.ndarray) -> float:
        dp = self._tcp_pos - pos
        return math.sqrt(dp.dot(dp))

    # -- solve --------------------------------------------------------------------------------
    def _step(self, h: float) -> None:
        """One QP solve of length h [s] and its integration; raises on solver failure."""
        cfg = self.configuration
        if self._qp is not None:
            v = self._qp.velocity(cfg, h)
        else:
            v = mink.solve_ik(cfg, self.tasks, h, self.solver, limits=self.limits, constraints=self.constraints)
        if not _finite(v):
            raise FloatingPointError("IK velocity is not finite")
        cfg.integrate_inplace(v, h)

    def solve(
        self,
        pos: np.ndarray,
        quat: np.ndarray,
        dt: float,
        *,
        max_iters: int = 3,
        pos_tol: float = 1e-4,
        ori_tol: float = 1e-3,
    ) -> IKResult:
        """Run up to `max_iters` IK iterations (each: one QP with time step dt / max_iters) towards
        the TCP pose (pos, quat w x y z); stop early once within (pos_tol, ori_tol). Solver failures
        (no QP solution, non-finite velocity) and invalid targets come back in `IKResult.error`
        with the configuration left at its last good value; anything else raises."""
        pos = np.asarray(pos, dtype=float)
        quat = np.asarray(quat, dtype=float)
        norm = math.sqrt(quat.dot(quat)) if quat.shape == (4,) else 0.0  # = np.linalg.norm
        if pos.shape != (3,) or not (_finite(pos) and _finite(quat) and norm > 1e-9):
            return IKResult(self.q_arm, np.inf, np.inf, False, 0, f"invalid target pos={pos} quat={quat}")
        quat = quat / norm
        R, target = self._R, self._target  # this call's buffers
        mujoco.mju_quat2Mat(self._R9, quat)
        target.wxyz_xyz[:4], target.wxyz_xyz[4:] = quat, pos
        self.frame_task.set_target(target)  # (copied by the task)
        h = dt / max(1, max_iters)
        n = 0
        err: str | None = None
        # iterate while n < max_iters and (pe > pos_tol or oe > ori_tol); the rotation error oe is only
        # worked out when that test or the result needs it (it is exactly what `errors` gives there)
        pe, oe = self._pos_err(pos), None
        qpos, q_prev = self.configuration.data.qpos, self._q_prev
        while n < max_iters:
            if pe <= pos_tol:
                oe = _rot_angle(self._tcp_mat, R)
                if oe <= ori_tol:
                    break
            np.copyto(q_prev, qpos)
            n += 1
            try:
                self._step(h)
            except (mink.NoSolutionFound, FloatingPointError) as exc:
                self.configuration.update(q_prev)  # the last good configuration, its kinematics recomputed
                err = f"{type(exc).__name__}: {exc}"
                break
            pe, oe = self._pos_err(pos), None
        if oe is None:
            oe = _rot_angle(self._tcp_mat, R)
        self.n_solves += n
        return IKResult(self.q_arm, pe, oe, err is None and pe <= pos_tol and oe <= ori_tol, n, err)

    def solve_converged(
        self, pos: np.ndarray, quat: np.ndarray, dt: float = 0.02, max_steps: int = 100, **kw
    ) -> IKResult:
        """Repeat `solve` until converged, failed or `max_steps` calls (for static targets)."""
        res = None
        total = 0
        for _ in range(max_steps):
            res = self.solve(pos, quat, dt, **kw)
            total += res.n_solves
            if res.converged or res.error is not None:
                break
        assert res is not None
        return res._replace(n_solves=total)
