"""Library materials and words for a cabinet built in code by `sim2d3d.tasks.cabinet`.

`cabinet.py` draws each seed's cabinet (its size, drawer layout or door, handle) as primitives in flat
colours; their physics (the enclosure grasp on the bar handle, slides and hinges without rubbing) is
proven and tuned to those geoms. `dress_cabinet` keeps every geom as it is and gives it a material of
the library's cabinet object (`assets/objects/cabinet_drawers`: wood-grain fronts, a wooden or a
painted carcass, a brushed-metal handle), tinted per seed from `WOODS`, `PAINTS` and `METALS`, so the
seeded variety and the physics stay while the cabinet looks like furniture. `cabinet_words` names it
with the library's own noun and material adjective ("wooden cabinet").

Which material a geom gets is read from the names `cabinet.py` gives (`role_of`): `*_handle_*` the
handle, `*_front` / `*_panel` a drawer front or door, `*_floor` / `*_wall_*` a drawer's box, anything
else the carcass.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.library import catalog, schema
from sim2d3d.tasks.library_objects import MATERIAL_WORDS

LIBRARY_OBJECT = "cabinet_drawers"
"""The library object whose materials and words dress the cabinets."""

ROLES = ("carcass", "front", "box", "handle")
WOODS = {  # earlywood, latewood
    "oak": ((0.68, 0.49, 0.30), (0.43, 0.28, 0.14)),
    "walnut": ((0.45, 0.29, 0.17), (0.25, 0.15, 0.07)),
    "cherry": ((0.64, 0.37, 0.22), (0.39, 0.19, 0.09)),
    "pine": ((0.80, 0.64, 0.43), (0.57, 0.40, 0.21)),
}
PAINTS = {  # a painted carcass (plaster-like fine relief, a satin sheen)
    "white": (0.9, 0.89, 0.86),
    "cream": (0.88, 0.83, 0.72),
    "grey": (0.62, 0.63, 0.64),
    "sage": (0.58, 0.64, 0.55),
}
METALS = {  # brushed-metal handle colours
    "steel": (0.75, 0.75, 0.78),
    "black": (0.2, 0.2, 0.22),
    "brass": (0.8, 0.64, 0.33),
}
TEXREPEAT = {"carcass": (2.5, 2.5), "front": (2.5, 2.5), "box": (3.0, 3.0), "handle": (8.0, 8.0)}
"""Texture repeats per metre (uniform mapping on the primitives): a board's grain about 40 cm long."""


class CabinetFinish(NamedTuple):
    """A cabinet's look: the front wood, the carcass ("wood": the fronts' wood, else a `PAINTS` name),
    the handle metal, and the texture seed (each episode's grain differs)."""

    wood: str
    carcass: str
    metal: str
    seed: int


def check_finish(f: CabinetFinish) -> CabinetFinish:
    """`f`, unless a name is not one of `WOODS`, "wood" / `PAINTS`, `METALS` (ValueError naming them)."""
    if f.wood not in WOODS:
        raise ValueError(f"cabinet wood {f.wood!r} not one of {tuple(WOODS)}")
    if f.carcass != "wood" and f.carcass not in PAINTS:
        raise ValueError(f"cabinet carcass {f.carcass!r} not 'wood' or one of {tuple(PAINTS)}")
    if f.metal not in METALS:
        raise ValueError(f"cabinet handle metal {f.metal!r} not one of {tuple(METALS)}")
    return f


def draw_finish(draw) -> CabinetFinish:
    """A seeded finish (`draw`: the episode's `tasks.base.Draw`): a wood, a carcass (as wooden as the
    fronts half the time, else painted), a metal and a texture seed."""
    wood = draw.choice(tuple(WOODS))
    carcass = "wood" if draw.uniform((0.0, 1.0)) < 0.5 else draw.choice(tuple(PAINTS))
    return CabinetFinish(wood, carcass, draw.choice(tuple(METALS)), int(draw.rng.integers(1 << 16)))


def _library_materials() -> dict[str, schema.Material]:
    """The library cabinet's materials by role: its carcass (first piece), a drawer's front (the
    part's first piece), the drawer's box (its first plain piece) and the handle (brushed metal)."""
    d = catalog.load(LIBRARY_OBJECT)
    part = d.parts[0].visual
    return {"carcass": d.visual[0].material, "front": part[0].material,
            "box": next(v.material for v in part if v.material.texture is None),
            "handle": next(v.material for v in part if v.material.texture == "brushed_metal")}


def _params(m: schema.Material, **values) -> tuple:
    p = dict(m.params)
    p.update({k: tuple(float(x) for x in v) if isinstance(v, tuple) else v for k, v in values.items()})
    return tuple(sorted(p.items()))


def finish_materials(f: CabinetFinish) -> dict[str, schema.Material]:
    """The four materials of finish `f` (role -> `schema.Material`), the library's tinted."""
    check_finish(f)
    lib = _library_materials()
    color, dark = WOODS[f.wood]
    out = {role: lib[role]._replace(rgba=(*color, 1.0), seed=f.seed + k,
                                    params=_params(lib[role], color=color, dark=dark))
           for k, role in enumerate(("front", "carcass"))}
    if f.carcass != "wood":
        paint = PAINTS[f.carcass]
        out["carcass"] = schema.Material(rgba=(*paint, 1.0), specular=0.35, shininess=0.5, texture="plaster",
                                         seed=f.seed + 1, params=(("color", paint), ("roughness", 0.25)))
    box = lib["box"]  # the drawer box keeps the library's ratio to its front's colour (as `catalog.tinted`)
    tint = np.clip(np.asarray(box.rgba[:3]) * np.asarray(color) / np.asarray(lib["front"].rgba[:3]), 0, 1)
    out["box"] = box._replace(rgba=(*(float(x) for x in tint), 1.0))
    metal = METALS[f.metal]
    out["handle"] = lib["handle"]._replace(rgba=(*metal, 1.0), params=_params(lib["handle"], color=metal))
    return {k: v._replace(texrepeat=TEXREPEAT[k]) for k, v in out.items()}


def role_of(geom_name: str) -> str:
    """The finish role of a geom `cabinet.py` named (see the module docstring)."""
    if "_handle_" in geom_name:
        return "handle"
    if geom_name.endswith(("_front", "_panel")):
        return "front"
    if geom_name.endswith("_floor") or "_wall_" in geom_name:
        return "box"
    return "carcass"


class DressedCabinet(NamedTuple):
    """What `dress_cabinet` did: the finish, the material of each role, and each geom's role."""

    finish: CabinetFinish
    materials: dict
    roles: dict


def dress_cabinet(spec: mujoco.MjSpec, body: str, finish: CabinetFinish, prefix: str | None = None) -> DressedCabinet:
    """Give every geom of cabinet body `body` (its drawers' and door's too) its role's material of
    `finish`; the geoms' sizes, contact bits and groups stay as `cabinet.py` made them. Materials are
    named `<prefix>/<role>` (default prefix: the body's name)."""
    root = spec.body(body)
    if root is None:
        raise ValueError(f"the spec has no cabinet body {body!r}")
    prefix = body if prefix is None else prefix
    mats = {}
    for role, m in finish_materials(finish).items():
        name = catalog.add_material(spec, f"{prefix}/{role}", m)
        spec.material(name).texuniform = True  # primitives: the grain's scale is the same on every face
        mats[role] = name
    roles = {}
    stack = [root]
    while stack:
        b = stack.pop()
        for g in b.geoms:
            role = role_of(g.name)
            g.material = mats[role]
            g.rgba = [0.5, 0.5, 0.5, 1.0]  # MuJoCo's default: the material's colour shows
            roles[g.name] = role
        stack.extend(b.bodies)
    return DressedCabinet(finish, mats, roles)


def cabinet_words() -> tuple[str, str]:
    """(adjective, noun) a person calls the cabinet, from the library object's words: its material
    adjective and first noun, ("wooden", "cabinet")."""
    d = catalog.load(LIBRARY_OBJECT)
    material = next((a for a in d.adjectives if a in MATERIAL_WORDS), "")
    return material, d.nouns[0]


def cabinet_name() -> str:
    """"wooden cabinet": the words of `cabinet_words` joined."""
    return " ".join(w for w in cabinet_words() if w)
