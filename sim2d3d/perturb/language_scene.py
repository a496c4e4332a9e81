"""What an episode's instruction names, read from the scene: the words of each thing and where it is.

`slots_of` recognises the instruction against the scene's template (the scene's own words for each
field); `referents` turns the bank's things into `Referent`s: their adjectives and noun as the
instruction says them, their library object (for synonyms) and their scene object (for positions).
`relations` says which referring expressions by position are true of a scene object and unambiguous:
leftmost / rightmost in the episode's camera image, nearest / farthest from the robot's base.
"""

from __future__ import annotations

import re
import string
from typing import Mapping, NamedTuple

import mujoco
import numpy as np

from sim2d3d.camera import camera_pose
from sim2d3d.camera.mujoco_camera import camera_fovy
from sim2d3d.library import catalog
from sim2d3d.perturb.language_bank import Bank, Frame, Thing, library_entry, noun_categories
from sim2d3d.tasks.library_objects import COLOUR_WORDS

IMAGE_MARGIN = 0.06
"""An object is "on the left" only when its centre is left of every other object of its category by at
least this fraction of the image height (along the image x axis)."""
ROBOT_MARGIN_M = 0.05
"""An object is "nearest the robot" only when it is nearer than every other of its category by this [m]."""


class Referent(NamedTuple):
    """A thing of the instruction as the scene has it: the words before its noun (`adjectives`, in
    order), its noun, its colour words, its library object ("" when none), its category and its scene
    object (None when the scene lists none for it)."""

    key: str
    thing: Thing
    adjectives: tuple[str, ...]
    noun: str
    colours: tuple[str, ...]
    library: str
    category: str
    scene_object: object | None


def slots_of(template: str, instruction: str) -> dict[str, str] | None:
    """{field: text} when `instruction` is `template` with its fields filled in, else None."""
    pattern, seen, pos = "", set(), 0
    for literal, field, _, _ in string.Formatter().parse(template):
        pattern += re.escape(literal)
        if field is not None:
            pattern += f"(?P={field})" if field in seen else f"(?P<{field}>.+?)"
            seen.add(field)
    found = re.fullmatch(pattern, instruction)
    return None if found is None else found.groupdict()


def library_object(path: str, task, episode) -> str:
    """The library object named by a bank path: "state.<field>[.<key>]", "config.<field>" or a name."""
    if not path or "." not in path:
        return path
    head, *rest = path.split(".")
    value = {"state": episode.state, "config": task.config}[head]
    for part in rest:
        value = (value[part] if isinstance(value, Mapping) else value[int(part)] if isinstance(value, tuple)
                 else getattr(value, part))
    if value not in catalog.names():
        raise ValueError(f"perturb.language: {path} of {task.name} is {value!r}, not a library object")
    return str(value)


def catalog_unambiguous(noun: str, category: str) -> bool:
    """True when every library object that `noun` names is of `category` ("cup" names mugs too)."""
    return noun_categories().get(noun, frozenset()) <= {category}


def _split_words(text: str, nouns) -> tuple[tuple[str, ...], str]:
    """(adjectives, noun) of a noun phrase: the noun is its longest ending that is one of `nouns`."""
    words = text.split()
    for k in range(len(words)):
        tail = " ".join(words[k:])
        if tail in nouns:
            return tuple(words[:k]), tail
    raise ValueError(f"perturb.language: {text!r} ends in none of the nouns {sorted(nouns)}")


def referents(task, episode, frame: Frame, slots: Mapping[str, str], objects) -> dict[str, Referent]:
    """Each thing of `frame` as this episode has it (`objects`: the task's scene objects)."""
    out = {}
    for key, thing in frame.things.items():
        obj = library_object(thing.library, task, episode)
        category = library_entry(obj).category if obj else thing.category
        nouns = set(library_entry(obj).nouns) if obj else {category, *thing.words.inside, *thing.words.held_out}
        adjectives, noun = _split_words(thing.phrase.format(**slots), nouns)
        if obj:  # "ceramic bowl": its "ceramic" stays when another noun replaces it
            adjectives += tuple(w for w in noun.split()[:-1] if w in library_entry(obj).adjectives)
        if thing.name:
            found = [o for o in objects if o.name == thing.name]
        else:
            found = [o for o in objects if o.role == thing.role and o.category == category]
        out[key] = Referent(key, thing, adjectives, noun, tuple(a for a in adjectives if a in COLOUR_WORDS), obj,
                            category, found[0] if len(found) == 1 else None)
    return out


def synonyms(ref: Referent, split: str, bank: Bank) -> tuple[str, ...]:
    """The nouns `split` may call `ref` by, its own first: the library's (those that name no object of
    another category and have no word of `ref.thing.avoid`), the in-domain ones without `bank.heldout_nouns`; "out": only held-out ones
    (its own noun when it has none)."""
    if ref.library:
        pool = [n for n in library_entry(ref.library).nouns if n != ref.noun and catalog_unambiguous(n, ref.category)
                and not set(n.split()) & set(ref.thing.avoid)]
        inside = [n for n in pool if n not in bank.heldout_nouns]
        held = [n for n in pool if n in bank.heldout_nouns]
    else:
        inside, held = [n for n in ref.thing.words.inside if n != ref.noun], list(ref.thing.words.held_out)
    if split == "out":
        return tuple(held) or (ref.noun,)
    return (ref.noun, *inside)


def centre_world(model: mujoco.MjModel, data: mujoco.MjData, geom_ids) -> np.ndarray:
    """The centre [m] (world) of the box around the geoms' bounding boxes, as they are now."""
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    pts = [data.geom_xpos[g] + (model.geom_aabb[g, :3] + corners * model.geom_aabb[g, 3:])
           @ data.geom_xmat[g].reshape(3, 3).T for g in geom_ids]
    pts = np.vstack(pts)
    return (pts.min(0) + pts.max(0)) / 2


def image_x(episode, points_world: np.ndarray) -> np.ndarray:
    """Where world points are along the camera image's x axis, in image heights from the optical axis
    (positive: right); NaN behind the camera."""
    T = camera_pose(episode.model, episode.data, episode.camera)
    cam = (np.asarray(points_world, float) - T[:3, 3]) @ T[:3, :3]
    half = np.tan(np.deg2rad(camera_fovy(episode.model, episode.camera)) / 2)
    return np.where(cam[:, 2] > 0, cam[:, 0] / np.where(cam[:, 2] > 0, cam[:, 2], 1.0) / (2 * half), np.nan)


def robot_distance_m(episode, points_world: np.ndarray) -> np.ndarray:
    """Horizontal distance [m] of world points from the robot's base (its root body)."""
    base = episode.data.xpos[episode.model.body(episode.robot.root_body).id]
    return np.hypot(*(np.asarray(points_world, float)[:, :2] - base[:2]).T)


def relations(episode, target, objects) -> dict[str, float]:
    """{relation: margin} of the relations (RELATIONS) true of scene object `target` among the other
    objects of its category by at least IMAGE_MARGIN (image heights: left, right) or ROBOT_MARGIN_M
    ([m]: near, far); {} when it has no other of its category."""
    peers = [o for o in objects if o.category == target.category and o.name != target.name]
    if not peers:
        return {}
    m, d = episode.model, episode.data
    pts = np.array([centre_world(m, d, o.geom_ids) for o in (target, *peers)])
    out = {}
    for (lo, hi), values, margin in ((("left", "right"), image_x(episode, pts), IMAGE_MARGIN),
                                     (("near", "far"), robot_distance_m(episode, pts), ROBOT_MARGIN_M)):
        if not np.all(np.isfinite(values)):
            continue
        below, above = float(np.min(values[1:]) - values[0]), float(values[0] - np.max(values[1:]))
        if below >= margin:
            out[lo] = round(below, 4)
        if above >= margin:
            out[hi] = round(above, 4)
    return out


def has_position_word(ref: Referent, bank: Bank) -> bool:
    """True when the scene's own words already place the thing ("the left red button", "top drawer")."""
    return any(a in bank.position_words for a in ref.adjectives)

