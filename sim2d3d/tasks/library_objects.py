"""Library objects in a task's scene: toy blocks in a drawn colour, a bowl's measured inside, clutter.

Every object comes from `sim2d3d.library.catalog` (its mesh, material, colliders, mass), so a scene
looks like a tabletop a person knows and names its objects with the library's own words.
"""

from __future__ import annotations

import functools
from typing import NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.library import catalog
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Placed
from sim2d3d.tasks.distractors import Keepout

MATERIAL_WORDS = ("ceramic", "wooden", "plastic", "metal", "glass", "cardboard")
COLOUR_WORDS = (*palette.COLORS, "white", "brown", "grey", "black")
INSIDE_AT_M = 0.01
"""Height above a bowl's inside floor where `BowlShape.inner_radius` is measured [m]: a block resting
in the bowl has its centre about there, a block leaning on the outside has it beyond the rim."""


class BowlShape(NamedTuple):
    """A library bowl's inside, from its revolved profile (object frame: the bottom at z = 0) [m]."""

    rim_radius: float  # the outer rim
    rim_height: float  # top of the rim above the bottom
    floor_height: float  # the inside floor above the bottom
    inner_radius: float  # the inside's radius INSIDE_AT_M above its floor


@functools.lru_cache(maxsize=None)
def bowl_shape(obj: str) -> BowlShape:
    """The inside of library object `obj`: a container whose first visual piece is a revolved profile
    (outer wall up to the rim, then the inner wall down to the floor); ValueError for anything else."""
    d = catalog.load(obj)
    v = d.visual[0]
    if d.container is None or v.generator != "revolve":
        raise ValueError(f"{obj!r} is not a revolved container (a bowl)")
    rz = np.asarray(v.args["profile_rz"], float)
    top = int(np.argmax(rz[:, 1]))
    inner = rz[top:][rz[top:, 0] > 0]  # from the rim top down the inside, axis point dropped
    if len(inner) < 2 or np.any(np.diff(inner[:, 1]) > 1e-9):
        raise ValueError(f"{obj!r}: its profile's inside does not run down from the rim to the floor")
    floor = float(d.container.floor[2])
    r_in = float(np.interp(floor + INSIDE_AT_M, inner[::-1, 1], inner[::-1, 0]))
    return BowlShape(float(rz[:, 0].max()), float(rz[:, 1].max()), floor, r_in)


@functools.lru_cache(maxsize=None)
def footprint(obj: str) -> tuple[float, float, float]:
    """Library object `obj`'s drawn extents (x, y, z) [m], as `catalog.build` measures them."""
    return tuple(float(s) for s in catalog.build(mujoco.MjSpec(), obj, pos=(0.0, 0.0, 0.0)).size)


class FootBox(NamedTuple):
    """A library object's drawn footprint in its own frame: the rectangle's centre (x, y) and half
    extents (x, y) [m], and its height [m] (its bottom is at z = 0)."""

    centre: np.ndarray
    half: np.ndarray
    height: float


@functools.lru_cache(maxsize=None)
def foot_box(obj: str) -> FootBox:
    """Library object `obj`'s footprint rectangle, measured on its drawn meshes' vertices (a mug's
    handle or a banana's curve puts the centre off the body origin)."""
    spec = mujoco.MjSpec()
    catalog.build(spec, obj, name="o", pos=(0.0, 0.0, 0.0))
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pts = drawn_points(m, d, drawn_geom_ids(m, "o"))
    lo, hi = pts.min(0), pts.max(0)
    return FootBox((lo[:2] + hi[:2]) / 2, (hi[:2] - lo[:2]) / 2, float(hi[2]))


_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)


def drawn_points(m: mujoco.MjModel, d: mujoco.MjData, geoms) -> np.ndarray:
    """World points [m] (n, 3) of `geoms` where they stand now: a mesh's vertices (exact), a primitive's
    bounding-box corners."""
    pts = []
    for g in geoms:
        mesh = int(m.geom_dataid[g])
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and mesh >= 0:
            local = m.mesh_vert[m.mesh_vertadr[mesh]:m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
        else:
            local = m.geom_aabb[g, :3] + _CORNERS * m.geom_aabb[g, 3:]
        pts.append(d.geom_xpos[g] + local @ d.geom_xmat[g].reshape(3, 3).T)
    return np.vstack(pts)


def reach_radius(obj: str) -> float:
    """The radius [m] about its body origin (a bowl's or mug's axis) of the disc its footprint covers:
    a revolved container's rim, else the footprint rectangle's farthest corner."""
    try:
        return bowl_shape(obj).rim_radius
    except ValueError:
        b = foot_box(obj)
        return float(np.hypot(*(np.abs(b.centre) + b.half)))


def check_choices(entries: Sequence[str], field: str, what: str = "library object") -> None:
    """ValueError unless every entry is "library name" or "library name:palette colour" (at least one);
    `what` names the kind in the message."""
    if not entries:
        raise ValueError(f"{field} must name at least one {what}")
    for entry in entries:
        obj, colour = bowl_choice(entry)
        if obj not in catalog.names() or (colour and colour not in palette.COLORS):
            raise ValueError(f"{field}: {entry!r} is not a {what}[:palette colour]")


def footprint_radius(obj: str) -> float:
    """The radius [m] of the disc its footprint covers at any yaw."""
    x, y, _ = footprint(obj)
    return 0.5 * float(np.hypot(x, y))


def bowl_choice(entry: str) -> tuple[str, str]:
    """("bowl_blue", "") or ("bowl_white", "green") of "bowl_blue" / "bowl_white:green" (any library
    object "name[:palette colour]")."""
    obj, _, colour = entry.partition(":")
    return obj, colour


def check_objects(config, *fields: str) -> None:
    """ValueError unless each named field of `config` is a non-empty tuple of library object names."""
    known = catalog.names()
    for field in fields:
        bad = [o for o in getattr(config, field) if o not in known]
        if bad or not getattr(config, field):
            raise ValueError(f"{field} must name library objects ({', '.join(known)}), got {getattr(config, field)}")


def check_bowls(entries: Sequence[str], field: str = "bowls") -> None:
    """ValueError unless every entry is a library bowl, "name" or "name:palette colour" (at least one)."""
    check_choices(entries, field, "library bowl")
    for entry in entries:
        bowl_shape(bowl_choice(entry)[0])  # a revolved container, or a ValueError saying so


def describe(obj: str, color: str = "") -> str:
    """What a person calls `obj`: its colour (`color`, or the library's first colour adjective), its
    material adjective and its first noun, e.g. "blue ceramic bowl", "red wooden block"."""
    d = catalog.load(obj)
    colour = color or next((a for a in d.adjectives if a in COLOUR_WORDS), "")
    material = next((a for a in d.adjectives if a in MATERIAL_WORDS), "")
    return " ".join(w for w in (colour, material, d.nouns[0]) if w)


def colour_of(obj: str) -> str:
    """The library's first colour adjective of `obj` ("" if none)."""
    return next((a for a in catalog.load(obj).adjectives if a in COLOUR_WORDS), "")


def add_object(spec, name: str, obj: str, xy, yaw: float, color: str = "") -> catalog.BuiltObject:
    """Library object `obj` as `name`, standing on the table at `xy` turned by `yaw` [rad]; `color` (a
    palette name) recolours its main material, "" keeps the library's."""
    rgba = palette.rgba(color) if color else None
    return catalog.build(spec, obj, name=name, pos=(float(xy[0]), float(xy[1]), TABLE_TOP_Z), yaw=float(yaw),
                         rgba=rgba)


def scatter(spec, rng: np.random.Generator, items: Sequence[tuple[str, str]], names: Sequence[str],
            keep: list[Keepout], area=((0.33, 0.66), (-0.3, 0.3)), *, margin: float = 0.01,
            tries: int = 200) -> tuple[Placed, ...]:
    """Each (library object, colour or "") of `items` as the matching name of `names`, at a seeded spot
    in `area` (x, y ranges [m]) whose footprint disc clears every disc of `keep` by `margin` [m] (and
    joins `keep`); one that finds no room in `tries` draws is left out. Placed.shape: the object."""
    placed = []
    for (obj, color), name in zip(items, names):
        r = footprint_radius(obj)
        for _ in range(tries):
            xy = np.array([rng.uniform(*area[0]), rng.uniform(*area[1])])
            if all(np.hypot(*(xy - [o.x, o.y])) > o.radius + r + margin for o in keep):
                break
        else:
            continue  # no room: fewer objects rather than an overlap
        add_object(spec, name, obj, xy, float(rng.uniform(-np.pi, np.pi)), color)
        keep.append(Keepout(*xy, r))
        placed.append(Placed(name, obj, color or colour_of(obj), tuple(xy.round(4).tolist())))
    return tuple(placed)


def scatter_clutter(spec, rng: np.random.Generator, objects: Sequence[str], n: int, keep: list[Keepout],
                    area=((0.3, 0.72), (-0.35, 0.35))) -> tuple[Placed, ...]:
    """`n` of the library `objects` (a seeded choice, no repeats, their own colours) scattered in `area`
    as distractor0, distractor1, ... (see `scatter`)."""
    chosen = [objects[i] for i in rng.permutation(len(objects))[:n]]
    return scatter(spec, rng, [(o, "") for o in chosen], [f"distractor{k}" for k in range(len(chosen))], keep, area)


def scatter_by_height(spec, rng: np.random.Generator, objects, n: int, keep: list[Keepout],
                      clear_above_m: float) -> tuple:
    """`n` of the library `objects` (a seeded choice, no repeats, their own colours) as distractor0,
    distractor1, ... clear of `keep` (`library_objects.scatter`); one taller than `clear_above_m` [m]
    keeps half its extra height more clear (a bottle or can beside the towel is in the arm's way and,
    in front of it, hides it from the camera)."""
    chosen = [objects[i] for i in rng.permutation(len(objects))[:n]]
    placed = []
    for k, obj in enumerate(chosen):
        margin = 0.01 + 0.5 * max(0.0, footprint(obj)[2] - clear_above_m)
        placed += scatter(spec, rng, [(obj, "")], [f"distractor{k}"], keep, ((0.3, 0.72), (-0.35, 0.35)),
                          margin=margin)
    return tuple(placed)


def drawn_geom_ids(model: mujoco.MjModel, name: str) -> tuple[int, ...]:
    """The drawn (visual) geoms of library object `name` in a compiled model, its parts' included."""
    return tuple(g for g in range(model.ngeom) if model.geom_group[g] == catalog.VISUAL_GROUP
                 and model.geom(g).name.startswith(f"{name}/"))
