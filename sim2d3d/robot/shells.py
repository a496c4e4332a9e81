"""Closed triangle meshes made with numpy: lathe (revolve), swept tube, rounded box; placed and merged.

The robot's link shells are built from these (see `sim2d3d.robot.look`). Every generator returns a
closed, outward-facing `Mesh` (positive signed volume) built from a stack of rings: ring k holds
`segments` vertices, consecutive rings are joined by quads, and an end whose ring shrinks to a point
is closed by a pole. Deterministic: the same arguments give the same arrays, bit for bit.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np


class Mesh(NamedTuple):
    """Triangle mesh: vertices (N, 3) [m], faces (M, 3) int32 (counter-clockwise seen from outside),
    uv (N, 2) texture coordinates (around, along) in [0, 1]."""

    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray


def _ring_stack(rings: np.ndarray, pole_start=None, pole_end=None) -> Mesh:
    """Mesh of rings (K, S, 3) joined in order, each end optionally closed by a pole point (3,)."""
    K, S, _ = rings.shape
    verts = [rings.reshape(-1, 3)]
    j = np.arange(S)
    jn = (j + 1) % S
    faces = []
    for k in range(K - 1):
        a, b, c, d = k * S + j, k * S + jn, (k + 1) * S + jn, (k + 1) * S + j
        faces += [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    n = K * S
    if pole_start is not None:
        verts.append(np.asarray(pole_start, float).reshape(1, 3))
        faces.append(np.stack([np.full(S, n), jn, j], 1))
        n += 1
    if pole_end is not None:
        verts.append(np.asarray(pole_end, float).reshape(1, 3))
        base = (K - 1) * S
        faces.append(np.stack([np.full(S, n), base + j, base + jn], 1))
        n += 1
    uv = np.zeros((n, 2))
    uv[: K * S, 0] = np.tile(j / S, K)
    uv[: K * S, 1] = np.repeat(np.linspace(0.0, 1.0, K), S)
    return Mesh(np.concatenate(verts).astype(np.float64), np.concatenate(faces).astype(np.int32), uv)


def lathe(profile_rz: Sequence[Sequence[float]], segments: int = 40) -> Mesh:
    """Revolves a profile of (r, z) points (bottom to top, r >= 0) about the z axis.

    An end point with r == 0 closes that end with a pole; an open end stays open (give r == 0 ends
    for a closed shell)."""
    p = np.asarray(profile_rz, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2 or np.any(p[:, 0] < 0) or segments < 3:
        raise ValueError("lathe: profile must be (K >= 2, 2) with r >= 0, segments >= 3")
    start = p[0, 0] <= 1e-12
    end = p[-1, 0] <= 1e-12
    body = p[int(start): len(p) - int(end)]
    t = 2 * np.pi * np.arange(segments) / segments
    rings = np.stack([np.stack([r * np.cos(t), r * np.sin(t), np.full(segments, z)], 1) for r, z in body])
    return _ring_stack(rings, (0, 0, p[0, 1]) if start else None, (0, 0, p[-1, 1]) if end else None)


def rounded_profile(radius: float, z0: float, z1: float, fillet0: float = 0.0, fillet1: float = 0.0,
                    arc_points: int = 6) -> np.ndarray:
    """(r, z) profile of a closed drum from z0 to z1 whose two rims are rounded by the fillet radii."""
    pts = [(0.0, z0)]
    for f, zc, sign in ((fillet0, z0, 1.0), (fillet1, z1, -1.0)):
        if f > 0:
            a = np.linspace(0, np.pi / 2, arc_points)
            arc = [(radius - f + f * np.sin(x), zc + sign * (f - f * np.cos(x))) for x in a]
        else:
            arc = [(radius, zc)]
        pts += arc if sign > 0 else arc[::-1]
    return np.asarray(pts + [(0.0, z1)])


def _smooth_path(points: np.ndarray, per_segment: int) -> tuple[np.ndarray, np.ndarray]:
    """Catmull-Rom samples through `points` (K, 3) and the curve parameter (0..K-1) of each sample."""
    P = np.concatenate([2 * points[:1] - points[1:2], points, 2 * points[-1:] - points[-2:-1]])
    out, par = [], []
    for i in range(len(points) - 1):
        p0, p1, p2, p3 = P[i], P[i + 1], P[i + 2], P[i + 3]
        for s in np.linspace(0, 1, per_segment, endpoint=(i == len(points) - 2)):
            out.append(0.5 * (2 * p1 + (p2 - p0) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s * s
                              + (3 * p1 - p0 - 3 * p2 + p3) * s ** 3))
            par.append(i + s)
    return np.asarray(out), np.asarray(par)


def _frames(path: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tangent, normal and binormal (each (K, 3)) along a polyline, the normal parallel-transported."""
    t = np.gradient(path, axis=0)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    ref = np.eye(3)[int(np.argmin(np.abs(t[0])))]
    n = [np.cross(np.cross(t[0], ref), t[0])]
    for k in range(1, len(t)):
        v = n[-1] - t[k] * (n[-1] @ t[k])
        n.append(v)
    n = np.asarray(n)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return t, n, np.cross(t, n)


def tube(points: Sequence[Sequence[float]], radii, segments: int = 32, per_segment: int = 8,
         cap_rings: int = 6, ellipse: Sequence[float] = (1.0, 1.0)) -> Mesh:
    """A smooth tube through `points` (K >= 2, 3) with a radius per point (interpolated), closed by
    round (half-ellipsoid) caps: a capsule that may bend and swell. `ellipse` scales the cross
    section along the transported normal and binormal (1, 1: round)."""
    pts = np.asarray(points, dtype=np.float64)
    r = np.broadcast_to(np.asarray(radii, dtype=np.float64), (len(pts),))
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2 or np.any(r <= 0):
        raise ValueError("tube: points must be (K >= 2, 3), radii > 0")
    path, par = _smooth_path(pts, per_segment)
    rad = np.interp(par, np.arange(len(pts)), r)
    t, n, b = _frames(path)
    th = 2 * np.pi * np.arange(segments) / segments
    ex, ey = ellipse
    circle = np.stack([ex * np.cos(th), ey * np.sin(th)], 1)  # (S, 2)

    def ring(c, rr, k):
        return c + rr * (circle[:, :1] * n[k] + circle[:, 1:] * b[k])

    phis = np.linspace(0, np.pi / 2, cap_rings + 1)[1:-1]
    start = [ring(path[0] - t[0] * rad[0] * np.sin(f), rad[0] * np.cos(f), 0) for f in phis[::-1]]
    end = [ring(path[-1] + t[-1] * rad[-1] * np.sin(f), rad[-1] * np.cos(f), -1) for f in phis]
    rings = np.stack(start + [ring(path[k], rad[k], k) for k in range(len(path))] + end)
    return _ring_stack(rings, path[0] - t[0] * rad[0], path[-1] + t[-1] * rad[-1])


def rounded_box(half_size: Sequence[float], roundness: float = 0.25, segments: int = 28,
                rings: int = 18) -> Mesh:
    """A box of `half_size` (3,) with rounded edges: a superellipsoid with exponent `roundness`
    (1: ellipsoid, towards 0: sharp box)."""
    a = np.asarray(half_size, dtype=np.float64).reshape(3)
    if np.any(a <= 0) or not 0 < roundness <= 1:
        raise ValueError("rounded_box: half sizes > 0 and roundness in (0, 1]")

    def spow(x):
        return np.sign(x) * np.abs(x) ** roundness

    u = 2 * np.pi * np.arange(segments) / segments
    v = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)[1:-1]
    stack = np.stack([np.stack([a[0] * spow(np.cos(vv)) * spow(np.cos(u)), a[1] * spow(np.cos(vv)) * spow(np.sin(u)),
                                np.full(segments, a[2] * spow(np.sin(vv)))], 1) for vv in v])
    return _ring_stack(stack, (0, 0, -a[2]), (0, 0, a[2]))


def frame_z(axis: Sequence[float]) -> np.ndarray:
    """A rotation (3, 3) taking the z axis to `axis` (so a lathe about z lies along `axis`)."""
    z = np.asarray(axis, dtype=np.float64)
    z = z / np.linalg.norm(z)
    ref = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(ref, z)
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], 1)


def placed(mesh: Mesh, pos: Sequence[float] = (0, 0, 0), rot: np.ndarray | None = None) -> Mesh:
    """`mesh` rotated by `rot` (3, 3) then moved to `pos`."""
    v = mesh.vertices if rot is None else mesh.vertices @ np.asarray(rot, float).T
    return mesh._replace(vertices=v + np.asarray(pos, dtype=np.float64))


def merged(meshes: Sequence[Mesh]) -> Mesh:
    """One mesh holding all of `meshes` (faces re-indexed)."""
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    return Mesh(np.concatenate([m.vertices for m in meshes]),
                np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]).astype(np.int32),
                np.concatenate([m.uv for m in meshes]))


def signed_volume(mesh: Mesh) -> float:
    """Volume enclosed by a closed mesh [m^3]; positive when its faces point outwards."""
    v = mesh.vertices[mesh.faces]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)
