"""Meshes handed to MuJoCo as in-memory `.msh` assets named by their content, so a process compiles each once.

MuJoCo's compiler keeps every mesh it loads from a file or asset, processed (normals, inertia, bounding
volume hierarchy), in its process-wide asset cache, keyed by the asset's name and checked against the
asset's content hash; a mesh given as `uservert` / `userface` lists is processed again at every compile.
A scene's meshes recur from build to build (the robot's shells every time, a library object's each time
it is drawn), and processing them was ~60 % of `MjSpec.compile`. `add_mesh_asset` writes the mesh in
MuJoCo's binary MSH layout (the same float32 vertices and texture coordinates, the same int32 faces
the lists become) under a name made of its digest and the attributes MuJoCo processes it with, so a
later compile of any spec holding the same mesh reads the processed copy. The compiled model is
bitwise the one the lists give, but for `mesh_pathadr` and `paths` (the asset's name);
tests/test_mesh_assets.py checks it.
"""

from __future__ import annotations

import hashlib

from typing import Any

import mujoco
import numpy as np

Mesh = Any
"""A mesh with `vertices` (N, 3) [m], `faces` (M, 3) and `uv` (N, 2): sim2d3d.library.meshes.Mesh or the
robot's sim2d3d.robot.shells.Mesh."""

MIN_VERTICES = 4
"""MuJoCo reads an MSH file of fewer vertices as an error; such a mesh stays as lists."""


def msh_bytes(mesh: Mesh, texcoords: bool = True) -> bytes:
    """`mesh` in MuJoCo's MSH layout: int32 counts (vertices, normals = 0, texture coordinates, faces),
    then float32 vertices, float32 texture coordinates (`texcoords`), int32 faces."""
    v = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
    f = np.ascontiguousarray(mesh.faces, dtype=np.int32)
    t = np.ascontiguousarray(mesh.uv, dtype=np.float32) if texcoords else np.zeros((0, 2), np.float32)
    head = np.array([len(v), 0, len(t), len(f)], dtype=np.int32)
    return b"".join((head.tobytes(), v.tobytes(), t.tobytes(), f.tobytes()))


def asset_name(data: bytes, inertia: mujoco.mjtMeshInertia) -> str:
    """The asset's name: the digest of its bytes and of the inertia mode MuJoCo processes it with."""
    h = hashlib.blake2b(data, digest_size=16)
    h.update(str(int(inertia)).encode())
    return f"mesh_{h.hexdigest()}.msh"


def add_mesh_asset(spec: mujoco.MjSpec, name: str, mesh: Mesh, *, texcoords: bool = True,
                   inertia: mujoco.mjtMeshInertia | None = None) -> mujoco.MjsMesh:
    """Adds mesh `name` (`mesh`'s vertices, faces and, with `texcoords`, its texture coordinates) to
    `spec` as an MSH asset named by its content; `inertia`: the mesh's inertia mode (None: MuJoCo's
    default). Returns the spec's mesh."""
    kw = {} if inertia is None else {"inertia": inertia}
    m = spec.add_mesh(name=name, **kw)
    if len(mesh.vertices) < MIN_VERTICES:
        m.uservert = mesh.vertices.ravel().tolist()
        m.userface = mesh.faces.ravel().tolist()
        if texcoords:
            m.usertexcoord = mesh.uv.ravel().tolist()
        return m
    data, file = _asset_of(mesh, texcoords, m.inertia)
    spec.assets[file] = data
    m.file = file
    return m


MAX_KEPT = 2048
"""Read-only meshes whose MSH bytes a process keeps (the library's and the robot's: ~1 MB a scene)."""

_kept: dict[tuple, tuple] = {}


def _asset_of(mesh: Mesh, texcoords: bool, inertia: mujoco.mjtMeshInertia) -> tuple[bytes, str]:
    """(MSH bytes, asset name) of the mesh, made once for a mesh of read-only arrays (the generators'
    cached meshes, the robot's shells: the same objects every build); a writable one is written afresh."""
    arrays = (mesh.vertices, mesh.faces, mesh.uv)
    if any(a.flags.writeable for a in arrays):
        data = msh_bytes(mesh, texcoords)
        return data, asset_name(data, inertia)
    key = (*map(id, arrays), texcoords, int(inertia))
    kept = _kept.get(key)
    if kept is None or any(a is not b for a, b in zip(kept[0], arrays)):
        if len(_kept) >= MAX_KEPT:
            _kept.clear()
        data = msh_bytes(mesh, texcoords)
        kept = _kept[key] = (arrays, data, asset_name(data, inertia))  # the arrays held: their ids stay theirs
    return kept[1], kept[2]
