"""`perturb.distractors`: more clutter on the table, and look-alikes of the task object.

A `build`-stage axis. Each scene, right after its own clutter, calls `extra_distractors(spec, keep,
named, clutter, furniture, camera=...)` with its keepout list (task objects, their paths, the robot's
lane, a door's swing, drawers), what its instruction names (`Named`), its own clutter and any cabinet;
with the axis on, the extra objects are scattered clear of every keepout (as
`tasks.library_objects.scatter` does) and in sight of the scene's camera (`place`), returned as
distractors (the episode state's `distractors`: the record's `objects` and the ground truth's
distractor boxes include them) and noted in the record.

Kinds of extra object (`SLOTS`, filled in order; one that finds no room is left out and counted):
- clutter: a library object of a category the instruction names nowhere, in its own colour;
- look_alike: the task object's library category (the object itself or another of its category),
  re-tinted in a palette colour the instruction does not name (neither the target's nor the
  reference's): "the red block" stays one block when a green one joins it. A scene whose instruction
  names its task object without a colour (or whose task object has no library category: a handle,
  a button) gets clutter in its place;
- same_colour: a library object of another category tinted the task object's palette colour (clutter
  when the task object has none).

Everything comes from the axis's own generator (a seed `draw` records, one generator per slot, so a
level's objects are the lower level's plus more): the scene's own draws stay bitwise the same.
"""

from __future__ import annotations

import functools

from typing import NamedTuple, Sequence

import numpy as np

from sim2d3d.camera.views import CAMERA_VIEWS, DEFAULT_CAMERA
from sim2d3d.library import catalog, meshes, schema
from sim2d3d.perturb.axis import BUILD, Axis
from sim2d3d.perturb.context import drawn, note
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Placed
from sim2d3d.tasks.distractors import Keepout
from sim2d3d.tasks.library_objects import colour_of, footprint, footprint_radius

CLUTTER, LOOK_ALIKE, SAME_COLOUR = "clutter", "look_alike", "same_colour"
SLOTS = {1: (CLUTTER, CLUTTER),
         2: (CLUTTER, CLUTTER, LOOK_ALIKE, CLUTTER),
         3: (CLUTTER, CLUTTER, LOOK_ALIKE, CLUTTER, LOOK_ALIKE, SAME_COLOUR, SAME_COLOUR)}
"""The extra objects each level asks for, in placing order (each level's are the lower level's plus more)."""

LEVELS = {
    1: "2 more library clutter objects (categories the instruction does not name, their own colours)",
    2: "4 more: 3 clutter and 1 look-alike of the task object (its library category re-tinted in a "
       "palette colour the instruction does not name)",
    3: "7 more: 3 clutter, 2 look-alikes and 2 objects of other categories in the task object's colour",
}

CLUTTER_OBJECTS = ("apple", "apple_green", "banana", "lemon", "orange", "carrot", "sponge", "box_tea", "mug_red",
                   "mug_white", "cup_green", "coaster_felt", "block_natural", "block_arch", "peg_square")
"""The library objects the extra clutter is drawn from (then filtered by `Named.words`)."""
SAME_COLOUR_OBJECTS = ("apple", "orange", "lemon", "mug_white", "cup_green", "coaster_felt")
"""The library objects a same-colour one is drawn from: none shaped like a block, a box or a peg (a
tinted tea box is a "yellow block" to the eye), then filtered by `Named.words`."""
MAX_HEIGHT_M = 0.11
"""No look-alike is taller [m] (nor is anything in the banks below): a tall one hides the task object
from the camera or meets the arm."""
CLEAR_ABOVE_M = 0.06
"""An extra object taller than this [m] keeps half its extra height more clear of the keepouts."""
AREA = ((0.3, 0.72), (-0.35, 0.35))
"""Where extra objects go (x, y ranges [m]): the scenes' clutter area."""
NAME = "extra_distractor{}"
"""The body name of the k-th extra object (never one a scene uses)."""
TRIES = 200
"""Spots drawn for one extra object before it is left out (as `library_objects.scatter`)."""
TEXTURE_PX = 128
"""An extra object's textures are made at most this many pixels a side (the library's are 256): it
covers a few dozen pixels of the picture, and each texture is uploaded and sampled every episode."""
REVOLVE_SEGMENTS = 24
"""An extra object's revolved meshes go round in at most this many segments (the library's 36-72):
under llvmpipe every vertex is processed on the CPU in each of a picture's passes (shadow maps,
reflections, colour, depth, segmentation) and compiled once per episode, and an extra object a few
dozen pixels wide looks the same with half of them."""


def coarse(d):
    """Library definition `d` as an extra object is built: welded where it stands (no parts), its
    textures at most `TEXTURE_PX` a side, its revolved meshes at most `REVOLVE_SEGMENTS` round, and each
    mesh collider (a convex hull) replaced by the box bounding its visual mesh (`mesh_box`)."""
    def piece(v):
        args = v.args
        if v.generator == "revolve" and int(args.get("segments", 48)) > REVOLVE_SEGMENTS:
            args = {**args, "segments": REVOLVE_SEGMENTS}
        return v._replace(args=args, material=v.material._replace(size=min(v.material.size, TEXTURE_PX)))

    visual = tuple(piece(v) for v in d.visual)
    collision = tuple(mesh_box(visual[c.of]) if c.type == "mesh" else c for c in d.collision)
    return d._replace(base="fixed", parts=(), visual=visual, collision=collision)


def mesh_box(v) -> schema.Collision:
    """A box collider bounding visual piece `v`'s mesh in the object's frame. A welded extra object's
    collider only stops the arm or a dropped item; a hull costs a mesh test every physics step the arm
    or an item is near it (a third of mj_step in close_door), a box an analytic one."""
    pts = schema.mesh_of(v).vertices @ meshes.rotation(v.euler).T + np.asarray(v.pos, float)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return schema.Collision("box", tuple(((hi - lo) / 2).tolist()), tuple(((hi + lo) / 2).tolist()), (0.0, 0.0, 0.0))


class Occluder(NamedTuple):
    """A tall thing on the table (a cabinet) as a vertical cylinder: axis (x, y), radius, height [m]."""

    x: float
    y: float
    radius: float
    height: float


def hidden(camera_xyz, point_xyz, occluders: Sequence[Occluder]) -> bool:
    """Whether the segment from the camera to `point_xyz` [m] (an object's top) passes through one of
    the `occluders`' cylinders: the camera would not see that point."""
    c, p = np.asarray(camera_xyz, float), np.asarray(point_xyz, float)
    d = p - c
    for o in occluders:
        # where the segment's table projection is within the disc: |c + t d - axis|^2 <= r^2, t in [0, 1]
        f = c[:2] - (o.x, o.y)
        a, b, cc = float(d[:2] @ d[:2]), 2.0 * float(f @ d[:2]), float(f @ f) - o.radius ** 2
        disc = b * b - 4 * a * cc
        if a <= 0 or disc < 0:
            continue
        t0, t1 = max(0.0, (-b - np.sqrt(disc)) / (2 * a)), min(1.0, (-b + np.sqrt(disc)) / (2 * a))
        if t0 <= t1 and min(c[2] + t0 * d[2], c[2] + t1 * d[2]) <= o.height:
            return True  # the segment is over the disc somewhere below the occluder's top
    return False


class Named(NamedTuple):
    """What a scene's instruction names, which the extra objects must not make ambiguous.

    look_alikes: library objects a look-alike may be (the task object's own and its category's); () when
    the instruction names the task object without a colour, or it is no library object. colour: the
    task object's palette colour ("" none): same-colour objects take it. named_colours: every colour
    word the instruction uses (look-alikes avoid them all). words: the categories and nouns its objects
    go by (the task object's, the reference's, the furniture's): clutter and same-colour objects that go
    by one of them are never added (a mug is a "cup" too).
    """

    look_alikes: tuple[str, ...] = ()
    colour: str = ""
    named_colours: tuple[str, ...] = ()
    words: tuple[str, ...] = ()

    @classmethod
    def of(cls, task_objects: Sequence[str] = (), colour: str = "", *, by_colour: bool = True,
           named_colours: Sequence[str] = (), references: Sequence[str] = (),
           categories: Sequence[str] = ()) -> "Named":
        """What an instruction names: library `task_objects` of palette `colour` (by that colour when
        `by_colour`: then look-alikes are those objects and their categories' others low enough,
        `MAX_HEIGHT_M`), the other colour words it uses, library `references` and other `categories`."""
        own = {catalog.load(o).category for o in task_objects}
        words = tuple(dict.fromkeys([w for o in (*task_objects, *references) for w in goes_by(o)] + list(categories)))
        like = ()
        if colour and by_colour:
            same = [n for n in catalog.names() if catalog.load(n).category in own and not catalog.load(n).parts]
            like = tuple(dict.fromkeys(o for o in [*task_objects, *same] if footprint(o)[2] <= MAX_HEIGHT_M))
        named = tuple(dict.fromkeys(c for c in ((colour if by_colour else ""), *named_colours) if c))
        return cls(like, colour, named, words).check()

    def check(self) -> "Named":
        """Itself, unless `colour` is not a palette one or a look-alike is not a library object (ValueError)."""
        if self.colour and self.colour not in palette.COLORS:
            raise ValueError(f"Named: colour {self.colour!r} is not a palette colour {tuple(palette.COLORS)}")
        unknown = [o for o in self.look_alikes if o not in catalog.names()]
        if unknown:
            raise ValueError(f"Named: look-alikes {unknown} are not library objects")
        return self


def draw(level: int, rng: np.random.Generator, split: str = "in") -> dict:
    """The kinds of extra object the level asks for (`SLOTS`) and the seed their generators come from."""
    return {"asked": list(SLOTS[level]), "seed": int(rng.integers(2 ** 31))}


def slot_rng(seed: int, k: int) -> np.random.Generator:
    """The generator of extra object `k` (the same whatever the level: level 3's first objects are level 1's)."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(k)]))


@functools.lru_cache(maxsize=None)
def goes_by(obj: str) -> tuple[str, ...]:
    """What library object `obj` is called: its category and its nouns (read once per process: each
    `catalog.load` lists the library's folder, and a level-3 build asks ~150 times)."""
    d = catalog.load(obj)
    return (d.category, *d.nouns)


def clutter_bank(named: Named, objects: Sequence[str] = CLUTTER_OBJECTS) -> tuple[str, ...]:
    """The `objects` that go by no word the instruction's objects go by (`Named.words`)."""
    return tuple(o for o in objects if not set(goes_by(o)) & set(named.words))


def free_colours(named: Named) -> tuple[str, ...]:
    """The palette colours the instruction names nowhere (a look-alike's)."""
    return tuple(c for c in palette.COLORS if c not in named.named_colours)


def choose(kind: str, named: Named, rng: np.random.Generator, taken: Sequence[str] = ()) -> tuple[str, str, str]:
    """(kind actually placed, library object, palette colour or "") of one slot: a look-alike (in a free
    colour no earlier look-alike has, `taken`, while one is left) or a same-colour object the scene
    cannot have becomes clutter. Three draws from `rng` whatever the kind."""
    u_obj, u_col, u_like = (float(rng.random()) for _ in range(3))
    bank, colours = clutter_bank(named), free_colours(named)
    colours = tuple(c for c in colours if c not in taken) or colours
    if kind == LOOK_ALIKE and named.look_alikes and colours:
        return LOOK_ALIKE, named.look_alikes[int(u_like * len(named.look_alikes))], colours[int(u_col * len(colours))]
    tinted = clutter_bank(named, SAME_COLOUR_OBJECTS)
    if kind == SAME_COLOUR and named.colour and tinted:
        return SAME_COLOUR, tinted[int(u_obj * len(tinted))], named.colour
    return CLUTTER, (bank[int(u_obj * len(bank))] if bank else ""), ""


def as_occluder(p: Placed) -> Occluder:
    """A placed library object as the cylinder its footprint disc and height make."""
    return Occluder(*p.xy, footprint_radius(p.shape), footprint(p.shape)[2])


def place(spec, rng: np.random.Generator, obj: str, colour: str, name: str, keep: list[Keepout], *,
          margin: float, camera_xyz, furniture: Sequence[Occluder] = (),
          items: Sequence[Occluder] = ()) -> Placed | None:
    """Library object `obj` (`colour`: a palette tint, "" its own) as `name` at a spot of `AREA` whose
    footprint disc clears every disc of `keep` by `margin` [m] (it joins `keep`), whose top the camera
    at `camera_xyz` sees past the `furniture` and the `items`, and which hides none of the items' tops;
    None when `TRIES` spots find no room (the draws are `library_objects.scatter`'s: x, y per try,
    then the yaw). It is welded where it stands (a fixed base, as push_to_target's targets): resting
    free bodies cost contacts every physics step (7 of them doubled the physics time), a static one
    touches nothing but the robot, and the keepouts keep the robot off it (`coarse`: box colliders)."""
    r, top = footprint_radius(obj), footprint(obj)[2]
    discs = np.array([(o.x, o.y, o.radius) for o in keep], dtype=np.float64).reshape(-1, 3)
    for _ in range(TRIES):
        xy = np.array([rng.uniform(*AREA[0]), rng.uniform(*AREA[1])])
        if not np.all(np.hypot(xy[0] - discs[:, 0], xy[1] - discs[:, 1]) > discs[:, 2] + r + margin):
            continue
        me = [Occluder(*xy, r, top)]
        if not hidden(camera_xyz, (*xy, top), [*furniture, *items]) and not any(
                hidden(camera_xyz, (o.x, o.y, o.height), me) for o in items):
            break
    else:
        return None
    catalog.build(spec, coarse(catalog.load(obj)), name=name, pos=(float(xy[0]), float(xy[1]), TABLE_TOP_Z),
                  yaw=float(rng.uniform(-np.pi, np.pi)), rgba=palette.rgba(colour) if colour else None)
    keep.append(Keepout(*xy, r))
    return Placed(name, obj, colour or colour_of(obj), tuple(xy.round(4).tolist()))


def extra_distractors(spec, keep: list[Keepout], named: Named, clutter: Sequence[Placed] = (),
                      furniture: Sequence[Occluder] = (), camera: str = DEFAULT_CAMERA) -> tuple[Placed, ...]:
    """The extra objects of the episode being built (`perturb.distractors`' draws) as `NAME`.format(k),
    scattered in `AREA` clear of `keep` (which they join) and in sight of `camera` (a `CAMERA_VIEWS`
    name: the scene's): none behind the scene's own `clutter` (library objects), the `furniture` (a
    cabinet) or an earlier extra one, none hiding the top of the clutter or an earlier one. () when the
    axis is off (nothing is drawn or added: the scene is bitwise the unperturbed one). Notes what was
    added in the record: each object, and how many found no room."""
    values = drawn("distractors")
    if values is None:
        return ()
    named = named.check()
    cam = CAMERA_VIEWS[camera].pos
    items = [as_occluder(p) for p in clutter if p.shape in catalog.names()]
    placed, added, no_room = [], [], 0
    for k, kind in enumerate(values["asked"]):
        rng = slot_rng(values["seed"], k)
        got, obj, colour = choose(kind, named, rng, [a["colour"] for a in added if a["kind"] == LOOK_ALIKE])
        if not obj:  # every clutter object goes by a word the instruction uses
            no_room += 1
            continue
        margin = 0.01 + 0.5 * max(0.0, footprint(obj)[2] - CLEAR_ABOVE_M)
        hit = place(spec, rng, obj, colour, NAME.format(k), keep, margin=margin, camera_xyz=cam,
                    furniture=furniture, items=items)
        if hit is None:
            no_room += 1
            continue
        placed.append(hit)
        items.append(as_occluder(hit))
        added.append({"name": hit.name, "kind": got, "object": obj, "colour": hit.color,
                      "xy_m": [round(float(v), 4) for v in hit.xy]})
    note("distractors", added=added, placed=len(added), no_room=no_room)
    return tuple(placed)


AXIS = Axis("distractors", BUILD, LEVELS, draw)
