"""The object library: list the objects in `assets/objects/` and build one into an `mujoco.MjSpec`.

An object is data (`assets/objects/<name>/object.yaml`, read by `sim2d3d.library.schema`): meshes
made by `sim2d3d.library.meshes`, materials (plain or a generated texture), colliders, mass, joints.
`build` adds it at a pose on the table as one body, prefixed `<name>/` throughout:

- the body `<name>` with a free joint `<name>/free` (base: free), or welded to the world (base: fixed,
  furniture), its moving parts as child bodies `<name>/<part>` on slide or hinge joints;
- visual geoms `<name>/visual<k>` in group 1 (contype = conaffinity = 0, no mass), drawn in colour,
  segmentation and depth (not group 2: the lift's depth pass hides the robot's visual group 2);
- collision geoms `<name>/collision<k>` in group 3 (hidden), convex: MuJoCo collides a mesh as its
  convex hull, so hollow things (bowls, baskets) collide as a floor and wall pieces.

Contact bits: free objects 1/1; a fixed object's own geoms 2/1 and its moving parts 4/1, so drawers
slide without rubbing their carcass while everything collides with the robot, the table and free objects.
"""

from __future__ import annotations

import functools
import os
import stat
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.library import meshes, schema, textures
from sim2d3d.paths import assets_dir

G = mujoco.mjtGeom
_PRIM = {"box": G.mjGEOM_BOX, "cylinder": G.mjGEOM_CYLINDER, "sphere": G.mjGEOM_SPHERE,
         "capsule": G.mjGEOM_CAPSULE, "ellipsoid": G.mjGEOM_ELLIPSOID, "mesh": G.mjGEOM_MESH}
VISUAL_GROUP, COLLISION_GROUP = 1, 3
LIMIT_SOLREF = [0.005, 1.0]
"""Joint limits of moving parts: stiffer than MuJoCo's default (0.02 s), so a light drawer or button
pushed hard stops within a millimetre or so of its limit."""


class BuiltPart(NamedTuple):
    """A moving part as built: body, joint (name, type, range [m or rad]) and its geoms."""

    name: str
    category: str
    body: str
    joint: str
    joint_type: str
    range: tuple
    visual_geoms: tuple
    collision_geoms: tuple


class GraspInfo(NamedTuple):
    """Where to take it, in the world at build time: closing axis (unit, horizontal), width [m], point."""

    axis: np.ndarray
    width: float
    point: np.ndarray


class BuiltObject(NamedTuple):
    """What `build` added: names by role, the object's extents and where it may be grasped or filled."""

    name: str
    object: str
    category: str
    nouns: tuple
    adjectives: tuple
    body: str
    base: str
    visual_geoms: tuple
    collision_geoms: tuple
    parts: tuple
    size: np.ndarray  # (x, y, z) extents of the drawn object in its own frame [m]
    top_z: float  # its highest point in the world at build time [m]
    grasp: GraspInfo | None
    container: np.ndarray | None  # a point on the inside floor (world) when it holds things

    def geom_names(self) -> tuple:
        """Every geom of the object, its parts' included (for segmentation)."""
        return (*self.visual_geoms, *self.collision_geoms,
                *(g for p in self.parts for g in (*p.visual_geoms, *p.collision_geoms)))

    def geom_ids(self, model: mujoco.MjModel, role: str = "all") -> tuple:
        """Geom ids in a compiled model: role "visual", "collision" or "all"."""
        if role not in ("visual", "collision", "all"):
            raise ValueError(f"role must be 'visual', 'collision' or 'all', got {role!r}")
        names = {"visual": (*self.visual_geoms, *(g for p in self.parts for g in p.visual_geoms)),
                 "collision": (*self.collision_geoms, *(g for p in self.parts for g in p.collision_geoms)),
                 "all": self.geom_names()}[role]
        return tuple(model.geom(n).id for n in names)


def objects_dir() -> Path:
    """The library's folder: one `<name>/object.yaml` per object."""
    return assets_dir() / "objects"


def names() -> tuple:
    """Every library object's name (a folder with an `object.yaml`), sorted. A scene build asks ~20 times
    (a perturbed one ~40, ~0.3 ms each as a listing): the listing is kept while the folder's own mtime
    stays (one `stat`: its mtime and link count, which a new sub-folder changes even within the
    clock's tick), unless a sub-folder lacked its object.yaml (one may be being written)."""
    folder = str(objects_dir())
    st = os.stat(folder)
    key = (folder, st.st_mtime_ns, st.st_nlink)
    if _names_cache.get("key") != key:
        with os.scandir(folder) as entries:
            dirs = [e for e in entries if e.is_dir()]
        found = tuple(sorted(e.name for e in dirs if os.path.isfile(os.path.join(e.path, "object.yaml"))))
        if len(found) < len(dirs):
            return found
        _names_cache.update(key=key, names=found)
    return _names_cache["names"]


_names_cache: dict = {}
"""`names()`' last listing and the (folder, mtime) it was made at."""


@functools.lru_cache(maxsize=None)
def _load(path: str, mtime_ns: int) -> schema.ObjectDef:
    return schema.load(Path(path))


def load(name: str) -> schema.ObjectDef:
    """The validated definition of library object `name` (ValueError naming the valid ones). `name` is
    one of `names()`: a plain folder name whose `object.yaml` exists (checked with one `stat`, not a
    listing of the library: a perturbed scene build loads ~150 times)."""
    plain = isinstance(name, str) and name not in ("", ".", "..") and os.path.basename(name) == name
    path = os.path.join(objects_dir(), name, "object.yaml") if plain else None  # strings: ~30 loads a build
    try:
        st = os.stat(path) if path is not None else None
    except OSError:
        st = None
    if st is None or not stat.S_ISREG(st.st_mode):
        raise ValueError(f"unknown library object {name!r}; valid: {', '.join(names())}")
    return _load(path, st.st_mtime_ns)


def listing() -> list[tuple[str, str, tuple]]:
    """(name, category, nouns) of every object, sorted by name."""
    return [(d.name, d.category, d.nouns) for d in map(load, names())]


def _quat(R: np.ndarray) -> list:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return q.tolist()


def _volume(c: schema.Collision, hull_volume: float) -> float:
    s = c.size
    return {"box": lambda: 8 * s[0] * s[1] * s[2], "cylinder": lambda: 2 * np.pi * s[0] ** 2 * s[1],
            "sphere": lambda: 4 / 3 * np.pi * s[0] ** 3, "ellipsoid": lambda: 4 / 3 * np.pi * s[0] * s[1] * s[2],
            "capsule": lambda: 2 * np.pi * s[0] ** 2 * s[1] + 4 / 3 * np.pi * s[0] ** 3,
            "mesh": lambda: hull_volume}[c.type]()


def _corners(v: schema.Visual, mesh: meshes.Mesh | None) -> np.ndarray:
    """The visual piece's points (mesh vertices or primitive bounding corners) in its body's frame."""
    if mesh is not None:
        pts = mesh.vertices
    else:
        s = np.resize(np.asarray(v.size), 3)
        if v.primitive == "box" or v.primitive == "ellipsoid":
            s = np.asarray(v.size)
        elif v.primitive == "cylinder":
            s = np.array([v.size[0], v.size[0], v.size[1]])
        elif v.primitive == "capsule":
            s = np.array([v.size[0], v.size[0], v.size[1] + v.size[0]])
        pts = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * s
    return pts @ meshes.rotation(v.euler).T + np.asarray(v.pos)


def _add_geoms(spec, body, prefix: str, visual, collision, *, mass: float, friction, condim: int,
               contype: int) -> tuple[tuple, tuple, np.ndarray]:
    """Visual and collision geoms of one body; returns their names and the visual points (body frame)."""
    vnames, cnames, pts, hulls, materials = [], [], [], {}, {}
    hulled = {c.of for c in collision if c.type == "mesh"}
    for k, v in enumerate(visual):
        name = f"{prefix}/visual{k}"
        mesh = schema.mesh_of(v) if v.generator else None
        kw = {"type": _PRIM[v.primitive]} if mesh is None else {
            "type": G.mjGEOM_MESH, "meshname": meshes.add_mesh(spec, f"{prefix}/mesh{k}", mesh)}
        if mesh is None:
            kw["size"] = list(np.resize(np.asarray(v.size), 3))
        if k in hulled:
            hulls[k] = _hull_volume(mesh)
        g = body.add_geom(name=name, pos=list(v.pos), quat=_quat(meshes.rotation(v.euler)), group=VISUAL_GROUP, contype=0,
                          conaffinity=0, density=0.0, **kw)
        if v.material not in materials:  # pieces that look the same share one material (and texture)
            materials[v.material] = _material(spec, f"{prefix}/material{k}", v.material)
        g.material = materials[v.material]
        vnames.append(name)
        pts.append(_corners(v, mesh))
    vols = np.array([_volume(c, hulls.get(c.of, 0.0)) for c in collision])
    for k, (c, vol) in enumerate(zip(collision, vols)):
        name = f"{prefix}/collision{k}"
        kw = {"meshname": f"{prefix}/mesh{c.of}"} if c.type == "mesh" else {"size": list(np.resize(np.asarray(c.size), 3))}
        body.add_geom(name=name, type=_PRIM[c.type], pos=list(c.pos), quat=_quat(meshes.rotation(c.euler)),
                      group=COLLISION_GROUP, contype=contype, conaffinity=1, mass=float(mass * vol / vols.sum()),
                      friction=list(friction), condim=condim, rgba=[0.6, 0.3, 0.3, 0.5], **kw)
        cnames.append(name)
    return tuple(vnames), tuple(cnames), np.vstack(pts)


def _hull_volume(mesh: meshes.Mesh) -> float:
    """The volume [m^3] of the mesh's convex hull (its collider's), once per distinct vertex set in this
    process: a scene builds the same library meshes every episode, and qhull was ~12 ms of a build."""
    v = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
    return _hull_volume_of(v.shape, v.tobytes())


@functools.lru_cache(maxsize=1024)
def _hull_volume_of(shape: tuple, data: bytes) -> float:
    from scipy.spatial import ConvexHull

    return float(ConvexHull(np.frombuffer(data, dtype=np.float64).reshape(shape)).volume)


def texture_args(m: schema.Material) -> dict:
    """The texture parameters a textured material `m` is generated with (its colour, unless the params
    give one, the rgba's): `textures.make_texture(m.texture, seed=m.seed, size=m.size, **texture_args(m))`."""
    params = {k: list(v) if isinstance(v, tuple) else v for k, v in m.params}
    if "color" in textures.PARAMS.get(m.texture, {}):
        params.setdefault("color", list(m.rgba[:3]))
    return params


def _material(spec, name: str, m: schema.Material) -> str:
    """A material `name`: the generated texture of `m.texture` (its colour, unless the file gives one,
    is the rgba's; the material's rgba keeps only the alpha), or the plain colour."""
    if m.texture is not None:
        params = texture_args(m)
        return textures.add_texture(spec, name, m.texture, seed=m.seed, size=m.size, rgba=[1.0, 1.0, 1.0, m.rgba[3]],
                                    specular=m.specular, shininess=m.shininess, reflectance=m.reflectance,
                                    texrepeat=list(m.texrepeat), **params)
    spec.add_material(name=name, rgba=list(m.rgba), specular=m.specular, shininess=m.shininess,
                      reflectance=m.reflectance)
    return name


def check_rgba(rgba) -> tuple:
    """`rgba` as 4 floats in [0, 1] (3 numbers: opaque), else a ValueError saying what is wrong."""
    try:
        v = np.asarray(rgba, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"rgba must be 3 or 4 numbers in [0, 1], got {rgba!r}") from None
    if v.shape not in ((3,), (4,)) or not np.isfinite(v).all() or (v < 0).any() or (v > 1).any():
        raise ValueError(f"rgba must be 3 or 4 numbers in [0, 1], got {rgba!r}")
    return tuple(float(x) for x in (*v, 1.0)[:4]) if v.shape == (3,) else tuple(float(x) for x in v)


def tinted_material(m: schema.Material, rgba) -> schema.Material:
    """Material `m` in colour `rgba`: a texture with a `color` parameter takes its rgb, and its other colour
    parameters keep their ratio to it (a wood's latewood stays as much darker); a plain one its rgba."""
    rgba = check_rgba(rgba)
    out = m._replace(rgba=rgba)
    if m.texture is not None and "color" in textures.PARAMS.get(m.texture, {}):
        spec = textures.PARAMS[m.texture]
        params = dict(m.params)
        old = np.maximum(np.asarray(params.get("color", m.rgba[:3]), float), 1e-3)
        params["color"] = rgba[:3]
        for key, p in spec.items():
            if p.type == "rgb" and key != "color" and key in params:
                ratio = float(np.mean(np.asarray(params[key], float) / old))
                params[key] = tuple(float(x) for x in np.clip(np.asarray(rgba[:3]) * ratio, 0.0, 1.0))
        out = out._replace(params=tuple(sorted(params.items())))
    return out


def tinted(d: schema.ObjectDef, rgba) -> schema.ObjectDef:
    """`d` with its main material (the first visual piece's, and every piece's that shares it) in colour
    `rgba` (`tinted_material`), so a red toy block tints to a blue one."""
    main = d.visual[0].material
    m = tinted_material(main, rgba)
    visual = tuple(v._replace(material=m) if v.material == main else v for v in d.visual)
    return d._replace(visual=visual)


def build(spec: mujoco.MjSpec, obj: str | schema.ObjectDef, name: str | None = None, pos=(0.4, 0.0, 0.0),
          yaw: float = 0.0, rgba=None) -> BuiltObject:
    """Add library object `obj` to `spec` with its bottom at `pos` (x, y, z [m]; the table top is z = 0)
    turned by `yaw` [rad] about z; every name it adds starts with `name` (default: the object's name).
    `rgba` (3 or 4 numbers in [0, 1]) recolours its main material (`tinted`)."""
    d = load(obj) if isinstance(obj, str) else obj
    if rgba is not None:
        d = tinted(d, rgba)
    name = d.name if name is None else name
    if not isinstance(name, str) or not name or "/" in name:
        raise ValueError(f"name must be a non-empty string without '/', got {name!r}")
    p = np.asarray(pos, dtype=np.float64)
    if p.shape != (3,) or not np.isfinite(p).all() or not np.isfinite(yaw):
        raise ValueError(f"pos must be 3 finite numbers and yaw finite, got {pos!r}, {yaw!r}")
    if spec.body(name) is not None:
        raise ValueError(f"the spec already has a body named {name!r}")
    Rz = meshes.rotation((0.0, 0.0, np.degrees(yaw)))
    body = spec.worldbody.add_body(name=name, pos=p.tolist(), quat=_quat(Rz))
    if d.base == "free":
        body.add_freejoint(name=f"{name}/free")
    contype = 1 if d.base == "free" else 2
    vis, col, pts = _add_geoms(spec, body, name, d.visual, d.collision, mass=d.mass, friction=d.friction,
                               condim=d.condim, contype=contype)
    parts = []
    for part in d.parts:
        pb = body.add_body(name=f"{name}/{part.name}", pos=list(part.pos))
        j, jname = part.joint, f"{name}/{part.name}/{part.joint.type}"
        rng = j.range if j.type == "slide" else tuple(np.radians(j.range))
        pb.add_joint(name=jname, type=mujoco.mjtJoint.mjJNT_SLIDE if j.type == "slide" else mujoco.mjtJoint.mjJNT_HINGE,
                     axis=list(j.axis), pos=list(j.pos), range=list(rng), limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                     damping=j.damping, stiffness=j.stiffness, frictionloss=j.frictionloss, armature=j.armature,
                     solref_limit=LIMIT_SOLREF)
        pv, pc, ppts = _add_geoms(spec, pb, f"{name}/{part.name}", part.visual, part.collision, mass=part.mass,
                                  friction=d.friction, condim=d.condim, contype=4)
        pts = np.vstack([pts, ppts + np.asarray(part.pos)])
        parts.append(BuiltPart(part.name, part.category, pb.name, jname, j.type, tuple(float(x) for x in rng), pv, pc))
    lo, hi = pts.min(0), pts.max(0)
    grasp = None
    if d.grasp is not None:
        a = Rz @ np.asarray(d.grasp.axis)
        grasp = GraspInfo(a / np.linalg.norm(a), d.grasp.width, Rz @ np.asarray(d.grasp.point) + p)
    cont = None if d.container is None else Rz @ np.asarray(d.container.floor) + p
    return BuiltObject(name, d.name, d.category, d.nouns, d.adjectives, name, d.base, vis, col, tuple(parts),
                       hi - lo, float(p[2] + hi[2]), grasp, cont)


def object_meshes(obj: str | schema.ObjectDef) -> list[meshes.Mesh]:
    """Every generated mesh of an object (root first, then its parts), as its generators make them."""
    d = load(obj) if isinstance(obj, str) else obj
    return [schema.mesh_of(v) for v in (*d.visual, *(v for p in d.parts for v in p.visual)) if v.generator]


def add_material(spec: mujoco.MjSpec, name: str, material: schema.Material) -> str:
    """Add a library material (`schema.Material`: its generated texture, or its plain colour) to `spec`
    as `name`, as `build` adds an object's; returns the material's name (for dressing geoms built in code)."""
    return _material(spec, name, material)
