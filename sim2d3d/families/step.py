"""How a family exposes one step of a longer task (`families.sequence`), so that a sequence task reuses
the family's own code on one shared layout instead of copying it.

A family's task builds its episode in three parts, which its own `make_episode` runs in a row and a
sequence runs once per step on one spec:

1. `roles(draw, spec) -> Roles`: draws its roles and adds its objects to the spec (the table), saying
   what its objects and its motion occupy near the table (`footprints`: the discs another step's
   must clear), its objects' discs where they start (`starts`: none may touch another), where clutter
   must stay away (`keepouts`: wider, the arm's way), what its instruction names (`named`: extra
   distractors must not look like it), its furniture (`occluders`) and the clutter that suits it
   (`clutter_objects`);
2. the clutter (the family's own call: a sequence scatters one set for all its steps);
3. `made(roles, model, data, distractors) -> Made`: after compiling, its state (with ids read from the
   model), its instruction, its affordance geoms and its instruction words.

`own_episode` runs the three for a family's own task (its clutter rule passed in).

The rest is the family's usual task interface, run on a view of the shared episode whose `state` and
`affordance_geom_ids` are the step's (`step_view`): its expert (from the live state, `replan_state`),
`skill_for`, `skill_params`, `affordance_for`, `own_objects`, `on_control_step`, its `subgoals` and
its `evaluate` (the done-predicate: `success`, and a `measure` for partial credit). Each family also
names the bodies its roles add (`role_bodies`: two steps of one sequence must not share one). A family
that reads its bodies through `Task.body(role)` (`renames_bodies`: pick_place, pick_up) may be a later
step whose roles' bodies an earlier step's already use: that step's bodies are then named
`<role><k>` (`item2`, `reference2`; `step_bodies`).
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, Mapping, NamedTuple, Sequence

import mujoco

from sim2d3d.paths import assets_dir
from sim2d3d.perturb.distractors import Named, Occluder
from sim2d3d.tasks.base import Episode, TaskState
from sim2d3d.tasks.distractors import Keepout

HAND_HALF_WIDTH_M = 0.05
"""The gripper's half width across its motion near the table [m] (a push, a drawer's handle pulled or pushed)."""
STEP_GAP_M = 0.02
"""Two steps' footprints, and two objects where they start, keep at least this gap [m]."""


class Roles(NamedTuple):
    """What a step put in the spec before the clutter: its footprints (the discs its objects stand on and
    its motion sweeps near the table, e.g. an item carried to its goal, a drawer's travel: another step's
    footprints must clear them), its objects' discs where they start (no two of them may touch), its
    keepouts (every disc the clutter keeps out of), what its
    instruction names, its furniture as occluders, the library clutter that suits it, and `draft`: what its
    own `made` reads (family-specific)."""

    footprints: tuple[Keepout, ...]
    starts: tuple[Keepout, ...]
    keepouts: tuple[Keepout, ...]
    named: Named
    occluders: tuple[Occluder, ...]
    clutter_objects: tuple[str, ...]
    draft: Any


class Made(NamedTuple):
    """A step's part of the compiled episode: its state (distractors included), instruction, affordance
    geoms (its ground-truth box) and instruction words."""

    state: TaskState
    instruction: str
    affordance_geom_ids: tuple[int, ...]
    attributes: Mapping[str, str]


def own_episode(task, draw, seed: int, robot_kind: str, robot_path: str | None,
                scatter: Callable[[mujoco.MjSpec, Roles], tuple]) -> Episode:
    """A family task's own episode, built from its step parts: the table, its `roles`, its clutter
    (`scatter(spec, roles)`: the family's own rule), compiled, then its `made`."""
    spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
    roles = task.roles(draw, spec)
    distractors = scatter(spec, roles)
    model, data, robot = task.compose(spec, draw.rng, robot_kind, robot_path)
    made = task.made(roles, model, data, distractors)
    return task.episode(seed, model, data, robot, instruction=made.instruction,
                        affordance_geom_ids=made.affordance_geom_ids, attributes=made.attributes, state=made.state)


def step_view(episode: Episode, state: TaskState, affordance_geom_ids: Sequence[int]) -> Episode:
    """The shared episode as one step's task sees it: the same model and data, the step's state and affordance."""
    return dataclasses.replace(episode, state=state, affordance_geom_ids=tuple(affordance_geom_ids))


def merge_named(parts: Sequence[Named]) -> Named:
    """What several steps' instructions name together: every look-alike, colour word and noun of each
    (the first step's task-object colour as the colour same-colour extras avoid)."""
    colour = next((p.colour for p in parts if p.colour), "")
    return Named(tuple(dict.fromkeys(o for p in parts for o in p.look_alikes)), colour,
                 tuple(dict.fromkeys(c for p in parts for c in (p.colour, *p.named_colours) if c)),
                 tuple(dict.fromkeys(w for p in parts for w in p.words))).check()


def clear_of(footprints: Sequence[Keepout], keepouts: Sequence[Keepout], margin_m: float = 0.0) -> bool:
    """Every footprint disc clears every keepout disc by `margin_m` [m]."""
    return all(((f.x - k.x) ** 2 + (f.y - k.y) ** 2) ** 0.5 > f.radius + k.radius + margin_m
               for f in footprints for k in keepouts)


def step_bodies(families: Sequence[Any]) -> tuple[dict[str, str], ...]:
    """Each step's role -> body name for the step family classes `families` in order: a role's own name,
    but a later step's (`<role><k>`, k its 1-based number) whose family `renames_bodies` and whose roles
    an earlier step already uses. ValueError naming the bodies two steps would share otherwise."""
    used: set[str] = set()
    out = []
    for k, fam in enumerate(families, 1):
        roles = tuple(fam.role_bodies)
        names = {r: r for r in roles}
        if used & set(roles) and getattr(fam, "renames_bodies", False):
            names = {r: f"{r}{k}" for r in roles}
        shared = sorted(used & set(names.values()))
        if shared:
            raise ValueError(f"steps: {[f.family for f in families]} share the bodies {shared}: two steps of one "
                             "sequence need families with distinct roles (item / reference, panel, cabinet), or a "
                             "later one whose family renames its bodies (pick_place, pick_up)")
        used |= set(names.values())
        out.append(names)
    return tuple(out)
