"""The objects a scene shows, declared as data: name, category noun, role and the geoms drawing it.

A task lists them in `Task.scene_objects(episode)`; the record's `objects` gives each one in view its
visible box and pixel count (`sim2d3d.tasks.visible`), so a model's grounding can be scored and
checked. Categories are plain nouns a person would use (`CATEGORIES`); roles say what the object is
to the task (`ROLES`).
"""

from __future__ import annotations

from typing import Iterable, NamedTuple, Sequence

import mujoco

from sim2d3d.library import catalog

CATEGORIES = (
    "block", "bowl", "plate", "mug", "cup", "towel", "stain", "cabinet", "drawer", "door", "handle", "button",
    "button panel", "peg", "board", "ball", "cylinder", "can", "box", "carrot", "corn", "banana", "apple", "lemon",
    "orange", "bottle", "sponge", "basket", "tray", "toy", "mark", "table", "object",
    "mat", "coaster", "tap", "lever", "knob", "lid",
)
"""The category nouns a scene object may have: today's scenes' and every object library category
(`sim2d3d.library`, its parts' included; a test keeps them in step). "object": a task that declares
none of its own."""

ROLES = ("task_object", "reference", "distractor", "furniture")
"""task_object: what the instruction acts on (every step's); reference: what it names as a place or a
goal (the bowl, the target mark); distractor: clutter and look-alikes; furniture: what holds the rest."""

SHAPE_CATEGORY = {"box": "block", "cylinder": "cylinder", "sphere": "ball", "disc": "mark"}
"""The category of a `tasks.base.Placed` object by its shape."""


class SceneObject(NamedTuple):
    """One object of a scene: its name (unique in the scene), category noun, role and geom ids."""

    name: str
    category: str
    role: str
    geom_ids: tuple[int, ...]


def scene_object(name: str, category: str, role: str, geom_ids: Iterable[int]) -> SceneObject:
    """A checked `SceneObject`: category in `CATEGORIES`, role in `ROLES`, at least one geom (ids sorted, unique)."""
    if not (isinstance(name, str) and name):
        raise ValueError(f"scene object name must be a non-empty string, got {name!r}")
    if category not in CATEGORIES:
        raise ValueError(f"scene object {name!r}: category {category!r} not one of {CATEGORIES}")
    if role not in ROLES:
        raise ValueError(f"scene object {name!r}: role {role!r} not one of {ROLES}")
    ids = tuple(sorted({int(g) for g in geom_ids}))
    if not ids or ids[0] < 0:
        raise ValueError(f"scene object {name!r}: needs geom ids >= 0, got {ids}")
    return SceneObject(name, category, role, ids)


def drawn_geoms(model: mujoco.MjModel, *bodies: str, subtree: bool = True) -> tuple[int, ...]:
    """The geoms of the named bodies (with `subtree`, of their descendants too: a cabinet's drawers)."""
    roots = {model.body(b).id for b in bodies}
    keep = set(roots)
    if subtree:
        for b in range(model.nbody):  # parents come before children in MuJoCo's body order
            if int(model.body_parentid[b]) in keep and b != 0:
                keep.add(b)
    return tuple(g for g in range(model.ngeom) if int(model.geom_bodyid[g]) in keep)


def named_geoms(model: mujoco.MjModel, *names: str) -> tuple[int, ...]:
    """The ids of the named geoms that exist (a name the build did not add is skipped)."""
    ids = (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) for n in names)
    return tuple(int(i) for i in ids if i >= 0)


def prefixed_geoms(model: mujoco.MjModel, prefix: str) -> tuple[int, ...]:
    """The geoms whose name starts with `prefix` (e.g. the stain's cells)."""
    return tuple(g for g in range(model.ngeom) if (model.geom(g).name or "").startswith(prefix))


def placed_category(shape: str) -> str:
    """The category of a placed object's `shape`: a primitive's (`SHAPE_CATEGORY`), a library object's
    own (its name is the shape of a library object a scene placed), else "object"."""
    if shape in SHAPE_CATEGORY:
        return SHAPE_CATEGORY[shape]
    return catalog.load(shape).category if shape in catalog.names() else "object"


def placed_objects(model: mujoco.MjModel, placed: Sequence, role: str = "distractor") -> tuple[SceneObject, ...]:
    """`tasks.base.Placed` objects (distractors, decoys) as scene objects: their body's geoms, else
    the geom of their name; the category from their shape (`placed_category`)."""
    out = []
    for p in placed:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, p.name) >= 0:
            ids = drawn_geoms(model, p.name)
        else:
            ids = named_geoms(model, p.name)
        if ids:
            out.append(scene_object(p.name, placed_category(p.shape), role, ids))
    return tuple(out)


def built_object(model: mujoco.MjModel, built, role: str, name: str | None = None) -> SceneObject:
    """A library object a scene built (`sim2d3d.library.catalog.BuiltObject`) as a scene object: its
    category and every geom of it (its parts' too); `name` defaults to its body's."""
    return scene_object(name or built.name, built.category, role, built.geom_ids(model))


def check_scene_objects(objects: Sequence[SceneObject]) -> tuple[SceneObject, ...]:
    """`objects` as a tuple, unless two share a name or none is a task object (ValueError)."""
    objects = tuple(objects)
    names = [o.name for o in objects]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"scene objects share names: {dup}")
    if not any(o.role == "task_object" for o in objects):
        raise ValueError(f"no task object among the scene objects {names}")
    return objects


TABLE_MATERIALS = ("studio_leg_wood",)
"""Materials of the table's parts a render style adds outside the table body (`render.style=studio`:
its legs and apron, `sim2d3d.library.look`)."""


def material_geoms(model: mujoco.MjModel, *materials: str) -> tuple[int, ...]:
    """The geoms drawn with one of the named materials (names the model lacks are skipped)."""
    ids = {mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_MATERIAL, n) for n in materials} - {-1}
    return tuple(g for g in range(model.ngeom) if int(model.geom_matid[g]) in ids)


def common_objects(episode) -> tuple[SceneObject, ...]:
    """What every scene shows besides its own objects: the table (its body, when the scene has one, and
    the parts a render style adds, `TABLE_MATERIALS`) and the episode's distractors."""
    m = episode.model
    table = ()
    if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "table") >= 0:
        ids = drawn_geoms(m, "table") + material_geoms(m, *TABLE_MATERIALS)
        table = (scene_object("table", "table", "furniture", ids),)
    return (*table, *placed_objects(m, episode.state.distractors))
