"""Pinhole camera maths (numpy only): intrinsics, projection, unprojection, rays.

Conventions (docs/ARCHITECTURE.md):

- ``T_world_cam`` is the 4x4 pose of the camera in the world, OpenCV camera frame (x right, y down,
  z forward): ``p_world = T_world_cam @ p_cam``.
- Pixels are continuous image coordinates ``(u, v)`` = (x right, y down) with the origin at the
  top-left *corner* of the top-left pixel; pixel (row i, col j) covers ``[j, j+1) x [i, i+1)`` and
  has its centre at ``(j + 0.5, i + 0.5)``. With this convention MuJoCo's (OpenGL's) principal point
  is exactly ``(W/2, H/2)``. (OpenCV's ``projectPoints`` with the same ``K`` gives the same numbers;
  dm_control's ``Camera.matrix`` uses pixel centres at integers, i.e. ``u_dm = u - 0.5``.)
- ``depth`` is the z coordinate in the camera frame [m] (what a metric depth image holds), not the
  Euclidean distance to the camera centre.
- Points behind the camera (``depth <= 0``): :func:`project` returns NaN pixels for them and their
  (non-positive) depth unchanged, so ``depth > 0`` is the validity flag. :func:`unproject` returns
  NaN points where the depth is not finite or not positive (e.g. ``+inf`` background of a depth image).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "intrinsics",
    "fovy_from_intrinsics",
    "invert_transform",
    "project",
    "unproject",
    "pixel_rays",
    "intersect_plane_z",
    "pixel_grid",
]

F64 = NDArray[np.float64]


def intrinsics(fovy_deg: float, width: int, height: int) -> F64:
    """3x3 pinhole K for MuJoCo's vertical field of view ``fovy_deg`` at ``width`` x ``height``.

    Square pixels: ``fx = fy = (H/2) / tan(fovy/2)``; principal point ``(W/2, H/2)`` in continuous
    pixel coordinates (pixel centres at ``j + 0.5``), which is where OpenGL puts the optical axis.
    """
    if not 0.0 < fovy_deg < 180.0:
        raise ValueError(f"fovy must be in (0, 180) degrees, got {fovy_deg}")
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    f = 0.5 * height / np.tan(np.deg2rad(fovy_deg) / 2.0)
    return np.array([[f, 0.0, width / 2.0], [0.0, f, height / 2.0], [0.0, 0.0, 1.0]])


def fovy_from_intrinsics(K: ArrayLike, height: int) -> float:
    """Vertical field of view [deg] of ``K`` for an image ``height`` pixels tall."""
    K = np.asarray(K, dtype=np.float64)
    return float(np.rad2deg(2.0 * np.arctan(0.5 * height / K[1, 1])))


def invert_transform(T_a_b: ArrayLike) -> F64:
    """Inverse of a rigid 4x4 transform (``T_b_a`` from ``T_a_b``)."""
    T = np.asarray(T_a_b, dtype=np.float64)
    R, t = T[:3, :3], T[:3, 3]
    out = np.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ t
    return out


def _points(x: ArrayLike, name: str, dim: int) -> F64:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1 and a.shape[0] == dim:
        a = a[None]
    if a.ndim != 2 or a.shape[1] != dim:
        raise ValueError(f"{name} must have shape (N, {dim}), got {np.shape(x)}")
    return a


def project(points_world: ArrayLike, K: ArrayLike, T_world_cam: ArrayLike) -> tuple[F64, F64]:
    """Project world points into the image.

    Returns ``(pixels (N, 2), depth (N,))``: continuous pixel coordinates (u, v) and camera-frame z.
    Points with ``depth <= 0`` (behind the camera or on its plane) get NaN pixels; check ``depth > 0``.
    """
    p_world = _points(points_world, "points_world", 3)
    K = np.asarray(K, dtype=np.float64)
    T_world_cam = np.asarray(T_world_cam, dtype=np.float64)
    R_world_cam, t_world_cam = T_world_cam[:3, :3], T_world_cam[:3, 3]
    p_cam = (p_world - t_world_cam) @ R_world_cam  # = R^T (p - t), row-wise
    depth = p_cam[:, 2].copy()
    valid = depth > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        uvw = p_cam @ K.T
        pixels = uvw[:, :2] / uvw[:, 2:3]
    pixels[~valid] = np.nan
    return pixels, depth


def unproject(pixels: ArrayLike, depth: ArrayLike, K: ArrayLike, T_world_cam: ArrayLike) -> F64:
    """World points at continuous ``pixels (N, 2)`` with camera-frame z ``depth (N,)`` [m].

    Rows whose depth is not finite or not positive come back as NaN.
    """
    uv = _points(pixels, "pixels", 2)
    z = np.asarray(depth, dtype=np.float64).reshape(-1)
    if z.shape[0] != uv.shape[0]:
        raise ValueError(f"pixels ({uv.shape[0]}) and depth ({z.shape[0]}) differ in length")
    K = np.asarray(K, dtype=np.float64)
    T_world_cam = np.asarray(T_world_cam, dtype=np.float64)
    fx, fy, cx, cy, s = K[0, 0], K[1, 1], K[0, 2], K[1, 2], K[0, 1]
    y = (uv[:, 1] - cy) / fy
    x = (uv[:, 0] - cx - s * y) / fx
    valid = np.isfinite(z) & (z > 0)
    zz = np.where(valid, z, np.nan)
    p_cam = np.stack([x * zz, y * zz, zz], axis=1)
    return p_cam @ T_world_cam[:3, :3].T + T_world_cam[:3, 3]


def pixel_rays(pixels: ArrayLike, K: ArrayLike, T_world_cam: ArrayLike) -> tuple[F64, F64]:
    """Viewing rays through ``pixels (N, 2)``: ``(origin_world (3,), directions_world (N, 3))``.

    Directions are unit vectors in the world frame pointing away from the camera (into the scene).
    """
    uv = _points(pixels, "pixels", 2)
    K = np.asarray(K, dtype=np.float64)
    T_world_cam = np.asarray(T_world_cam, dtype=np.float64)
    d_cam = np.concatenate([uv, np.ones((uv.shape[0], 1))], axis=1) @ np.linalg.inv(K).T
    d_world = d_cam @ T_world_cam[:3, :3].T
    d_world /= np.linalg.norm(d_world, axis=1, keepdims=True)
    return T_world_cam[:3, 3].copy(), d_world


def intersect_plane_z(origin: ArrayLike, directions: ArrayLike, z: float) -> F64:
    """Points where rays ``origin + t * directions`` (t > 0) hit the plane ``z = const``, (N, 3).

    Rows are NaN where the ray is parallel to the plane or the plane lies behind the origin.
    """
    o = np.asarray(origin, dtype=np.float64).reshape(-1, 3)
    d = _points(directions, "directions", 3)
    dz = d[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (z - o[:, 2]) / dz
    ok = np.isfinite(t) & (t > 0) & (np.abs(dz) > 1e-12)
    t = np.where(ok, t, np.nan)
    return o + t[:, None] * d


def pixel_grid(width: int, height: int) -> F64:
    """Centres of all pixels, (H*W, 2) continuous (u, v), row-major (matches ``image.reshape(-1)``)."""
    u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    return np.stack([u.ravel(), v.ravel()], axis=1)
