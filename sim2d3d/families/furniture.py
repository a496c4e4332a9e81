"""The articulated furniture the open / close family acts on, built per seed from the object library:
a drawer unit (the library's `cabinet_drawers` words and materials on `tasks.cabinet`'s proven
carcass, slides and bar handles: 2-3 drawers stacked or side by side) or a cupboard with one hinged
door (the library's `cabinet_door`, `tasks.cupboard`). `build_unit` adds one to a spec and says, per
moving part, what the family needs: its place word, joint, handle geoms and where its bar handle is
at any opening (`Unit.handle_path`: the bar-axis path a pull or a push follows).

Frames as in `tasks.cabinet`: the unit's front faces `CabinetSpec.normal`; a drawer's opening is its
slide [m] along that normal, a door's its hinge angle [rad] (0 closed, opening towards the robot).
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Occluder
from sim2d3d.tasks.base import TABLE_TOP_Z
from sim2d3d.tasks.cabinet import CabinetSpec, DrawerSlot, HandleSpec, add_carcass, add_drawer, draw_handle
from sim2d3d.tasks.cabinet_look import PAINTS, CabinetFinish, dress_cabinet, draw_finish
from sim2d3d.tasks.cupboard import (CARCASS_FINISHES, DOOR_FINISHES, HANDLE_FINISHES, CupboardLook, add_cupboard,
                                    library_words)
from sim2d3d.tasks.distractors import Keepout, segment_keepouts

PARTS = ("drawer", "door")
"""What moves: a drawer of a drawer unit, or a cupboard's door."""
DRAWER_UNIT = "cabinet_drawers"
"""The library object whose nouns name a drawer unit (its materials dress it, `tasks.cabinet_look`)."""
DOOR_UNIT = "cabinet_door"
"""The library object whose nouns name the cupboard (`tasks.cupboard.LIBRARY_OBJECT`)."""
LAYOUTS = {  # name -> drawer place words, in slot order (bottom-up for stacks, local -x to +x for rows)
    "stack2": ("bottom", "top"),
    "stack3": ("bottom", "middle", "top"),
    "row2": ("right", "left"),  # facing the unit, its local -x side is on the right
}
"""The drawer layouts and the place word of each drawer (how a person tells them apart)."""


class Unit(NamedTuple):
    """What `build_unit` built: the part kind, its place words (drawers; ("",) a door), their joints
    and their handle geoms (names), the colliders a grasp touches, the unit's words ("oak dresser"),
    its look (a drawer unit's `CabinetFinish`, a cupboard's `CupboardLook`), the cabinet spec, each part's bar-axis top with the part closed (world [m]; a drawer's), a door's
    hinge (world [m]) and bar-axis middle in the door frame [m], the handle, and the clutter's keepouts
    and the unit as an occluder."""

    part: str
    places: tuple[str, ...]
    joints: tuple[str, ...]
    handle_geoms: tuple[tuple[str, ...], ...]
    handle_colliders: tuple[tuple[str, ...], ...]
    words: str
    look: CabinetFinish | CupboardLook
    cabinet: CabinetSpec
    bar_top_closed: tuple[np.ndarray, ...]
    hinge_world: np.ndarray | None
    handle_in_door: np.ndarray | None
    handle: HandleSpec
    keepouts: tuple[Keepout, ...]
    occluder: Occluder

    def handle_path(self, k: int, grasp_below_top_m: float, from_q: float, to_q: float,
                    step_rad: float) -> tuple[np.ndarray, np.ndarray]:
        """Part `k`'s bar-axis points at the grasp height (`grasp_below_top_m` below the bar's top) as
        its joint goes from `from_q` to `to_q` ([m] or [rad]), and the front's outward normal there
        (the facing a pull or a push takes): a line along the rails, an arc about the hinge sampled
        every `step_rad`."""
        n = self.cabinet.normal
        if self.part == "drawer":
            start = self.bar_top_closed[k] - np.array([0.0, 0.0, grasp_below_top_m])
            return np.vstack([start + from_q * n, start + to_q * n]), np.vstack([n, n])
        hx, hy, hz = self.handle_in_door
        z = TABLE_TOP_Z + self.cabinet.plinth + hz + self.handle.length / 2 - grasp_below_top_m
        m = max(2, int(np.ceil(abs(to_q - from_q) / step_rad)) + 1)
        ang = -self.cabinet.front_yaw_rad + np.linspace(from_q, to_q, m)
        r, phi = float(np.hypot(hx, hy)), float(np.arctan2(hy, hx))
        path = np.column_stack([self.hinge_world[0] + r * np.cos(ang + phi),
                                self.hinge_world[1] + r * np.sin(ang + phi), np.full(m, z)])
        return path, np.column_stack([-np.sin(ang), np.cos(ang), np.zeros(m)])


def unit_nouns() -> tuple[str, ...]:
    """The library's nouns for a drawer unit ("cabinet", "chest of drawers", "dresser", ...)."""
    return catalog.load(DRAWER_UNIT).nouns


def _footprint(cab: CabinetSpec) -> tuple[np.ndarray, float]:
    centre = cab.to_world([0, -cab.depth / 2, 0])[:2]
    return centre, float(np.hypot(cab.width, cab.depth)) / 2


def build_drawers(spec: mujoco.MjSpec, draw, c, layout: str, travel_m: float) -> Unit:
    """A drawer unit of `layout` with the sizes and pose of config `c` (an `OpenCloseConfig`), dressed
    in a seeded library finish and named by its carcass' paint or wood and a library noun."""
    names = LAYOUTS[layout]
    dh = draw.uniform(getattr(c, f"{layout}_drawer_height"))
    plinth = draw.uniform(c.plinth)
    row = layout.startswith("row")
    width = draw.uniform(c.row_width if row else c.stack_width)
    cab = CabinetSpec(pos_xy=(draw.uniform(c.front_x), draw.uniform(c.front_y)), front_yaw_rad=draw.uniform(c.front_yaw),
                      width=width, depth=draw.uniform(c.depth), height=plinth + dh * (1 if row else len(names)) + 0.012,
                      plinth=plinth)
    handle = draw_handle(draw, c.drawer_handle_length, c.handle_radius, c.handle_standoff)
    finish = draw_finish(draw)
    words = f"{finish.carcass if finish.carcass in PAINTS else finish.wood} {draw.choice(unit_nouns())}"
    inner_w = width - 2 * 0.012
    if row:
        w = inner_w / len(names)
        slots = [DrawerSlot(-inner_w / 2 + w * (k + 0.5), plinth, w, dh) for k in range(len(names))]
    else:
        slots = [DrawerSlot(0.0, plinth + k * dh, inner_w, dh) for k in range(len(names))]
    body = add_carcass(spec, cab)
    drawers = [add_drawer(body, cab, s, handle, f"drawer_{n}", travel_m) for n, s in zip(names, slots)]
    dress_cabinet(spec, "cabinet", finish)
    tops = tuple(cab.to_world([s.x, handle.standoff, s.z + s.height / 2 + handle.length / 2]) for s in slots)
    centre, radius = _footprint(cab)
    n = cab.normal
    keep = [Keepout(*centre, radius + 0.03)]
    for top in tops:  # the way out of every drawer, where the arm reaches in
        keep += segment_keepouts(top[:2], top[:2] + (travel_m + 0.17) * n[:2], 0.13)
    handles = tuple(tuple(d["handle_geoms"]) for d in drawers)
    return Unit("drawer", names, tuple(d["joint"] for d in drawers), handles, handles, words, finish, cab, tops, None, None,
                handle, tuple(keep), Occluder(*centre, radius, cab.height))


def build_door(spec: mujoco.MjSpec, draw, c) -> Unit:
    """A cupboard with a hinged door, the sizes and pose of config `c`, in seeded library finishes and
    named as `CupboardLook.words` ("white cupboard")."""
    pos_xy, yaw = (draw.uniform(c.front_x), draw.uniform(c.front_y)), draw.uniform(c.front_yaw)
    width, depth, height, plinth = (draw.uniform(r) for r in (c.door_width, c.depth, c.door_height, c.plinth))
    carcass, door_finish = draw.choice(CARCASS_FINISHES), draw.choice(DOOR_FINISHES)
    cab = CabinetSpec(pos_xy=pos_xy, front_yaw_rad=yaw, width=width, depth=depth, height=height, plinth=plinth,
                      carcass_rgba=(*carcass.color, 1.0), front_rgba=(*door_finish.color, 1.0))
    length, radius, standoff = (draw.uniform(r) for r in (c.door_handle_length, c.handle_radius, c.handle_standoff))
    handle_finish = draw.choice(HANDLE_FINISHES)
    handle = HandleSpec(length=length, radius=radius, standoff=standoff, rgba=(*handle_finish.color, 1.0))
    look = CupboardLook(carcass, door_finish, handle_finish, draw.choice(library_words()[0]))
    cup = add_cupboard(spec, cab, handle, draw.uniform(c.handle_inset), np.radians(c.max_angle_deg), look)
    centre, r = _footprint(cab)
    reach = float(np.hypot(*cup.handle_in_door[:2]))
    keep = (Keepout(*centre, r + 0.03), Keepout(*cup.hinge_world[:2], reach + 0.12))  # the door's swing
    return Unit("door", ("",), (cup.joint,), (tuple(cup.handle_geoms),), (tuple(cup.handle_colliders),), look.words,
                look, cab, (), cup.hinge_world, cup.handle_in_door, handle, keep, Occluder(*centre, r, cab.height))
