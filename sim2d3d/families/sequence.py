"""The sequence family: a long-horizon task of two or three steps done in a row on one table, in the
LIBERO-10 style ("put the mug on the plate and close the drawer"). A task of it is data
(scenes/<task>/task.yaml): an ordered list of steps, each one existing family's step with its roles
and parameters (that family's config fields), and an instruction joining the steps' own:

    family: sequence
    instruction: "{step1} and {step2}"
    steps:
      - {family: pick_place, instruction: "put the {item} on the {reference}", relations: [on],
         items: [mug_red, mug_white], references: [plate_white, plate_green]}
      - {family: close, instruction: "close the {part} of the {cabinet}", layouts: [stack2]}

Layout: every step adds its objects to one spec (`families.step`: `roles`, in step order, each from
its own config's ranges); a draw in which two steps' footprints (what their objects and motions occupy
near the table), or two objects where they start (an item and its own reference too: a family lays them
out on opposite sides, a sequence's ranges may put them on one), come within `step.STEP_GAP_M` is drawn
again, up to `layout_tries` times. One set of
library clutter is scattered clear of every step's keepouts, none going by a name an instruction uses.
Play: `min_rounds` = the number of steps, one trace per round with the same instruction; `rounds=auto`
gives `spare_rounds` (1) more, a LIBERO-style budget (a step that needs a second try still leaves the
others theirs); the episode ends after the round that leaves every step done. Each round's
step is the first one whose own success does not hold now, and its expert, skill, skill parameters
and ground-truth box are that step's family's, planned from the live state (`replan_state`).
Success: every step's own success predicate holds at the end (a step done first and undone later, the
mug knocked off the plate, fails). Measure: the mean of the steps' measures (partial credit, each
step's in `details`). Subgoals: each step's family subgoals prefixed `step<k>_` (step1_reached,
step1_grasped, ..., step2_reached, ...), latched in that order.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import mujoco
import numpy as np

from sim2d3d.families import family_base
from sim2d3d.families.declared import as_field
from sim2d3d.families.step import STEP_GAP_M, Roles, clear_of, merge_named, step_bodies, step_view
from sim2d3d.paths import assets_dir
from sim2d3d.perturb.distractors import clutter_bank, extra_distractors
from sim2d3d.tasks.base import Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.library_objects import check_objects, scatter_clutter
from sim2d3d.tasks.subgoals import Subgoal

STEP_FAMILIES = ("pick_place", "stack", "push_to", "press", "open", "close", "pick_up", "turn", "slide")
"""The families a step may be of."""
LAST_ONLY = ("pick_up",)
"""Families a step may be of only as the last step (pick_up: its success holds the item up, which a
next step's motion would undo)."""
STEPS = (2, 3)
"""How many steps a sequence has."""
SPARE_ROUNDS = (0, 1, 2, 3)
"""How many rounds past one per step a sequence task's budget (`rounds=auto`) may give."""


def step_families(steps) -> tuple[str, ...]:
    """The family of each step mapping (ValueError naming the valid ones)."""
    out = []
    for k, step in enumerate(steps, 1):
        family = step.get("family") if isinstance(step, Mapping) else None
        if family not in STEP_FAMILIES:
            raise ValueError(f"steps[{k}]: a step is a mapping with `family:` one of {STEP_FAMILIES}, got {step!r}")
        if family in LAST_ONLY and k < len(steps):
            raise ValueError(f"steps[{k}]: a {family} step may only be the last one (its success holds the item "
                             "up, which a later step's motion would undo)")
        out.append(family)
    return tuple(out)


@dataclass(frozen=True)
class SequenceConfig(TaskConfig):
    """A sequence task: the instruction template ({step1}, {step2}, {step3}: each step's own instruction,
    its first letter lower case but the sentence's), the steps (each a mapping: `family` and that family's
    config fields), the library clutter and how many layout draws to try."""

    instruction: str = "{step1} and {step2}"
    steps: tuple[Any, ...] = ()  # each a mapping: {family: ..., <that family's config fields>}
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "lemon", "sponge", "can_soda", "cup_green")
    n_distractors: int = 1
    layout_tries: int = 200
    spare_rounds: int = 1  # rounds=auto gives one round per step and this many more (of SPARE_ROUNDS)

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        families = step_families(self.steps)
        if len(families) not in STEPS:
            raise ValueError(f"steps: a sequence has {' or '.join(map(str, STEPS))} steps, got {len(families)}")
        configs = self.step_configs()
        step_bodies([family_base(f) for f in families])  # ValueError: two steps would share a body
        names = {f"step{k}" for k in range(1, len(configs) + 1)}
        try:
            self.instruction.format(**{n: "x" for n in names})
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{{'}, {'.join(sorted(names))}}}, got {e}") from None
        missing = sorted(n for n in names if "{" + n + "}" not in self.instruction)
        if missing:
            raise ValueError(f"instruction must say every step, {missing} missing in {self.instruction!r}")
        if self.spare_rounds not in SPARE_ROUNDS:
            raise ValueError(f"spare_rounds must be one of {SPARE_ROUNDS} (rounds past one per step), "
                             f"got {self.spare_rounds!r}")
        if self.layout_tries < 1:
            raise ValueError(f"layout_tries must be >= 1, got {self.layout_tries}")

    def step_configs(self) -> tuple[TaskConfig, ...]:
        """Each step's config (its family's, with the step's fields); the error names the step."""
        return _step_configs(self.steps)


@functools.lru_cache(maxsize=64)
def _cached_configs(key: tuple) -> tuple[TaskConfig, ...]:
    out = []
    for k, items in enumerate(key, 1):
        values = dict(items)
        base = family_base(values.pop("family")).config_class
        try:
            out.append(base(**values))
        except TypeError as e:
            raise ValueError(f"steps[{k}]: {e} (fields of {base.__name__})") from None
        except ValueError as e:
            raise ValueError(f"steps[{k}]: {e}") from None
    return tuple(out)


def _step_configs(steps) -> tuple[TaskConfig, ...]:
    step_families(steps)
    return _cached_configs(tuple(tuple((k, as_field(v)) for k, v in s.items()) for s in steps))


@dataclass(frozen=True, kw_only=True)
class SequenceState(TaskState):
    """Each step's own state (its family's; its `distractors` the sequence's), affordance geoms and
    instruction, in step order; the sequence's clutter in `distractors`."""

    steps: tuple[TaskState, ...]
    affordances: tuple[tuple[int, ...], ...]
    sentences: tuple[str, ...]


STEP_TRIES = 8
"""A step's roles drawn again this many times on the layout so far before the whole layout is."""


def _fits(roles: Roles, placed) -> bool:
    """`roles` clear of the steps `placed` already: its footprints of theirs, each object where it starts
    of every other (its own too), by `STEP_GAP_M`."""
    starts = [d for r in placed for d in r.starts]
    return all(clear_of(roles.footprints, r.footprints, STEP_GAP_M) for r in placed) and all(
        clear_of([a], [b], STEP_GAP_M) for a, b in itertools.combinations([*roles.starts, *starts], 2))


def _on_step(k: int, holds):
    return lambda task, episode: holds(task.steps[k], task.view(episode, k))


def sequence_subgoals(families) -> tuple[Subgoal, ...]:
    """Each step's family subgoals on that step, named `step<k>_<name>`, in step order."""
    return tuple(Subgoal(f"step{k + 1}_{g.name}", _on_step(k, g.holds))
                 for k, family in enumerate(families) for g in family_base(family).subgoals)


@functools.lru_cache(maxsize=None)
def _step_class(name: str, k: int, family: str, bodies: tuple) -> type:
    """The task class step `k` of sequence `name` runs: its family's, named `<name>_step<k>`, its roles'
    bodies named `bodies` ((role, body) pairs: `families.step.step_bodies`)."""
    base = family_base(family)
    renamed = {r: b for r, b in bodies if r != b}
    return type(f"{base.__name__}Step", (base,), {"__module__": __name__, "body_names": renamed},
                name=f"{name}_step{k}")


class SequenceTask(Task, skill="pick_place", config=SequenceConfig, state=SequenceState):
    """The family's task; a declared task is a named subclass whose config's steps give its
    `min_rounds`, its subgoals and its (first step's) skill."""

    family = "sequence"
    families: ClassVar[tuple[str, ...]] = ()

    def __init_subclass__(cls, **kwargs):
        config = kwargs.get("config")
        if kwargs.get("name") and config is not None:
            cls.families = step_families(config.steps)
            cls.min_rounds = max(1, len(cls.families))
            cls.subgoals = sequence_subgoals(cls.families)
            cls.skill = family_base(cls.families[0]).skill if cls.families else cls.skill
        super().__init_subclass__(**kwargs)

    @classmethod
    def round_budget(cls, config: SequenceConfig) -> int:
        """`rounds=auto`: one round per step and the config's `spare_rounds` (a step may take two)."""
        return len(step_families(config.steps)) + int(config.spare_rounds)

    def __init__(self, config: SequenceConfig | None = None):
        super().__init__(config)
        families = step_families(self.config.steps)
        if families != self.families:  # the steps changed on the command line
            self.families, self.subgoals = families, sequence_subgoals(families)
        bodies = step_bodies([family_base(f) for f in families])
        self.steps = tuple(_step_class(self.name, k, f, tuple(b.items()))(c)
                           for k, (f, c, b) in enumerate(zip(families, self.config.step_configs(), bodies), 1))

    # --- building: every step's roles on one table ----------------------------------------------------

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        for step in self.steps:
            step._view = self._view
        try:
            spec, roles = self._layout(draw)
            keep = [k for r in roles for k in r.keepouts]
            named = merge_named([r.named for r in roles])
            occluders = [o for r in roles for o in r.occluders]
            distractors = scatter_clutter(spec, draw.rng, clutter_bank(named, c.distractor_objects),
                                          c.n_distractors, keep)
            distractors += extra_distractors(spec, keep, named, distractors, occluders, camera=self.view_name)
            model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
            made = [step.made(r, model, data, distractors) for step, r in zip(self.steps, roles)]
        finally:
            for step in self.steps:
                step._view = None
        state = SequenceState(steps=tuple(m.state for m in made), affordances=tuple(m.affordance_geom_ids for m in made),
                              sentences=tuple(m.instruction for m in made), distractors=distractors)
        attributes = {f"step{k}_{key}": v for k, m in enumerate(made, 1) for key, v in m.attributes.items()}
        return self.episode(seed, model, data, robot, instruction=self.sentence(state.sentences),
                            affordance_geom_ids=made[0].affordance_geom_ids, attributes=attributes, state=state)

    def _layout(self, draw: Draw):
        """A spec holding every step's roles, no two steps' footprints and no two objects' starting discs
        within `STEP_GAP_M`. The steps are laid out furniture first (`lays_out_first`: the largest
        footprint), each drawn again on a copy of the spec so far up to `STEP_TRIES` times, the whole
        layout again up to `layout_tries` times."""
        order = sorted(range(len(self.steps)), key=lambda k: not getattr(self.steps[k], "lays_out_first", False))
        for _ in range(self.config.layout_tries):
            spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
            roles: dict[int, Roles] = {}
            for k in order:
                for _ in range(STEP_TRIES):
                    trial = spec.copy()
                    r = self.steps[k].roles(draw, trial)
                    if _fits(r, list(roles.values())):
                        spec, roles[k] = trial, r
                        break
                else:
                    break
            else:
                return spec, [roles[k] for k in range(len(self.steps))]
        raise RuntimeError(f"{self.name}: no layout of its steps without overlap in {self.config.layout_tries} "
                           "draws (narrow the steps' ranges apart)")

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: one paraphrase per step, joined in step order
        (`perturb.language_sequence`); None when a step has no frame or the steps name too much."""
        from sim2d3d.perturb import language
        from sim2d3d.perturb.language_scene import library_object
        from sim2d3d.perturb.language_sequence import sequence_frame

        frames, libraries = [], []
        for k, step in enumerate(self.steps):
            view = self.view(episode, k)
            if not language.has_frame(step, view):
                return None
            frame = language.frame_of(step, view)
            frames.append(frame)
            libraries.append({key: library_object(t.library, step, view) for key, t in frame.things.items()})
        return sequence_frame(self.config.instruction, frames, libraries, [s.body_names for s in self.steps],
                              language.MAX_THINGS, language.MAX_VERBS)

    def sentence(self, sentences) -> str:
        """The instruction: the steps' own `sentences`, joined by the template, the first letter upper case."""
        said = {f"step{k}": m[:1].lower() + m[1:] for k, m in enumerate(sentences, 1)}
        text = self.config.instruction.format(**said)
        return text[:1].upper() + text[1:]

    # --- the step the current state asks for ---------------------------------------------------------

    def view(self, episode: Episode, k: int) -> Episode:
        """The episode as step `k` (0-based) sees it (`families.step.step_view`)."""
        return step_view(episode, episode.state.steps[k], episode.state.affordances[k])

    def done(self, episode: Episode) -> tuple[bool, ...]:
        """Whether each step's own success holds now."""
        return tuple(bool(step.evaluate(self.view(episode, k)).success) for k, step in enumerate(self.steps))

    def current(self, episode: Episode) -> int:
        """The first step not done now (0-based; the last when every one is)."""
        done = self.done(episode)
        return next((k for k, d in enumerate(done) if not d), len(done) - 1)

    def _now(self, episode: Episode):
        k = self.current(episode)
        return self.steps[k], self.view(episode, k)

    def skill_for(self, episode: Episode) -> str:
        step, view = self._now(episode)
        return step.skill_for(view)

    def affordance_for(self, episode: Episode) -> tuple[int, ...]:
        step, view = self._now(episode)
        return step.affordance_for(view)

    def skill_params(self, episode: Episode) -> dict:
        step, view = self._now(episode)
        return step.skill_params(view)

    def expert(self, episode: Episode) -> Expert:
        step, view = self._now(episode)
        return step.expert(view)

    def replan_state(self, episode: Episode) -> SequenceState:
        """Every step's state with its objects where they are now (its family's `replan_state`)."""
        return dataclasses.replace(episode.state, steps=tuple(
            step.replan_state(self.view(episode, k)) for k, step in enumerate(self.steps)))

    def own_objects(self, episode: Episode) -> tuple:
        """Every step's objects (its family's `own_objects`)."""
        return tuple(o for k, step in enumerate(self.steps) for o in step.own_objects(self.view(episode, k)))

    def on_control_step(self, episode: Episode) -> None:
        for k, step in enumerate(self.steps):
            step.on_control_step(self.view(episode, k))

    def evaluate(self, episode: Episode) -> Outcome:
        outs = [step.evaluate(self.view(episode, k)) for k, step in enumerate(self.steps)]
        measures = [1.0 if o.success else float(o.measure) for o in outs]
        details = {"steps_done": [bool(o.success) for o in outs], "step_measures": [round(m, 4) for m in measures],
                   **{f"step{k}": o.details for k, o in enumerate(outs, 1)}}
        return Outcome(success=all(o.success for o in outs), measure=float(np.mean(measures)), details=details)
