"""The object file's schema: `assets/objects/<name>/object.yaml` read into validated NamedTuples.

Every unknown key and every bad value is an `ObjectFileError` naming the file and the field
(`bowl_blue/object.yaml: visual[0].mesh.revolve.segments: ...`). Lengths are metres, angles degrees,
primitive sizes MuJoCo's half sizes.
"""

from __future__ import annotations

import functools
import inspect
import json
import math
import re
from pathlib import Path
from typing import Any, NamedTuple

import yaml

from sim2d3d import yaml_io
from sim2d3d.library import meshes, textures

GENERATORS = {"revolve": meshes.revolve, "extrude": meshes.extrude, "loft": meshes.loft,
              "rounded_box": meshes.rounded_box}
"""Mesh generators an object file may name, with the parameters of their functions."""
PRIMITIVES = {"box": 3, "cylinder": 2, "sphere": 1, "capsule": 2, "ellipsoid": 3}
"""Primitive geom types and how many (half) sizes each takes."""
BASES = ("free", "fixed")
JOINT_TYPES = ("slide", "hinge")
_NAME = re.compile(r"^[a-z][a-z0-9_]{0,47}$")


class ObjectFileError(ValueError):
    """A bad object file: the message names the file and the field."""


class Material(NamedTuple):
    """Plain colour and shading, or a generated texture of `texture` kind (then rgba tints it)."""

    rgba: tuple = (0.8, 0.8, 0.8, 1.0)
    specular: float = 0.3
    shininess: float = 0.3
    reflectance: float = 0.0
    texture: str | None = None
    seed: int = 0
    size: int = 256
    texrepeat: tuple = (1.0, 1.0)
    params: tuple = ()  # the texture's parameters, (name, value) pairs sorted by name (hashable)


class Visual(NamedTuple):
    """One drawn piece: a generated mesh (`generator`, `args`) or a primitive (`primitive`, `size`)."""

    generator: str | None
    args: dict
    primitive: str | None
    size: tuple
    pos: tuple
    euler: tuple
    material: Material


class Collision(NamedTuple):
    """One convex collider: a primitive, or `mesh` (the convex hull of visual number `of`)."""

    type: str
    size: tuple
    pos: tuple
    euler: tuple
    of: int = -1


class Joint(NamedTuple):
    """A part's joint in the parent's frame: slide or hinge, limits [m or deg], spring and damping."""

    type: str
    axis: tuple
    range: tuple
    pos: tuple = (0.0, 0.0, 0.0)
    damping: float = 1.0
    stiffness: float = 0.0
    frictionloss: float = 0.0
    armature: float = 0.01


class Part(NamedTuple):
    """A moving part (drawer, door, button) on a joint of the object's body."""

    name: str
    category: str
    pos: tuple
    joint: Joint
    mass: float
    visual: tuple
    collision: tuple


class Grasp(NamedTuple):
    """Where the Panda takes it: closing axis (object frame, horizontal), width across it [m], point."""

    axis: tuple
    width: float
    point: tuple


class Container(NamedTuple):
    """A hollow that holds things: a point on its inside floor and the inside's half extents (x, y) [m]."""

    floor: tuple
    half: tuple


class ObjectDef(NamedTuple):
    """One library object, as its file says."""

    name: str
    category: str
    nouns: tuple
    adjectives: tuple
    base: str
    mass: float
    friction: tuple
    condim: int
    visual: tuple
    collision: tuple
    parts: tuple
    grasp: Grasp | None
    container: Container | None
    path: Path


class _Ctx:
    """Error reporting: the file and the field being read."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, field: str, msg: str):
        raise ObjectFileError(f"{self.path.parent.name}/{self.path.name}: {field}: {msg}")

    def keys(self, field: str, d, required: tuple, optional: tuple) -> dict:
        if not isinstance(d, dict):
            self.fail(field, f"must be a mapping, got {type(d).__name__}")
        bad = sorted(str(k) for k in d if k not in required + optional)
        if bad:
            self.fail(field, f"unknown key(s) {bad}; valid: {sorted(required + optional)}")
        missing = [k for k in required if k not in d]
        if missing:
            self.fail(field, f"missing key(s) {missing}")
        return d

    def num(self, field: str, v, lo: float, hi: float) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
            self.fail(field, f"must be a number in [{lo:g}, {hi:g}], got {v!r}")
        return float(v)

    def int_(self, field: str, v, lo: int, hi: int) -> int:
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            self.fail(field, f"must be an integer in [{lo}, {hi}], got {v!r}")
        return int(v)

    def vec(self, field: str, v, n: int, lo: float = -10.0, hi: float = 10.0) -> tuple:
        if not isinstance(v, (list, tuple)) or len(v) != n:
            self.fail(field, f"must be a list of {n} numbers, got {v!r}")
        return tuple(self.num(f"{field}[{i}]", x, lo, hi) for i, x in enumerate(v))

    def word(self, field: str, v) -> str:
        if not isinstance(v, str) or not re.fullmatch(r"[a-z][a-z0-9 '-]{0,39}", v):
            self.fail(field, f"must be a lower-case word or phrase (a-z, 0-9, space, ' -), got {v!r}")
        return v

    def words(self, field: str, v, min_len: int) -> tuple:
        if not isinstance(v, list) or not min_len <= len(v) <= 16:
            self.fail(field, f"must be a list of {min_len}..16 words, got {v!r}")
        return tuple(self.word(f"{field}[{i}]", w) for i, w in enumerate(v))

    def choice(self, field: str, v, valid) -> str:
        if isinstance(v, bool) or not isinstance(v, (str, int)) or v not in valid:
            self.fail(field, f"must be one of {list(valid)}, got {v!r}")
        return v


def _material(c: _Ctx, f: str, d) -> Material:
    d = c.keys(f, d, (), Material._fields)
    m = Material()
    out = {"rgba": c.vec(f"{f}.rgba", d.get("rgba", m.rgba), 4, 0.0, 1.0)}
    for k in ("specular", "shininess", "reflectance"):
        out[k] = c.num(f"{f}.{k}", d.get(k, getattr(m, k)), 0.0, 1.0)
    if "texture" in d:
        out["texture"] = c.choice(f"{f}.texture", d["texture"], textures.TEXTURE_KINDS)
        out["seed"] = c.int_(f"{f}.seed", d.get("seed", 0), 0, 2**31 - 1)
        out["size"] = c.int_(f"{f}.size", d.get("size", 256), 16, 1024)
        out["texrepeat"] = c.vec(f"{f}.texrepeat", d.get("texrepeat", [1, 1]), 2, 1e-3, 1e3)
        params = d.get("params", {})
        if not isinstance(params, dict) or not all(isinstance(k, str) for k in params):
            c.fail(f"{f}.params", f"must be a mapping of texture parameters, got {params!r:.80}")
        out["params"] = tuple(sorted((k, _freeze(v)) for k, v in params.items()))
        _check_texture(c, f, out["texture"], out["params"])
    elif any(k in d for k in ("seed", "size", "texrepeat", "params")):
        c.fail(f, "seed, size, texrepeat and params need a texture kind")
    return m._replace(**out)


def _freeze(v):
    return tuple(_freeze(x) for x in v) if isinstance(v, list) else v


def _check_texture(c: _Ctx, f: str, kind: str, params: tuple) -> None:
    params = dict(params)
    if "color" in textures.PARAMS[kind]:
        params.setdefault("color", (0.5, 0.5, 0.5))  # the material's rgba stands in for a missing colour
    try:
        textures.texture_params(kind, **params)
    except (TypeError, ValueError) as e:
        c.fail(f"{f}.params", str(e))


def _pose(c: _Ctx, f: str, d: dict) -> tuple[tuple, tuple]:
    return c.vec(f"{f}.pos", d.get("pos", [0, 0, 0]), 3, -2.0, 2.0), c.vec(f"{f}.euler", d.get("euler", [0, 0, 0]), 3,
                                                                           -360.0, 360.0)


def _visual(c: _Ctx, f: str, d) -> Visual:
    d = c.keys(f, d, (), ("mesh", "primitive", "size", "pos", "euler", "material"))
    pos, euler = _pose(c, f, d)
    material = _material(c, f"{f}.material", d.get("material", {}))
    if ("mesh" in d) == ("primitive" in d):
        c.fail(f, "needs exactly one of mesh (a generator) or primitive")
    if "primitive" in d:
        t = c.choice(f"{f}.primitive", d["primitive"], PRIMITIVES)
        size = c.vec(f"{f}.size", d.get("size"), PRIMITIVES[t], 1e-4, 2.0)
        return Visual(None, {}, t, size, pos, euler, material)
    if "size" in d:
        c.fail(f"{f}.size", "a mesh takes its size from its generator")
    gen = c.keys(f"{f}.mesh", d["mesh"], (), tuple(GENERATORS))
    if len(gen) != 1:
        c.fail(f"{f}.mesh", f"must name one generator of {list(GENERATORS)}")
    (name, args), = gen.items()
    fn = GENERATORS[name]
    params = tuple(inspect.signature(fn).parameters)
    required = tuple(p for p, v in inspect.signature(fn).parameters.items() if v.default is inspect.Parameter.empty)
    args = c.keys(f"{f}.mesh.{name}", args, required, params)
    try:
        key = json.dumps(args, sort_keys=True)  # plain YAML data; anything else is checked uncached
    except (TypeError, ValueError):
        key = None
    problem = _generator_problem(name, key) if key is not None else _try_generator(name, args)
    if problem:
        c.fail(f"{f}.mesh.{name}", problem)
    return Visual(name, dict(args), None, (), pos, euler, material)


def _try_generator(name: str, args: dict) -> str:
    """The generator's own complaint about `args` ('' when they make a mesh)."""
    try:
        GENERATORS[name](**args)
    except (TypeError, ValueError, OverflowError) as e:
        return str(e)[:300]
    return ""


@functools.lru_cache(maxsize=4096)
def _generator_problem(name: str, key: str) -> str:
    return _try_generator(name, json.loads(key))


def _collision(c: _Ctx, f: str, d, n_visual: int) -> list[Collision]:
    if isinstance(d, dict) and "ring" in d:
        r = c.keys(f"{f}.ring", c.keys(f, d, ("ring",), ())["ring"], ("radius", "height", "count"),
                   ("thickness", "z", "tilt"))
        radius, height = c.num(f"{f}.ring.radius", r["radius"], 0.005, 1.0), c.num(f"{f}.ring.height", r["height"],
                                                                                  0.002, 1.0)
        n = c.int_(f"{f}.ring.count", r["count"], 4, 64)
        t = c.num(f"{f}.ring.thickness", r.get("thickness", 0.004), 0.001, 0.05)
        z0, tilt = c.num(f"{f}.ring.z", r.get("z", 0.0), -1.0, 1.0), c.num(f"{f}.ring.tilt", r.get("tilt", 0.0), -80, 80)
        half_w = (radius + t) * math.tan(math.pi / n) + 0.001
        return [Collision("box", (t, half_w, height / 2 / math.cos(math.radians(tilt))),
                          (radius * math.cos(a), radius * math.sin(a), z0 + height / 2), (0.0, tilt, math.degrees(a)))
                for a in (2 * math.pi * k / n for k in range(n))]
    d = c.keys(f, d, ("type",), ("size", "pos", "euler", "of"))
    t = c.choice(f"{f}.type", d["type"], (*PRIMITIVES, "mesh"))
    pos, euler = _pose(c, f, d)
    if t == "mesh":
        if "size" in d:
            c.fail(f"{f}.size", "a mesh collider is the convex hull of a visual mesh: give `of`, not size")
        return [Collision("mesh", (), pos, euler, c.int_(f"{f}.of", d.get("of"), 0, max(n_visual - 1, 0)))]
    if "of" in d:
        c.fail(f"{f}.of", "only a mesh collider names a visual")
    return [Collision(t, c.vec(f"{f}.size", d.get("size"), PRIMITIVES[t], 1e-4, 2.0), pos, euler)]


def _geoms(c: _Ctx, f: str, d: dict) -> tuple[tuple, tuple]:
    vis = d.get("visual")
    if not isinstance(vis, list) or not 1 <= len(vis) <= 64:
        c.fail(f"{f}visual", "must be a list of 1..64 visual pieces")
    visual = tuple(_visual(c, f"{f}visual[{i}]", v) for i, v in enumerate(vis))
    col = d.get("collision")
    if not isinstance(col, list) or not 1 <= len(col) <= 64:
        c.fail(f"{f}collision", "must be a list of 1..64 colliders")
    collision = tuple(x for i, v in enumerate(col) for x in _collision(c, f"{f}collision[{i}]", v, len(visual)))
    for i, x in enumerate(collision):
        if x.type == "mesh" and visual[x.of].generator is None:
            c.fail(f"{f}collision", f"collider {i} names visual {x.of}, which is not a mesh")
    return visual, collision


def _joint(c: _Ctx, f: str, d) -> Joint:
    d = c.keys(f, d, ("type", "axis", "range"), ("pos", "damping", "stiffness", "frictionloss", "armature"))
    t = c.choice(f"{f}.type", d["type"], JOINT_TYPES)
    axis = c.vec(f"{f}.axis", d["axis"], 3, -1.0, 1.0)
    if math.hypot(*axis) < 1e-6:
        c.fail(f"{f}.axis", "must not be zero")
    lim = 1.0 if t == "slide" else 360.0
    rng = c.vec(f"{f}.range", d["range"], 2, -lim, lim)
    if rng[0] >= rng[1]:
        c.fail(f"{f}.range", f"must be increasing, got {list(rng)}")
    return Joint(t, axis, rng, c.vec(f"{f}.pos", d.get("pos", [0, 0, 0]), 3, -2.0, 2.0),
                 c.num(f"{f}.damping", d.get("damping", 1.0), 0.0, 1e3),
                 c.num(f"{f}.stiffness", d.get("stiffness", 0.0), 0.0, 1e4),
                 c.num(f"{f}.frictionloss", d.get("frictionloss", 0.0), 0.0, 1e2),
                 c.num(f"{f}.armature", d.get("armature", 0.01), 0.0, 10.0))


def _part(c: _Ctx, f: str, d) -> Part:
    d = c.keys(f, d, ("name", "category", "joint", "mass", "visual", "collision"), ("pos",))
    if not isinstance(d["name"], str) or not _NAME.match(d["name"]):
        c.fail(f"{f}.name", f"must match {_NAME.pattern}, got {d['name']!r}")
    visual, collision = _geoms(c, f"{f}.", d)
    return Part(d["name"], c.word(f"{f}.category", d["category"]), c.vec(f"{f}.pos", d.get("pos", [0, 0, 0]), 3, -2, 2),
                _joint(c, f"{f}.joint", d["joint"]), c.num(f"{f}.mass", d["mass"], 1e-3, 50.0), visual, collision)


_TOP = ("category", "nouns", "adjectives", "base", "visual", "collision")
_OPTIONAL = ("mass", "friction", "condim", "parts", "grasp", "container", "notes")


def parse(data, path: Path) -> ObjectDef:
    """Validate one object file's content (already parsed YAML); `path` names it in errors."""
    c = _Ctx(path)
    d = c.keys("(top)", data, _TOP, _OPTIONAL)
    name = path.parent.name
    if not _NAME.match(name):
        c.fail("(folder)", f"object folder names must match {_NAME.pattern}, got {name!r}")
    base = c.choice("base", d["base"], BASES)
    if base == "free" and "mass" not in d:
        c.fail("mass", "a free object needs its mass [kg]")
    visual, collision = _geoms(c, "", d)
    parts = d.get("parts", [])
    if not isinstance(parts, list) or len(parts) > 16:
        c.fail("parts", "must be a list of at most 16 parts")
    parts = tuple(_part(c, f"parts[{i}]", p) for i, p in enumerate(parts))
    if len({p.name for p in parts}) != len(parts):
        c.fail("parts", "part names must be distinct")
    if parts and base != "fixed":
        c.fail("parts", "only a fixed object (furniture) has moving parts")
    grasp = None
    if d.get("grasp") is not None:
        g = c.keys("grasp", d["grasp"], ("axis", "width", "point"), ())
        axis = c.vec("grasp.axis", g["axis"], 3, -1.0, 1.0)
        if abs(axis[2]) > 1e-9 or math.hypot(*axis) < 1e-6:
            c.fail("grasp.axis", "must be a non-zero horizontal direction (the fingers close sideways)")
        grasp = Grasp(axis, c.num("grasp.width", g["width"], 0.002, 0.2), c.vec("grasp.point", g["point"], 3, -1, 1))
    container = None
    if d.get("container") is not None:
        g = c.keys("container", d["container"], ("floor", "half"), ())
        container = Container(c.vec("container.floor", g["floor"], 3, -1, 1), c.vec("container.half", g["half"], 2, 0.005, 1))
    if "notes" in d and not isinstance(d["notes"], str):
        c.fail("notes", "must be text")
    return ObjectDef(name, c.word("category", d["category"]), c.words("nouns", d["nouns"], 1),
                     c.words("adjectives", d["adjectives"], 0), base,
                     c.num("mass", d.get("mass", 1.0), 1e-3, 50.0),
                     c.vec("friction", d.get("friction", [1.0, 0.005, 0.0001]), 3, 0.0, 5.0),
                     c.choice("condim", d.get("condim", 4), (1, 3, 4, 6)), visual, collision, parts, grasp,
                     container, path)


def load(path: Path) -> ObjectDef:
    """Read and validate `path` (an object.yaml): ObjectFileError on any problem."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
        if len(text) > 1_000_000:
            raise ObjectFileError(f"{path.parent.name}/{path.name}: (file): larger than 1 MB")
        data = yaml_io.safe_load(text)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise ObjectFileError(f"{path.parent.name}/{path.name}: (file): {type(e).__name__}: {e}") from None
    return parse(data, path)


def mesh_of(v: Visual, cached: bool = True) -> meshes.Mesh:
    """The mesh a visual piece's generator makes (validated at load). `cached`: the one made earlier in
    this process for the same arguments (read-only arrays, equal bit for bit); False: made afresh."""
    if not cached:
        return GENERATORS[v.generator](**v.args)
    try:
        key = json.dumps(v.args, sort_keys=True)
    except (TypeError, ValueError):
        return GENERATORS[v.generator](**v.args)
    return _cached_mesh(v.generator, key)


@functools.lru_cache(maxsize=1024)
def _cached_mesh(generator: str, key: str) -> meshes.Mesh:
    m = GENERATORS[generator](**json.loads(key))
    for a in m:
        a.flags.writeable = False
    return m
