"""MuJoCo cameras <-> OpenCV-convention poses and intrinsics (numpy only; no mujoco import).

MuJoCo cameras look along their local -z with y up and x right; the OpenCV camera frame looks
along +z with y down. ``T_world_cam`` (OpenCV) is therefore MuJoCo's camera frame with its y and z
axes negated: ``R_world_cam = cam_xmat @ diag(1, -1, -1)``.

``camera`` arguments are a camera name (str), a camera id (int, ``-1`` = MuJoCo's default free
camera), or a :class:`FreeCamera` ``(pos, lookat)`` (a MuJoCo free camera without roll, as used
for videos). Model-camera poses are read from ``data.cam_xpos`` / ``data.cam_xmat``, so
``mj_forward`` (or ``mj_kinematics`` + ``mj_camlight``) must have run for ``data``.
"""

from __future__ import annotations

from typing import Any, NamedTuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from sim2d3d.camera.pinhole import intrinsics
from sim2d3d.rotations import mat_to_quat

__all__ = [
    "FreeCamera",
    "CameraRef",
    "R_MJCAM_CVCAM",
    "T_world_cam_from_mujoco",
    "T_world_cam_look_at",
    "camera_id",
    "camera_pose",
    "camera_fovy",
    "camera_intrinsics",
    "free_camera_params",
    "look_at",
    "look_at_quat",
    "quat_from_mat",
]

F64 = NDArray[np.float64]

# Rotation taking OpenCV camera-frame vectors to MuJoCo camera-frame vectors (and back).
R_MJCAM_CVCAM: F64 = np.diag([1.0, -1.0, -1.0])


class FreeCamera(NamedTuple):
    """A free (unnamed) camera at ``pos`` looking at ``lookat``, world z up, no roll [m]."""

    pos: Any
    lookat: Any


CameraRef = Union[str, int, FreeCamera]


def T_world_cam_from_mujoco(cam_xpos: ArrayLike, cam_xmat: ArrayLike) -> F64:
    """4x4 OpenCV-convention ``T_world_cam`` from MuJoCo's camera position and 3x3 (or 9,) xmat."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(cam_xmat, dtype=np.float64).reshape(3, 3) @ R_MJCAM_CVCAM
    T[:3, 3] = np.asarray(cam_xpos, dtype=np.float64).reshape(3)
    return T


def _unit(v: ArrayLike, what: str) -> F64:
    v = np.asarray(v, dtype=np.float64).reshape(3)
    n = np.linalg.norm(v)
    if not n > 1e-12:
        raise ValueError(f"{what} has zero length")
    return v / n


def _look_at_axes(pos: ArrayLike, target: ArrayLike, up: ArrayLike) -> tuple[F64, F64, F64]:
    """(right, cam_up, forward) unit world vectors of a camera at pos looking at target."""
    forward = _unit(np.asarray(target, float) - np.asarray(pos, float), "target - pos")
    right = np.cross(forward, _unit(up, "up"))
    if np.linalg.norm(right) < 1e-9:
        raise ValueError("look_at: viewing direction is parallel to `up`; pick another up vector")
    right /= np.linalg.norm(right)
    cam_up = np.cross(right, forward)
    return right, cam_up, forward


def look_at(pos: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)) -> F64:
    """MJCF ``xyaxes`` (6,) for a camera at ``pos`` looking at ``target`` with ``up`` roughly up.

    Use as ``<camera pos="..." xyaxes="..."/>`` (frame relative to the camera's parent body, so
    ``pos`` / ``target`` / ``up`` must be given in that frame; for a worldbody camera: world).
    """
    right, cam_up, _ = _look_at_axes(pos, target, up)
    return np.concatenate([right, cam_up])


quat_from_mat = mat_to_quat
"""Unit quaternion (w, x, y, z), w >= 0, of a 3x3 rotation matrix."""


def look_at_quat(pos: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)) -> F64:
    """MJCF camera ``quat`` (w, x, y, z) equivalent to :func:`look_at`'s ``xyaxes``."""
    right, cam_up, forward = _look_at_axes(pos, target, up)
    return quat_from_mat(np.stack([right, cam_up, -forward], axis=1))  # MuJoCo camera axes


def T_world_cam_look_at(pos: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)) -> F64:
    """OpenCV ``T_world_cam`` of a camera at ``pos`` looking at ``target`` (same axes as look_at)."""
    right, cam_up, forward = _look_at_axes(pos, target, up)
    T = np.eye(4)
    T[:3, :3] = np.stack([right, -cam_up, forward], axis=1)
    T[:3, 3] = np.asarray(pos, dtype=np.float64).reshape(3)
    return T


def free_camera_params(pos: ArrayLike, lookat: ArrayLike) -> tuple[F64, float, float, float]:
    """MuJoCo free-camera parameters ``(lookat, distance, azimuth_deg, elevation_deg)``."""
    pos = np.asarray(pos, dtype=np.float64).reshape(3)
    lookat = np.asarray(lookat, dtype=np.float64).reshape(3)
    d = lookat - pos
    distance = float(np.linalg.norm(d))
    if distance < 1e-9:
        raise ValueError("FreeCamera: pos and lookat coincide")
    horiz = float(np.hypot(d[0], d[1]))
    if horiz < 1e-9 * distance:
        raise ValueError("FreeCamera: looking straight up/down is degenerate (no roll reference)")
    azimuth = float(np.degrees(np.arctan2(d[1], d[0])))
    elevation = float(np.degrees(np.arctan2(d[2], horiz)))
    return lookat, distance, azimuth, elevation


def _free_camera_T(lookat: ArrayLike, distance: float, azimuth: float, elevation: float) -> F64:
    """T_world_cam of MuJoCo's free camera (mjv_updateCamera: forward/up from azimuth/elevation)."""
    a, e = np.deg2rad(azimuth), np.deg2rad(elevation)
    forward = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    up = np.array([-np.sin(e) * np.cos(a), -np.sin(e) * np.sin(a), np.cos(e)])
    right = np.cross(forward, up)
    T = np.eye(4)
    T[:3, :3] = np.stack([right, -up, forward], axis=1)
    T[:3, 3] = np.asarray(lookat, dtype=np.float64) - distance * forward
    return T


def camera_id(model: Any, camera: str | int) -> int:
    """Camera id for a name or id (validated); ``-1`` means the default free camera."""
    if isinstance(camera, str):
        try:
            return int(model.camera(camera).id)
        except KeyError:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ValueError(f"no camera named {camera!r}; model has {names}") from None
    cid = int(camera)
    if not -1 <= cid < model.ncam:
        raise ValueError(f"camera id {cid} out of range [-1, {model.ncam})")
    return cid


def camera_pose(model: Any, data: Any, camera: CameraRef) -> F64:
    """4x4 OpenCV ``T_world_cam`` of a model camera (name / id), the default free camera (-1) or a
    :class:`FreeCamera`."""
    if isinstance(camera, FreeCamera):
        return _free_camera_T(*free_camera_params(camera.pos, camera.lookat))
    cid = camera_id(model, camera)
    if cid == -1:
        g = model.vis.global_
        return _free_camera_T(model.stat.center, 1.5 * model.stat.extent, g.azimuth, g.elevation)
    return T_world_cam_from_mujoco(data.cam_xpos[cid], data.cam_xmat[cid])


def camera_fovy(model: Any, camera: CameraRef) -> float:
    """Vertical field of view [deg] MuJoCo renders ``camera`` with (perspective, fovy-defined)."""
    if isinstance(camera, FreeCamera) or camera_id(model, camera) == -1:
        if model.vis.global_.orthographic:
            raise NotImplementedError("orthographic free camera has no pinhole K")
        return float(model.vis.global_.fovy)
    cid = camera_id(model, camera)
    projection = getattr(model, "cam_projection", None)  # mujoco >= 3.3 (0 = perspective)
    if projection is None:
        projection = getattr(model, "cam_orthographic", None)
    if projection is not None and int(np.asarray(projection).reshape(-1)[cid]) != 0:
        raise NotImplementedError("orthographic camera has no pinhole K")
    if float(model.cam_sensorsize[cid][1]) > 0:
        raise NotImplementedError("cameras defined by sensorsize/focal are not supported; use fovy")
    return float(model.cam_fovy[cid])


def camera_intrinsics(model: Any, camera: CameraRef, width: int, height: int) -> F64:
    """3x3 K of ``camera`` rendered at ``width`` x ``height`` (see :func:`intrinsics`)."""
    return intrinsics(camera_fovy(model, camera), width, height)
