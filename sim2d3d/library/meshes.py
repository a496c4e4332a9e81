"""Triangle meshes generated in code, with texture coordinates: revolve, extrude, loft, rounded box.

Every generator returns a `Mesh` in metres whose closed surfaces are watertight (vertices that carry
different texture coordinates, at a seam or a sharp edge, share their position exactly) and wound so
that face normals point outwards. They use only numpy and are deterministic bit for bit: the same
arguments give the same bytes. `add_mesh` puts one into an `mujoco.MjSpec`.
"""

from __future__ import annotations

import hashlib
from typing import NamedTuple

import numpy as np

MAX_SEGMENTS = 512
"""Upper bound on every segment / side count (keeps a mesh's size bounded)."""
MAX_VERTICES = 250_000
"""Largest mesh a generator makes (vertices): a bad argument fails fast instead of eating memory."""
MAX_COORD = 100.0
"""Largest coordinate or radius [m] a generator takes."""


class Mesh(NamedTuple):
    """Vertices (N, 3) float64 [m], faces (M, 3) int32 (counter-clockwise seen from outside), uv (N, 2)."""

    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray


def _make(vertices, faces, uv) -> Mesh:
    v = np.ascontiguousarray(vertices, dtype=np.float64).reshape(-1, 3)
    f = np.ascontiguousarray(faces, dtype=np.int32).reshape(-1, 3)
    t = np.ascontiguousarray(uv, dtype=np.float64).reshape(-1, 2)
    return Mesh(v, f, t)


def _count(name: str, n, lo: int) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not lo <= n <= MAX_SEGMENTS:
        raise ValueError(f"{name} must be an integer in [{lo}, {MAX_SEGMENTS}], got {n!r}")
    return int(n)


def _points(name: str, pts, dim: int, min_len: int) -> np.ndarray:
    try:
        a = np.asarray(pts, dtype=np.float64)
    except (TypeError, ValueError):
        a = np.zeros((0,))
    if a.ndim != 2 or a.shape[1] != dim or not min_len <= len(a) <= 4096 or not np.isfinite(a).all():
        raise ValueError(f"{name} must be {min_len}..4096 finite points of {dim} numbers, got shape {a.shape}")
    if np.abs(a).max() > MAX_COORD:
        raise ValueError(f"{name}: coordinates must be within +-{MAX_COORD:g} m")
    return a


def _check_size(n_vertices: int) -> None:
    if n_vertices > MAX_VERTICES:
        raise ValueError(f"the mesh would have {n_vertices} vertices, more than {MAX_VERTICES}: fewer points or segments")


def _grid_faces(rows: int, cols: int, start: int = 0) -> np.ndarray:
    """Two triangles per cell of a rows x cols vertex grid (row-major, from index `start`)."""
    i, j = np.meshgrid(np.arange(rows - 1), np.arange(cols - 1), indexing="ij")
    a = start + i * cols + j
    b, c, d = a + cols, a + cols + 1, a + 1
    return np.stack([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], -2).reshape(-1, 3)


def signed_volume(mesh: Mesh) -> float:
    """Volume enclosed [m^3], positive when the faces are wound outwards (closed meshes)."""
    p = mesh.vertices[mesh.faces]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def _outward(mesh: Mesh) -> Mesh:
    return mesh if signed_volume(mesh) >= 0 else mesh._replace(faces=np.ascontiguousarray(mesh.faces[:, ::-1]))


def merge(*meshes: Mesh) -> Mesh:
    """One mesh holding all of `meshes` (faces re-indexed)."""
    if not meshes:
        raise ValueError("merge needs at least one mesh")
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    return _make(np.concatenate([m.vertices for m in meshes]),
                 np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]),
                 np.concatenate([m.uv for m in meshes]))


def rotation(euler_deg) -> np.ndarray:
    """The 3x3 rotation of extrinsic x, y, z Euler angles [deg] (x first)."""
    ax, ay, az = np.radians(np.asarray(euler_deg, dtype=np.float64))
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def transform(mesh: Mesh, pos=(0.0, 0.0, 0.0), euler_deg=(0.0, 0.0, 0.0), scale=(1.0, 1.0, 1.0)) -> Mesh:
    """The mesh scaled, then rotated (`rotation(euler_deg)`), then moved by `pos` [m]."""
    s = np.asarray(scale, dtype=np.float64)
    v = (mesh.vertices * s) @ rotation(euler_deg).T + np.asarray(pos, dtype=np.float64)
    m = _make(v, mesh.faces, mesh.uv)
    return m if np.prod(s) > 0 else m._replace(faces=np.ascontiguousarray(m.faces[:, ::-1]))


def digest(mesh: Mesh) -> str:
    """sha256 of the mesh's bytes (vertices, faces, uv): equal digests, equal meshes bit for bit."""
    h = hashlib.sha256()
    for a in mesh:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def revolve(profile_rz, segments: int = 48) -> Mesh:
    """A solid of revolution about z: `profile_rz` is a polyline of (r, z) [m], r >= 0.

    A profile that starts and ends on the axis (r = 0) gives a closed, watertight solid (a bowl: the
    outside from the foot's centre up to the rim, then the inside back down to the axis); so does a
    loop off the axis (last point = first: a ring). Only the end points may lie on the axis. u runs around the axis, v along the profile's length."""
    p = _points("profile_rz", profile_rz, 2, 2)
    n = _count("segments", segments, 3)
    p[[0, -1], 0] = np.where(np.abs(p[[0, -1], 0]) < 1e-9, 0.0, p[[0, -1], 0])  # sin(pi) is not 0
    if (p[:, 0] < 0).any() or (p[1:-1, 0] == 0).any():
        raise ValueError("profile_rz: r must be >= 0, and only the first and last points may lie on the axis")
    if (np.hypot(*np.diff(p, axis=0).T) == 0).any():
        raise ValueError("profile_rz: consecutive points must differ")
    closed = (p[0, 0] == 0 and p[-1, 0] == 0) or (len(p) > 3 and np.array_equal(p[0], p[-1]))
    if closed and np.dot(p[:-1, 0], p[1:, 1]) - np.dot(p[1:, 0], p[:-1, 1]) < 0:
        p = p[::-1]  # clockwise in (r, z): turn it round so that normals point out
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
    v_of = s / s[-1]
    ang = 2 * np.pi * np.arange(n) / n
    cos, sin = np.append(np.cos(ang), 1.0), np.append(np.sin(ang), 0.0)  # seam column repeats column 0
    k = len(p)
    _check_size(k * (n + 1))
    verts = np.stack([p[:, :1] * cos, p[:, :1] * sin, np.repeat(p[:, 1:], n + 1, 1)], -1).reshape(-1, 3)
    uv = np.stack(np.broadcast_arrays(np.arange(n + 1)[None, :] / n, v_of[:, None]), -1).reshape(-1, 2)
    faces = _grid_faces(k, n + 1)[:, [0, 2, 1]]
    cell_row = np.repeat(np.arange(k - 1), 2 * n)
    keep = np.ones(len(faces), bool)
    if p[0, 0] == 0:  # first row is a pole: keep one triangle per cell, no degenerate slivers
        keep &= ~((cell_row == 0) & (np.arange(len(faces)) % 2 == 1))
    if p[-1, 0] == 0:
        keep &= ~((cell_row == k - 2) & (np.arange(len(faces)) % 2 == 0))
    m = _make(verts, faces[keep], uv)
    return _outward(m) if closed else m


def _cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _triangulate(poly: np.ndarray) -> np.ndarray:
    """Ear-clipping triangulation of a simple counter-clockwise polygon: (K - 2, 3) indices."""
    idx = list(range(len(poly)))
    tris = []
    while len(idx) > 3:
        for t in range(len(idx)):
            a, b, c = idx[t - 1], idx[t], idx[(t + 1) % len(idx)]
            pa, pb, pc = poly[a], poly[b], poly[c]
            if _cross2(pb - pa, pc - pb) <= 1e-15:
                continue  # reflex or flat corner
            others = [poly[i] for i in idx if i not in (a, b, c)]
            if any(_cross2(pb - pa, q - pa) >= 0 and _cross2(pc - pb, q - pb) >= 0 and _cross2(pa - pc, q - pc) >= 0
                   for q in others):
                continue
            tris.append((a, b, c))
            idx.pop(t)
            break
        else:
            raise ValueError("polygon_xy must be a simple polygon (no self-intersections)")
    tris.append(tuple(idx))
    return np.array(tris, dtype=np.int32)


def _simple(poly: np.ndarray) -> bool:
    """No two edges of the closed polygon cross or touch, except neighbours at their shared corner."""
    a, b = poly, np.roll(poly, -1, 0)
    k = len(poly)
    i, j = np.triu_indices(k, 2)
    keep = ~((i == 0) & (j == k - 1))
    i, j = i[keep], j[keep]

    def orient(p, q, r):
        return np.sign((q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0]))

    o1, o2 = orient(a[i], b[i], a[j]), orient(a[i], b[i], b[j])
    o3, o4 = orient(a[j], b[j], a[i]), orient(a[j], b[j], b[i])
    cross = (o1 != o2) & (o3 != o4)
    return not cross.any()


def _inset(poly: np.ndarray, d: float) -> np.ndarray:
    """The counter-clockwise polygon with every edge moved inwards by d [m] (mitred corners)."""
    e = np.roll(poly, -1, 0) - poly
    nrm = np.stack([-e[:, 1], e[:, 0]], -1) / np.linalg.norm(e, axis=1, keepdims=True)  # inward (left)
    n_prev = np.roll(nrm, 1, 0)
    return poly + d * (nrm + n_prev) / (1.0 + np.einsum("ij,ij->i", nrm, n_prev))[:, None]


def extrude(polygon_xy, height: float, bevel: float = 0.0, bevel_segments: int = 3) -> Mesh:
    """A prism: the simple polygon `polygon_xy` [m] from z = 0 to `height`, its top and bottom edges
    rounded with radius `bevel` in `bevel_segments` steps (0: sharp). Vertical corners stay sharp."""
    poly = _points("polygon_xy", polygon_xy, 2, 3)
    if len(poly) > MAX_SEGMENTS:
        raise ValueError(f"polygon_xy must have at most {MAX_SEGMENTS} points, got {len(poly)}")
    h, b = float(height), float(bevel)
    if not (np.isfinite(h) and 0 < h <= 10):
        raise ValueError(f"height must be in (0, 10] m, got {height!r}")
    if not (np.isfinite(b) and 0 <= b < h / 2):
        raise ValueError(f"bevel must be in [0, height/2), got {bevel!r}")
    s = _count("bevel_segments", bevel_segments, 1) if b > 0 else 0
    if np.dot(poly[:, 0], np.roll(poly[:, 1], -1)) - np.dot(np.roll(poly[:, 0], -1), poly[:, 1]) < 0:
        poly = poly[::-1]
    if (np.linalg.norm(np.roll(poly, -1, 0) - poly, axis=1) == 0).any():
        raise ValueError("polygon_xy: consecutive points must differ")
    if not _simple(poly):
        raise ValueError("polygon_xy must be a simple polygon (no self-intersections)")
    tris = _triangulate(poly)
    th = np.pi / 2 * np.arange(s + 1) / max(s, 1)
    low = [(b * (1 - np.sin(t)), b * (1 - np.cos(t))) for t in th] if s else [(0.0, 0.0)]
    layers = low + [(d, h - z) for d, z in reversed(low)]
    _check_size(len(poly) * (2 * len(layers) + 2))
    rings = [_inset(poly, d) if d > 0 else poly for d, _ in layers]
    if any(np.einsum("ij,ij->i", np.roll(r, -1, 0) - r, np.roll(poly, -1, 0) - poly).min() <= 0 for r in rings):
        raise ValueError("bevel too large for polygon_xy (an edge would vanish)")
    k = len(poly)
    per = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.roll(poly, -1, 0) - poly, axis=1))])
    verts, uvs, faces = [], [], []
    zs = np.array([z for _, z in layers])
    for e in range(k):  # each side face its own columns: sharp vertical corners
        cols = [e, (e + 1) % k]
        start = sum(len(x) for x in verts)
        verts.append(np.array([[*r[c], z] for r, z in zip(rings, zs) for c in cols]))
        uvs.append(np.array([[per[e + j] / per[-1], z / h] for z in zs for j in (0, 1)]))
        faces.append(_grid_faces(len(rings), 2, start)[:, ::-1])  # outward: right of each CCW edge
    lo, span = poly.min(0), np.ptp(poly, 0).max()
    for ring, z, flip in ((rings[0], 0.0, True), (rings[-1], h, False)):
        start = sum(len(x) for x in verts)
        verts.append(np.column_stack([ring, np.full(k, z)]))
        uvs.append((ring - lo) / span)
        faces.append(start + (tris[:, ::-1] if flip else tris))
    return _outward(_make(np.concatenate(verts), np.concatenate(faces), np.concatenate(uvs)))


def _frames(spine: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Parallel-transport normal and binormal along a polyline (no twist)."""
    t = np.gradient(spine, axis=0)
    length = np.linalg.norm(t, axis=1, keepdims=True)
    if not (length > 1e-12).all():
        raise ValueError("spine must not turn straight back on itself")
    t /= length
    ref = np.eye(3)[int(np.argmin(np.abs(t[0])))]
    n0 = np.cross(np.cross(t[0], ref), t[0])
    n = [n0 / np.linalg.norm(n0)]
    for i in range(1, len(t)):  # carry the normal along: project out the new tangent
        v = n[-1] - np.dot(n[-1], t[i]) * t[i]
        length = np.linalg.norm(v)
        if not length > 1e-6:
            raise ValueError("spine turns too sharply (a right angle or more between neighbouring points)")
        n.append(v / length)
    n = np.array(n)
    return n, np.cross(t, n)


def loft(spine, radii, sides: int = 16, aspect: float = 1.0, turn: float = 0.0) -> Mesh:
    """A closed tube: a cross-section swept along the polyline `spine` (K, 3) [m] with radius `radii[i]`
    at point i (0 at an end closes it to a point, otherwise a flat cap closes it).

    The cross-section has `sides` corners (5 or 6 give a banana's ridges), is `aspect` times wider along
    the spine's first normal than along its binormal and is turned by `turn` turns. u runs round the
    section, v along the spine."""
    sp = _points("spine", spine, 3, 2)
    r = np.asarray(radii, dtype=np.float64)
    n = _count("sides", sides, 3)
    if r.shape != (len(sp),) or not np.isfinite(r).all() or (r < 0).any() or (r[1:-1] == 0).any() or (r > 10).any():
        raise ValueError("radii: one finite radius in [0, 10] m per spine point, 0 only at the ends")
    if (np.linalg.norm(np.diff(sp, axis=0), axis=1) == 0).any():
        raise ValueError("spine: consecutive points must differ")
    a, tr = float(aspect), float(turn)
    if not (np.isfinite(a) and 0.05 <= a <= 20 and np.isfinite(tr)):
        raise ValueError(f"aspect must be in [0.05, 20] and turn finite, got {aspect!r}, {turn!r}")
    nrm, bi = _frames(sp)
    phi = 2 * np.pi * (np.arange(n) / n + tr)
    c, s_ = np.append(np.cos(phi), np.cos(phi[0])), np.append(np.sin(phi), np.sin(phi[0]))
    k = len(sp)
    _check_size(k * (n + 1) + 2 * n)
    verts = (sp[:, None, :] + r[:, None, None] * (a * c[None, :, None] * nrm[:, None, :]
                                                   + s_[None, :, None] * bi[:, None, :])).reshape(-1, 3)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(sp, axis=0), axis=1))])
    uv = np.stack(np.broadcast_arrays(np.arange(n + 1)[None, :] / n, (arc / arc[-1])[:, None]), -1).reshape(-1, 2)
    faces = _grid_faces(k, n + 1)
    cell_row = np.repeat(np.arange(k - 1), 2 * n)
    odd = np.arange(len(faces)) % 2 == 1
    keep = np.ones(len(faces), bool)
    if r[0] == 0:  # a pole: one triangle per cell, no degenerate slivers
        keep &= ~((cell_row == 0) & odd)
    if r[-1] == 0:
        keep &= ~((cell_row == k - 2) & ~odd)
    parts = [_make(verts, faces[keep], uv)]
    # The tube runs row 0's edges j+1 -> j and the last row's j -> j+1; a cap runs them the other way.
    fan = np.stack([np.zeros(n, int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n], -1)
    cap_uv = 0.5 + 0.5 * np.column_stack([np.append(0.0, c[:n]), np.append(0.0, s_[:n])])
    for end, row, f in ((0, 0, fan), (-1, k - 1, fan[:, ::-1])):
        if r[end] > 0:
            parts.append(_make(np.vstack([sp[end], verts[row * (n + 1): row * (n + 1) + n]]), f, cap_uv))
    return _outward(merge(*parts))


def rounded_box(size, radius: float, segments: int = 4) -> Mesh:
    """A box of full extents `size` (x, y, z) [m] centred at the origin, every edge and corner rounded
    with `radius` [m] in `segments` steps per quarter. u, v are planar on each face."""
    half = np.asarray(size, dtype=np.float64) / 2
    if half.shape != (3,) or not np.isfinite(half).all() or (half <= 0).any() or (half > 5).any():
        raise ValueError(f"size must be three extents in (0, 10] m, got {size!r}")
    r = float(radius)
    if not (np.isfinite(r) and 0 <= r <= half.min()):
        raise ValueError(f"radius must be in [0, min(size)/2], got {radius!r}")
    s = _count("segments", segments, 1)
    _check_size(6 * (2 * s + 2) ** 2)
    inner = half - r
    tan = r * np.tan(np.pi / 4 * np.arange(1, s + 1) / s) if r > 0 else np.zeros(0)

    def coords(i: int) -> np.ndarray:
        mid = [-inner[i], inner[i]] if inner[i] > 1e-12 else [0.0]
        c = np.concatenate([-inner[i] - tan[::-1], mid, inner[i] + tan]) if r > 0 else np.zeros(2)
        c[0], c[-1] = -half[i], half[i]  # exact: the faces meeting at an edge compute the same points
        return c

    verts, uvs, faces = [], [], []
    for axis in range(3):
        u_ax, w_ax = [a for a in range(3) if a != axis]
        for sign in (-1.0, 1.0):
            cu, cw = coords(u_ax), coords(w_ax)
            gu, gw = np.meshgrid(cu, cw, indexing="ij")
            p = np.zeros(gu.shape + (3,))
            p[..., u_ax], p[..., w_ax], p[..., axis] = gu, gw, sign * half[axis]
            if r > 0:
                q = np.clip(p, -inner, inner)
                d = p - q
                p = q + r * d / np.linalg.norm(d, axis=-1, keepdims=True)
            start = sum(len(x) for x in verts)
            f = _grid_faces(len(cu), len(cw), start)
            verts.append(p.reshape(-1, 3))
            uvs.append(np.column_stack([(gu.ravel() + half[u_ax]) / (2 * half[u_ax]),
                                        (gw.ravel() + half[w_ax]) / (2 * half[w_ax])]))
            a, b, c = verts[-1][f[0] - start]
            if np.cross(b - a, c - a)[axis] * sign < 0:
                f = f[:, ::-1]
            faces.append(f)
    return _make(np.concatenate(verts), np.concatenate(faces), np.concatenate(uvs))


def add_mesh(spec, name: str, mesh: Mesh) -> str:
    """Add `mesh` (vertices, faces, texture coordinates) to an `mujoco.MjSpec` as mesh `name`, an asset
    MuJoCo processes once per process (sim2d3d.library.mesh_assets)."""
    from sim2d3d.library.mesh_assets import add_mesh_asset

    add_mesh_asset(spec, name, mesh)
    return name
