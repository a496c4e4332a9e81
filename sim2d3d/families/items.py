"""What the families share about the item they move: its words in an instruction, its library grasp,
and the clutter scattered around it (library distractors, then the perturbation's extra ones)."""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.tasks import palette
from sim2d3d.tasks.distractors import Keepout
from sim2d3d.tasks.library_objects import FootBox, colour_of, describe, foot_box, scatter_clutter


def words(obj: str, colour: str = "") -> str:
    """What a person calls `obj` (`describe`), without a colour word its noun repeats ("orange", not
    "orange orange")."""
    w = describe(obj, colour).split()
    return " ".join(w[1:]) if len(w) > 1 and w[0] == w[-1] else " ".join(w)


class Grip(NamedTuple):
    """An item's library grasp: the closing axis's angle in its frame [rad], the grasp point (x, y) in
    its frame [m], its height above the bottom [m]; and its footprint box."""

    angle: float
    point: np.ndarray
    at_m: float
    box: FootBox


def grip_of(item: str) -> Grip:
    """The library grasp and footprint of `item` (ValueError for an object without a grasp)."""
    g = catalog.load(item).grasp
    if g is None:
        raise ValueError(f"{item!r} has no library grasp")
    return Grip(float(np.arctan2(g.axis[1], g.axis[0])), np.asarray(g.point[:2], float), float(g.point[2]),
                foot_box(item))


def unlike(objects: Sequence[str], item: str, item_colour: str = "") -> list[str]:
    """The library `objects` (in their own colours) a person would not call what the item is called
    (`words`): clutter that leaves the instruction's item unambiguous."""
    said = words(item, item_colour)
    return [o for o in objects if words(o) != said]


def clutter(spec, rng, objects: Sequence[str], n: int, keep, item: str, item_colour: str, camera: str,
            references: Sequence[str] = (), reference_colours: Sequence[str] = ()) -> tuple:
    """The scene's distractors: `n` of library `objects` outside the keepouts, then the extra ones the
    perturbation adds (none look like the named item or references)."""
    distractors = scatter_clutter(spec, rng, objects, n, keep)
    named = named_item(item, item_colour, references, reference_colours)
    return distractors + extra_distractors(spec, keep, named, distractors, camera=camera)


def named_item(item: str, item_colour: str = "", references: Sequence[str] = (),
               reference_colours: Sequence[str] = ()) -> Named:
    """What an instruction naming the item (not by its colour) and its references names: the extra
    distractors none may look like."""
    own = item_colour or colour_of(item)
    return Named.of([item], own if own in palette.COLORS else "", by_colour=False, references=list(references),
                    named_colours=list(reference_colours))


def role_clutter(spec, rng, roles, n: int, camera: str) -> tuple:
    """An item step's own clutter (pick_place, push_to, pick_up: `roles.draft` names the item and, but
    for pick_up, the reference): `clutter` of its roles' clutter objects outside their keepouts."""
    s = roles.draft
    refs = [s.reference] if hasattr(s, "reference") else []
    colours = [s.reference_colour or colour_of(s.reference)] if refs else []
    return clutter(spec, rng, roles.clutter_objects, n, list(roles.keepouts), s.item, s.item_colour, camera, refs,
                   colours)


def item_and_reference(s, foot, item_radius_m: float) -> tuple:
    """(what the instruction names, the discs where they start) of an item step's draft `s` whose item's
    footprint disc is at `foot` with radius `item_radius_m` [m] and whose reference is `s.reference`."""
    named = named_item(s.item, s.item_colour, [s.reference], [s.reference_colour or colour_of(s.reference)])
    return named, (Keepout(*foot, item_radius_m), Keepout(*s.reference_xy, s.reference_radius))
