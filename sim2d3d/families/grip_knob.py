"""What the turn and slide families share: a part's upright grip knob (the part's last collider, a
cylinder the turn skill's fingers close round from above), the clutter that must not move and their
task's frame (`KnobPartTask`).

`knob_of` reads the knob in a compiled model; `scatter_around` puts the clutter on the table, `clutter_of`
reads its free joints at the start, and `Clutter.moved_m` how far the farthest has gone since (the robot
is fixed: every free body is clutter).
"""

from __future__ import annotations

from typing import Any, Callable, NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.families.step import own_episode
from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.tasks.base import Episode, Outcome, Task
from sim2d3d.tasks.library_objects import drawn_geom_ids, scatter_clutter
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, robot_touches_geoms, tcp_near_geoms


def knob_part(obj: str, joint_type: str, axis: int):
    """The one part of library object `obj` on a `joint_type` joint along world `axis` (0 x, 2 z) of its
    frame whose last collider is a cylinder (its grip knob); ValueError naming what is missing."""
    d = catalog.load(obj)
    found = [p for p in d.parts if p.joint.type == joint_type and abs(abs(p.joint.axis[axis]) - 1.0) < 1e-6]
    if len(found) != 1 or found[0].collision[-1].type != "cylinder":
        where = {"hinge": "a vertical hinge", "slide": "a horizontal slide"}[joint_type]
        raise ValueError(f"{obj!r} has no single part on {where} ending in a cylinder knob")
    return found[0]


class GripKnob(NamedTuple):
    """A part's knob in a compiled model: its collider, its drawn geoms (those on its axis), where its
    axis is (x, y) and its top [m] (world) when read, and its body's joint qpos address and value then."""

    collider: int
    drawn: tuple
    axis_xy: np.ndarray
    top_z: float
    qpos_adr: int
    q: float


def knob_of(model: mujoco.MjModel, data: mujoco.MjData, body: str, joint: str) -> GripKnob:
    """The `GripKnob` of part `body` (its last collider) on `joint`, as it is in `data`."""
    mujoco.mj_kinematics(model, data)
    b = model.body(body).id
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == b]
    knob = [g for g in geoms if model.geom_contype[g]][-1]
    axis = data.geom_xpos[knob, :2].copy()
    drawn = tuple(g for g in geoms if not model.geom_contype[g]
                  and np.hypot(*(data.geom_xpos[g, :2] - axis)) < model.geom_size[knob, 0])
    adr = int(model.joint(joint).qposadr[0])
    return GripKnob(knob, drawn, axis, float(data.geom_xpos[knob, 2] + model.geom_size[knob, 1]), adr,
                    float(data.qpos[adr]))


class KnobDraft(NamedTuple):
    """What a turn or slide step's `roles` drew for its `made` (`families.step`): the object's words, its
    built part (the lever, the lid), the categories its instruction names, and (slide) the part's
    opening at the start [m] and the rail's unit direction (x, y) (world, the lid's opening way)."""

    words: str
    part: Any
    categories: tuple
    start_q: float = 0.0
    rail_xy: Any = None


class Clutter(NamedTuple):
    """The free bodies' qpos addresses and their start (x, y) [m]."""

    qpos_adr: np.ndarray
    start_xy: np.ndarray

    def moved_m(self, data: mujoco.MjData) -> float:
        """The largest distance [m] any of them is from where it started (0 without clutter)."""
        if not len(self.qpos_adr):
            return 0.0
        now = np.array([data.qpos[a:a + 2] for a in self.qpos_adr], float)
        return float(np.max(np.hypot(*(now - self.start_xy).T)))


def clutter_of(model: mujoco.MjModel, data: mujoco.MjData, placed: Sequence | None = None) -> Clutter:
    """The free bodies' places now: those of `placed` (the distractors, `Placed`: a sequence's other
    steps' objects are no clutter), or, without it, every free body's (the robot is fixed to the table)."""
    names = None if placed is None else {p.name for p in placed}
    adr = [int(model.jnt_qposadr[j]) for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
           and (names is None or model.body(int(model.jnt_bodyid[j])).name in names)]
    return Clutter(np.array(adr, int), np.array([data.qpos[a:a + 2] for a in adr], float).reshape(-1, 2))


def scatter_around(spec, draw, config, keep: list, categories: list, camera: str) -> tuple:
    """The scene's clutter: `config.n_distractors` of its `distractor_objects` outside the keepouts, then
    the perturbation's extra ones (none of the named `categories`)."""
    distractors = scatter_clutter(spec, draw.rng, config.distractor_objects, config.n_distractors, keep)
    return distractors + extra_distractors(spec, keep, Named.of(categories=categories), distractors, camera=camera)


def knob_subgoals(moved_half: str, moved: str) -> tuple[Subgoal, ...]:
    """A knob task's subgoals in order: reached (the knob), knob_grasped, `moved_half` (progress >= 0.5)
    and `moved` (progress >= 1)."""
    return (Subgoal("reached", lambda t, ep: tcp_near_geoms(ep, ep.affordance_geom_ids)),
            Subgoal("knob_grasped", lambda t, ep: robot_touches_geoms(ep, [t.grip_knob(ep).collider])),
            Subgoal(moved_half, lambda t, ep: t.progress(ep) >= 0.5),
            Subgoal(moved, lambda t, ep: t.progress(ep) >= 1.0))


class KnobPartTask(Task):
    """A task that moves the knobbed part of a library object (the turn and slide families' base): the
    object is config field `object_field`, built as body `body_name`; its part is `find_part(object)`,
    called `part_name` in the scene; the instruction's field `end_field` says where the part ends up.
    A family gives `progress`, `grip_knob` (the knob as its state holds it) and `progress_details`."""

    body_name: str
    object_field: str
    end_field: str
    part_name: str
    find_part: Callable  # a staticmethod: library object -> its part

    @property
    def library_object(self) -> str:
        """The library object whose part the task moves."""
        return getattr(self.config, self.object_field)

    def knob_part(self):
        """The library part whose knob the task moves."""
        return self.find_part(self.library_object)

    def say(self, object_words: str, part_words: str = "") -> str:
        """The instruction, naming the object `object_words` and the part `part_words` (default: its
        library category)."""
        return self.config.instruction.format(part=part_words or self.knob_part().category, object=object_words,
                                              **{self.end_field: getattr(self.config, self.end_field)})

    def language_end(self, sentence: str) -> str:
        """Where the sentence says the part ends up, which every paraphrase keeps (default: the end field)."""
        return getattr(self.config, self.end_field)

    def make_episode(self, draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        """Its own episode from its step parts (`families.step.own_episode`), the clutter scattered round
        the object clear of its roles' keepouts (`scatter_around`)."""
        def scatter(spec, roles):
            return scatter_around(spec, draw, self.config, list(roles.keepouts), list(roles.draft.categories),
                                  self.view_name)

        return own_episode(self, draw, seed, robot_kind, robot_path, scatter)

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: the sentence, where the part ends up kept."""
        from sim2d3d.perturb.language_family import moved_part_frame

        sentence = self.config.instruction.replace("{%s}" % self.end_field, getattr(self.config, self.end_field))
        return moved_part_frame(sentence, self.family, self.language_end(sentence), self.library_object,
                                self.knob_part().category)

    def own_objects(self, episode: Episode) -> tuple:
        """The part (its knob the affordance), the object holding it."""
        m, part = episode.model, self.knob_part()
        return (scene_object(self.part_name, part.category, "task_object",
                             drawn_geom_ids(m, f"{self.body_name}/{part.name}")),
                scene_object("knob", "knob", "task_object", episode.affordance_geom_ids),
                scene_object(self.body_name, catalog.load(self.library_object).category, "furniture",
                             drawn_geoms(m, self.body_name, subtree=False)))

    def evaluate(self, episode: Episode) -> Outcome:
        """Success: the part moved to its band (progress >= 1) and no clutter moved more than
        `config.others_max_m` [m]."""
        moved = episode.state.clutter.moved_m(episode.data)
        bumped = moved > self.config.others_max_m
        progress = self.progress(episode)
        return Outcome(success=progress >= 1.0 and not bumped,
                       measure=0.0 if bumped else float(np.clip(progress, 0.0, 1.0)),
                       details={**self.progress_details(episode), "clutter_moved_m": round(moved, 4),
                                "clutter_bumped": bumped})
