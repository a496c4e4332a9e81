"""Synthetic LiftResults for skill tests: known box points and trace rays from a front-like camera."""

import numpy as np

from sim2d3d.lift.depth import LiftResult
from sim2d3d.robot import load_robot

ROBOT = load_robot("ours")[1]  # the RobotInfo skills plan for

CAMERA = np.array([1.45, 0.45, 1.0])


def synthetic_lift(top_center, top_z, half_xy, trace_world, support_z=0.0, yaw=0.0, step=0.003):
    """A box seeing a flat top face (a yawed rectangle) over the table, and rays through trace_world."""
    c, s = np.cos(yaw), np.sin(yaw)
    u = np.arange(-half_xy[0], half_xy[0] + 1e-9, step)
    v = np.arange(-half_xy[1], half_xy[1] + 1e-9, step)
    gu, gv = np.meshgrid(u, v)
    top = np.column_stack([top_center[0] + c * gu.ravel() - s * gv.ravel(),
                           top_center[1] + s * gu.ravel() + c * gv.ravel(), np.full(gu.size, top_z)])
    table = np.column_stack([top[:, :2] + 0.04, np.full(len(top), support_z)])
    pts = np.asarray(trace_world, float).reshape(-1, 3)
    dirs = pts - CAMERA
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    return LiftResult(np.array([0.0, 0, 10, 10]), np.vstack([top, table]), support_z,
                      np.zeros((len(pts), 2)), pts, CAMERA.copy(), dirs, ())
