"""Differential IK for the Panda TCP: a thin wrapper over mink (daqp QP backend).

By default the IK runs on a *kinematic copy of the robot alone* (same MJCF, prefix and base pose
as in the scene, checked against the scene's TCP at build time), so its cost does not grow with the
objects in the scene; `robot_only=False` runs it on the scene model itself. Only the 7 arm joints
move: every other DOF (fingers, and on the scene model free objects and other joints) is held
exactly by a `mink.DofFreezingTask` passed as an equality *constraint*.
The IK never writes to the simulation's `MjData`; its arm state is its own (reset from the physical
state with `reset`).

Tasks: `FrameTask` on the TCP site (position cost 1, orientation cost 0.5 per rad, LM damping 1)
+ `PostureTask` towards home (cost 1e-3, resolves the 1-DOF redundancy). Limits:
`ConfigurationLimit` (gain 0.95) and the Franka joint velocity limits (2.175 rad/s joints 1-4,
2.61 rad/s joints 5-7) via `VelocityLimit`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import mink
import mujoco
import numpy as np

from sim2d3d.robot.loader import JOINT_VEL_LIMITS as PANDA_JOINT_VEL_LIMITS  # noqa: F401 (re-exported)
from sim2d3d.robot.loader import RobotInfo


class IKResult(NamedTuple):
    q_arm: np.ndarray  # (7,) IK arm configuration after this call
    pos_err: float  # |p_tcp(q_ik) - p_target| [m]
    ori_err: float  # rotation angle between R_tcp(q_ik) and R_target [rad]
    converged: bool  # pos_err <= pos_tol and ori_err <= ori_tol
    n_solves: int  # QP solves done in this call
    error: str | None  # None, or why the IK failed (exception text / invalid target)


def _same_tcp(scene: mujoco.MjModel, small: mujoco.MjModel, info: RobotInfo, tol: float = 1e-9) -> bool:
    """True when the robot-only copy puts the TCP where the scene does, at a few arm poses."""
    ds, dm = mujoco.MjData(scene), mujoco.MjData(small)
    qs = [scene.jnt_qposadr[scene.joint(n).id] for n in info.arm_joints]
    qm = [small.jnt_qposadr[small.joint(n).id] for n in info.arm_joints]
    rng = np.random.default_rng(0)
    for q in [np.asarray(info.home_arm_qpos, float)] + [rng.uniform(-1, 1, 7) for _ in range(2)]:
        ds.qpos[qs] = q
        dm.qpos[qm] = q
        mujoco.mj_kinematics(scene, ds)
        mujoco.mj_kinematics(small, dm)
        a, b = scene.site(info.tcp_site).id, small.site(info.tcp_site).id
        if np.abs(ds.site_xpos[a] - dm.site_xpos[b]).max() > tol or np.abs(ds.site_xmat[a] - dm.site_xmat[b]).max() > tol:
            return False
    return True


def _rot_angle(R1: np.ndarray, R2: np.ndarray) -> float:
    c = (np.trace(R1.T @ R2) - 1.0) * 0.5
    return float(np.arccos(min(1.0, max(-1.0, c))))


@lru_cache(maxsize=16)
def _robot_model(kind: str, source: str, prefix: str, pos: tuple, quat: tuple) -> mujoco.MjModel:
    from sim2d3d.robot.loader import attach_robot, load_robot

    robot_spec, base = load_robot(kind, source if kind != "ours" else None)
    spec = mujoco.MjSpec()
    attach_robot(spec, robot_spec, base, pos=pos, quat=quat, prefix=prefix)
    return spec.compile()


def robot_only_model(model: mujoco.MjModel, info: RobotInfo) -> mujoco.MjModel | None:
    """The robot alone, at its base pose in `model` (a world child); None when that does not apply."""
    root = model.body(info.root_body)
    if int(root.parentid[0]) != 0 or not info.prefix:
        return None
    path = str(info.source)
    if info.kind == "menagerie":
        from pathlib import Path

        path = str(Path(path).parent)
    try:
        return _robot_model(info.kind, path, info.prefix, tuple(map(float, root.pos)), tuple(map(float, root.quat)))
    except Exception:  # noqa: BLE001 - fall back to the scene model
        return None


class TcpIK:
    """mink IK of the TCP site moving only the arm joints of `info` in `model`."""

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
        velocity_limits: tuple[float, ...] | None = PANDA_JOINT_VEL_LIMITS,
        robot_only: bool = True,
    ):
        scene = model
        if robot_only:
            small = robot_only_model(scene, info)
            if small is not None and _same_tcp(scene, small, info):
                model = small
        self.model = model
        self.on_scene_model = model is scene
        self.info = info
        robot_joints = (*info.arm_joints, *info.finger_joints)
        self._from_scene = (
            np.array([model.jnt_qposadr[model.joint(n).id] for n in robot_joints]),
            np.array([scene.jnt_qposadr[scene.joint(n).id] for n in robot_joints]),
        )
        self.scene_arm_qadr = self._from_scene[1][: len(info.arm_joints)]  # arm qpos in the scene
        self.solver = solver
        self.site_id = model.site(info.tcp_site).id
        jids = [model.joint(n).id for n in info.arm_joints]
        self.arm_qadr = np.array([model.jnt_qposadr[j] for j in jids])  # in the IK model
        self.arm_vadr = np.array([model.jnt_dofadr[j] for j in jids])
        self.arm_lo = model.jnt_range[jids, 0] + 1e-6
        self.arm_hi = model.jnt_range[jids, 1] - 1e-6
        arm_dofs = set(int(v) for v in self.arm_vadr)
        frozen = [i for i in range(model.nv) if i not in arm_dofs]

        self.configuration = mink.Configuration(model)
        self.frame_task = mink.FrameTask(
            info.tcp_site,
            "site",
            position_cost=position_cost,
            orientation_cost=orientation_cost,
            lm_damping=lm_damping,
        )
        self.posture_task = mink.PostureTask(model, cost=posture_cost)
        self.tasks = [self.frame_task, self.posture_task]
        self.limits: list = [mink.ConfigurationLimit(model, gain=limit_gain)]
        if velocity_limits is not None:
            self.limits.append(
                mink.VelocityLimit(
                    model, {n: float(v) for n, v in zip(info.arm_joints, velocity_limits)}
                )
            )
        self.constraints = [mink.DofFreezingTask(model, dof_indices=frozen)] if frozen else []
        # Limited non-arm joints are clipped into range in the IK copy, so that a frozen DOF
        # outside its range cannot make the QP infeasible.
        lim = [
            j
            for j in range(model.njnt)
            if model.jnt_limited[j]
            and model.jnt_type[j] in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
            and j not in jids
        ]
        self._other_qadr = np.array([model.jnt_qposadr[j] for j in lim], dtype=int)
        self._other_lo = model.jnt_range[lim, 0] if lim else np.zeros(0)
        self._other_hi = model.jnt_range[lim, 1] if lim else np.zeros(0)
        self._q = model.qpos0.copy()
        self.n_solves = 0
        self._set_posture(np.asarray(info.home_arm_qpos, dtype=float))

    # -- state --------------------------------------------------------------------------------
    def _set_posture(self, q_arm: np.ndarray) -> None:
        q = self._q.copy()
        q[self.arm_qadr] = q_arm
        self.posture_task.set_target(q)

    def reset(self, data: mujoco.MjData, posture_arm_q: np.ndarray | None = None) -> None:
        """Take the arm (and frozen DOFs) from the physical state; posture target = home by default."""
        if self.on_scene_model:
            q = data.qpos.copy()
        else:
            q = self.model.qpos0.copy()
            q[self._from_scene[0]] = data.qpos[self._from_scene[1]]
        if len(self._other_qadr):
            q[self._other_qadr] = np.clip(q[self._other_qadr], self._other_lo, self._other_hi)
        q[self.arm_qadr] = np.clip(q[self.arm_qadr], self.arm_lo, self.arm_hi)
        self._q = q
        self.configuration.update(q)
        self._set_posture(
            np.asarray(self.info.home_arm_qpos if posture_arm_q is None else posture_arm_q, float)
        )

    @property
    def q_arm(self) -> np.ndarray:
        return self.configuration.data.qpos[self.arm_qadr].copy()

    @property
    def q(self) -> np.ndarray:
        """Full IK configuration (nq,) (non-arm entries frozen at their `reset` values)."""
        return self.configuration.q

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (3,) and rotation matrix (3, 3) of the IK configuration."""
        d = self.configuration.data
        return d.site_xpos[self.site_id].copy(), d.site_xmat[self.site_id].reshape(3, 3).copy()

    def errors(self, pos: np.ndarray, R: np.ndarray) -> tuple[float, float]:
        p, Rc = self.tcp_pose()
        return float(np.linalg.norm(p - pos)), _rot_angle(Rc, R)

    # -- solve --------------------------------------------------------------------------------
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
        the TCP pose (pos, quat w x y z); stop early once within (pos_tol, ori_tol). Never raises:
        solver failures come back in `IKResult.error` with the configuration left at its last
        good value."""
        pos = np.asarray(pos, dtype=float)
        quat = np.asarray(quat, dtype=float)
        if pos.shape != (3,) or quat.shape != (4,) or not (
            np.all(np.isfinite(pos)) and np.all(np.isfinite(quat)) and np.linalg.norm(quat) > 1e-9
        ):
            pe, oe = np.inf, np.inf
            return IKResult(self.q_arm, pe, oe, False, 0, f"invalid target pos={pos} quat={quat}")
        quat = quat / np.linalg.norm(quat)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, quat)
        R = R.reshape(3, 3)
        self.frame_task.set_target(mink.SE3.from_rotation_and_translation(mink.SO3(quat), pos))
        cfg = self.configuration
        h = dt / max(1, max_iters)
        n = 0
        err: str | None = None
        pe, oe = self.errors(pos, R)
        while n < max_iters and (pe > pos_tol or oe > ori_tol):
            q_prev = cfg.data.qpos.copy()
            try:
                v = mink.solve_ik(
                    cfg,
                    self.tasks,
                    h,
                    self.solver,
                    limits=self.limits,
                    constraints=self.constraints,
                )
                if not np.all(np.isfinite(v)):
                    raise FloatingPointError("IK velocity is not finite")
                cfg.integrate_inplace(v, h)
            except Exception as exc:  # mink.NoSolutionFound, solver / numerical errors
                cfg.update(q_prev)
                err = f"{type(exc).__name__}: {exc}"
                n += 1
                break
            n += 1
            pe, oe = self.errors(pos, R)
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
