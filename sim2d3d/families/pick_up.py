"""The pick_up family: lift a library item above a stated height and hold it there. A task of it is
data (scenes/<task>/task.yaml): its items, instruction template ({item}), ranges and `lift_height_m`,
the fields of `PickUpConfig`.

Role: the `item` (picked at the library's grasp). Per seed the task draws an item and its pose and
scatters library clutter around it (none called what the item is, `items.unlike`). Success at the
end: the item's bottom (its body origin, which the library puts at the bottom centre) at least
`lift_height_m` above the table, both fingers holding it, and it not touching the table.
The expert (skill `pick_up`) grasps it and lifts it straight up to `lift_height_m + expert_margin_m`;
the oracle follows from it as for every scene. Subgoals: reached,
grasped, lifted (off the table by `subgoals.LIFT_M`), held (the success condition).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

import sim2d3d.skills.pick_up as _pu
from sim2d3d.families.items import grip_of, named_item, role_clutter, unlike, words
from sim2d3d.families.relations import rot
from sim2d3d.families.step import Made, Roles, own_episode
from sim2d3d.library import catalog
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.contacts import contact_geoms
from sim2d3d.tasks.distractors import Keepout
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects,
                                           drawn_geom_ids)
from sim2d3d.tasks.objects import body_xy_yaw
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, body_geoms, fingers_hold, lifted, tcp_near_body


@dataclass(frozen=True)
class PickUpConfig(TaskConfig):
    """A pick_up task: its items (library names; "name:colour" re-glazes in a palette colour), the
    instruction template ({item}), the item's start ranges (uniform, [m] / [rad]) and the lift."""

    instruction: str = "Pick up the {item}"
    items: tuple[str, ...] = ("block_red",)
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "block_natural", "apple", "orange", "sponge")
    item_x: tuple[float, float] = (0.4, 0.58)
    item_y: tuple[float, float] = (-0.2, 0.2)
    grasp_yaw: tuple[float, float] = (-0.7, 0.7)  # the library grasp's closing axis vs world x
    lift_height_m: float = 0.10  # success: the item's bottom at least this high above the table
    expert_margin_m: float = 0.05  # the expert holds it this much higher
    hold_s: float = 1.5  # the expert's (and a model answer's) hold at the top [s]
    grasp_height_frac: float = 0.5  # the skill's grasp height (of the item's height) for a model's answer

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        check_choices(self.items, "items")
        for item in self.items:
            if catalog.load(bowl_choice(item)[0]).grasp is None:
                raise ValueError(f"items: {item!r} has no library grasp")
        if not 0.02 < self.lift_height_m <= 0.25:
            raise ValueError(f"lift_height_m must be in (0.02, 0.25] [m], got {self.lift_height_m}")
        if not 0 < self.expert_margin_m <= 0.1 or not self.hold_s > 0:
            raise ValueError("expert_margin_m must be in (0, 0.1] [m] and hold_s > 0 [s]")
        try:
            self.instruction.format(item="")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{item}}, got {e}") from None


@dataclass(frozen=True, kw_only=True)
class PickUpState(TaskState):
    """The drawn item: library object, colour, start xy [m] and yaw [rad], height [m], library grasp
    angle [rad], point (x, y) in its frame [m] and height above its bottom [m]."""

    item: str
    item_colour: str
    item_xy: np.ndarray
    item_yaw: float
    height: float
    grasp_angle: float
    grasp_point: np.ndarray
    grasp_at_m: float


class PickUpTask(Task, skill="pick_up", config=PickUpConfig, state=PickUpState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "pick_up"

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: "Pick up the {item}" said other ways."""
        from sim2d3d.perturb.language_family import lift_frame

        return lift_frame(self.config.instruction)

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        return own_episode(self, draw, seed, robot_kind, robot_path, lambda spec, roles: role_clutter(
            spec, draw.rng, roles, self.config.n_distractors, self.view_name))

    role_bodies = ("item",)
    """The bodies its roles add (`families.step`)."""
    renames_bodies = True
    """It reads them as `self.body(role)`: a later step of a sequence may have its own ("item2")."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The item and its pose drawn, the item added to `spec` (`families.step`)."""
        c = self.config
        item, item_colour = bowl_choice(draw.choice(c.items))
        grip = grip_of(item)
        xy = np.array([draw.uniform(c.item_x), draw.uniform(c.item_y)])
        yaw = draw.uniform(c.grasp_yaw) - grip.angle  # the closing axis within grasp_yaw of world x
        state = PickUpState(item=item, item_colour=item_colour, item_xy=xy, item_yaw=yaw, height=grip.box.height,
                            grasp_angle=grip.angle, grasp_point=grip.point, grasp_at_m=grip.at_m, distractors=())
        add_object(spec, self.body("item"), item, xy, yaw, item_colour)
        foot = xy + rot(yaw) @ grip.box.centre
        r = float(np.hypot(*grip.box.half))
        disc = (Keepout(*foot, r),)
        return Roles(disc, disc, (Keepout(*foot, r + 0.06),), named_item(item, item_colour), (),
                     tuple(unlike(c.distractor_objects, item, item_colour)), state)

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The drawn state with its clutter, the instruction and the item as the affordance (`families.step`)."""
        s = dataclasses.replace(roles.draft, distractors=distractors)
        said = {"item": words(s.item, s.item_colour)}
        return Made(s, self.config.instruction.format(**said), drawn_geom_ids(model, self.body("item")), said)

    def skill_params(self, episode: Episode) -> dict:
        return {"grasp_height_frac": self.config.grasp_height_frac, "hold_s": self.config.hold_s}

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        geom = _pu.GraspGeometry(s.item_xy + rot(s.item_yaw) @ s.grasp_point, s.item_yaw + s.grasp_angle, s.height,
                                 TABLE_TOP_Z)
        p = _pu.PickUpParams.resolve({**self.skill_params(episode), "grasp_from_top_m": s.height - s.grasp_at_m})
        plan, trace = _pu.pick_up_plan(geom, c.lift_height_m + c.expert_margin_m, p)
        return Expert(plan=plan, trace_world=trace)

    def replan_state(self, episode: Episode) -> PickUpState:
        """The item where it is now."""
        xy, yaw = body_xy_yaw(episode, self.body("item"))
        return dataclasses.replace(episode.state, item_xy=xy, item_yaw=yaw)

    def own_objects(self, episode: Episode) -> tuple:
        """The item (its library category)."""
        return (scene_object(self.body("item"), catalog.load(episode.state.item).category, "task_object",
                             drawn_geoms(episode.model, self.body("item"))),)

    def _bottom_m(self, episode: Episode) -> float:
        """The item's bottom (its body origin) above the table now [m]."""
        return float(episode.data.xpos[episode.model.body(self.body("item")).id][2]) - TABLE_TOP_Z

    def _on_table(self, episode: Episode) -> bool:
        """Whether the item touches the table now."""
        item, table = set(body_geoms(episode, self.body("item"))), episode.model.geom("table_top").id
        return any((g1 in item and g2 == table) or (g2 in item and g1 == table)
                   for g1, g2 in contact_geoms(episode.data))

    def _held(self, episode: Episode) -> bool:
        """Held up: the bottom at least `lift_height_m` above the table, in both fingers, off the table."""
        return (self._bottom_m(episode) >= self.config.lift_height_m and fingers_hold(episode, self.body("item"))
                and not self._on_table(episode))

    subgoals = (
        Subgoal("reached", lambda t, ep: tcp_near_body(ep, t.body("item"))),
        Subgoal("grasped", lambda t, ep: fingers_hold(ep, t.body("item"))),
        Subgoal("lifted", lambda t, ep: lifted(ep, t.body("item"), TABLE_TOP_Z)),
        Subgoal("held", lambda t, ep: t._held(ep)),
    )

    def evaluate(self, episode: Episode) -> Outcome:
        bottom = self._bottom_m(episode)
        held, on_table = fingers_hold(episode, self.body("item")), self._on_table(episode)
        success = bottom >= self.config.lift_height_m and held and not on_table
        return Outcome(success=bool(success), measure=float(np.clip(bottom / self.config.lift_height_m, 0.0, 1.0)),
                       details={"bottom_m": round(bottom, 4), "lift_height_m": self.config.lift_height_m,
                                "held": bool(held), "on_table": bool(on_table)})
