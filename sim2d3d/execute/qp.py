"""The TCP IK's quadratic program, assembled for daqp with its constant blocks built once.

`TcpQP.velocity` returns exactly what ``mink.solve_ik(configuration, [frame, posture], dt, "daqp",
limits=[configuration_limit, velocity_limit], constraints=[dof_freezing])`` returns: the same
arrays in the same order go to the same `daqp.solve` call, so the velocity is the same to the bit
(tests/test_execute.py checks this against `mink.solve_ik`). What it does not redo per call:

- the constraint matrix ``[G; A]`` (joint-limit and velocity-limit rows are selections of the
  identity, the DOF-freezing rows too), the lower bounds and the constraint senses;
- the velocity-limit bounds ``dt * v_max`` (rebuilt only when dt changes) and the freezing
  right-hand side (its error is zero by construction);
- the stacking buffers of the least-squares objective ``W^T W`` and the posture task's weighted
  Jacobian (cost * identity without the free-joint columns; rebuilt when the cost changes).

Per call it computes only what depends on the configuration: the frame task's residual (mink's own
`compute_qp_residual`), the posture error and the joint-limit bounds. mink's `check_limits` (a
debug log when the configuration is outside its limits) is not repeated: the arm is clipped into
range on `reset` and the joint-limit rows keep it there. The assembly follows mink 1.3's
`build_ik` and qpsolvers' daqp interface; the bitwise test fails if a new version assembles
differently.
"""

from __future__ import annotations

from ctypes import c_int
from typing import NamedTuple

import daqp
import mink
import mujoco
import numpy as np
from mink.utils import get_freejoint_dims

_NO_LOWER = -1e30  # daqp's "no lower bound" (as qpsolvers passes it)
_EQUALITY = 5  # daqp constraint sense of an equality row


class QPBlocks(NamedTuple):
    """The parts of the IK problem `TcpQP` assembles (mink objects, as `mink.solve_ik` takes)."""

    frame: mink.FrameTask
    posture: mink.PostureTask
    position_limit: mink.ConfigurationLimit
    velocity_limit: mink.VelocityLimit | None
    freezing: mink.DofFreezingTask | None


def index_slice(idx) -> slice | None:
    """`idx` (ascending, consecutive integers) as the slice that selects the same entries as a view,
    else None (then only fancy indexing selects them)."""
    idx = np.asarray(idx)
    if len(idx) == 0 or not np.array_equal(idx, np.arange(idx[0], idx[0] + len(idx))):
        return None
    return slice(int(idx[0]), int(idx[0]) + len(idx))


def has_limited_ball_joint(model: mujoco.MjModel) -> bool:
    """True when `model` has a limited ball joint (its limit rows depend on q: not cached here)."""
    ball = model.jnt_type == mujoco.mjtJoint.mjJNT_BALL
    return bool(np.any(ball & model.jnt_limited.astype(bool)))


class TcpQP:
    """Assembles and solves the IK QP of `blocks` on `configuration.model` with daqp.

    damping: mink's global Levenberg-Marquardt term (`mink.solve_ik`'s default 1e-12)."""

    def __init__(self, configuration: mink.Configuration, blocks: QPBlocks, damping: float = 1e-12):
        model = configuration.model
        if has_limited_ball_joint(model):
            raise ValueError("TcpQP: limited ball joints are not supported (use mink.solve_ik)")
        if blocks.position_limit.projection_matrix is None:
            raise ValueError("TcpQP: the model has no limited joint")
        self.model, self.blocks, self.damping = model, blocks, float(damping)
        nv = model.nv
        P = blocks.position_limit.projection_matrix
        rows = [P, -P]
        if blocks.velocity_limit is not None and blocks.velocity_limit.projection_matrix is not None:
            Pv = blocks.velocity_limit.projection_matrix
            rows += [Pv, -Pv]
        self._n_pos = 2 * P.shape[0]  # joint-limit rows (upper, then lower)
        idx = np.asarray(blocks.position_limit.indices)
        view = index_slice(idx)
        self._limited = idx if view is None else view  # the DOFs with limits (a slice reads without a gather)
        self._n_ineq = sum(r.shape[0] for r in rows)
        if blocks.freezing is not None:
            rows.append(blocks.freezing.compute_jacobian(configuration))
            self._b_eq = -blocks.freezing.gain * blocks.freezing.compute_error(configuration)
        else:
            self._b_eq = np.zeros(0)
        self._A = np.vstack(rows)
        m = self._A.shape[0]
        self._lower = np.full(m, _NO_LOWER)
        self._sense = np.zeros(m, dtype=c_int)
        self._sense[self._n_ineq :] = _EQUALITY
        self._upper = np.empty(m)
        self._upper[self._n_ineq :] = self._b_eq
        self._dt = None  # dt of the velocity-limit bounds now in _upper
        self._dq_max, self._dq_min = np.empty(nv), np.empty(nv)
        self._W = np.empty((6 + nv, nv))  # weighted Jacobians: frame (6 rows), posture (nv rows)
        self._e = np.empty(6 + nv)  # weighted errors, same rows
        self._dq_posture = np.empty(nv)
        free_v = get_freejoint_dims(model)[1]  # DOFs mink's PostureTask leaves out (free joints)
        self._posture_free = np.asarray(free_v, dtype=int) if free_v else None
        self._posture_cost = b""  # posture cost (bytes) of the posture rows now in _W

    def _set_velocity_bounds(self, dt: float) -> None:
        vl = self.blocks.velocity_limit
        if vl is not None and vl.projection_matrix is not None:
            n = len(vl.limit)
            self._upper[self._n_pos : self._n_pos + n] = dt * vl.limit
            self._upper[self._n_pos + n : self._n_ineq] = dt * vl.limit
        self._dt = dt

    def _set_position_bounds(self, q: np.ndarray) -> None:
        lim, n, idx = self.blocks.position_limit, self._n_pos // 2, self._limited
        mujoco.mj_differentiatePos(self.model, self._dq_max, 1.0, q, lim.upper)
        mujoco.mj_differentiatePos(self.model, self._dq_min, 1.0, lim.lower, q)
        np.multiply(lim.gain, self._dq_max[idx], out=self._upper[:n])
        np.multiply(lim.gain, self._dq_min[idx], out=self._upper[n : self._n_pos])

    def _posture_residual(self, q: np.ndarray) -> float:
        """Posture rows of (W, e) as mink's `PostureTask.compute_qp_residual` makes them (its
        weighted Jacobian cost * I is rebuilt only when the cost changes); returns its LM term."""
        pt = self.blocks.posture
        free = self._posture_free
        if pt.cost.tobytes() != self._posture_cost:
            jac = np.eye(self.model.nv)
            if free is not None:
                jac[:, free] = 0.0
            self._W[6:] = pt.cost[:, None] * jac
            self._posture_cost = pt.cost.tobytes()
        mujoco.mj_differentiatePos(self.model, self._dq_posture, 1.0, pt.target_q, q)
        if free is not None:
            self._dq_posture[free] = 0.0
        we = pt.cost * (-pt.gain * self._dq_posture)
        self._e[6:] = we
        return pt.lm_damping * float(we @ we)

    def _objective(self, configuration: mink.Configuration) -> tuple[np.ndarray, np.ndarray]:
        """(H, c) of the least-squares objective, as mink stacks it."""
        W, e = self._W, self._e
        wj, we, mu_frame = self.blocks.frame.compute_qp_residual(configuration)
        W[:6], e[:6] = wj, we
        mu_posture = self._posture_residual(configuration.data.qpos)
        H = W.T @ W
        c = -(e @ W)
        mu_total = 0.0
        mu_total += mu_frame
        mu_total += mu_posture
        H.reshape(-1)[:: self.model.nv + 1] += self.damping + mu_total  # the diagonal (H is a fresh C array)
        return H, c

    def velocity(self, configuration: mink.Configuration, dt: float) -> np.ndarray:
        """Joint velocity (nv,) of one IK step of length dt [s]; raises `mink.NoSolutionFound`."""
        if dt != self._dt:
            self._set_velocity_bounds(dt)
        self._set_position_bounds(configuration.data.qpos)
        H, c = self._objective(configuration)
        x, _, exitflag, _ = daqp.solve(
            H, c, self._A, self._upper, self._lower, self._sense, primal_start=None
        )
        if exitflag <= 0:
            raise mink.NoSolutionFound("daqp")
        return x / dt
