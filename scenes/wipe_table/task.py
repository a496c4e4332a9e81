"""wipe_table: "Wipe the stain off the table with the {towel}", e.g. "... with the blue dish towel".

Library objects throughout (`sim2d3d.library`): the towel is the library's folded cotton dish towel
tinted in a palette colour per seed, the clutter is fruit, a mug or a cup standing
off the wiping area, and the stain is a coffee, tea or juice spill drawn in code (`tasks.spill`: a
ragged, soft-edged blob with satellite drops). The Panda grasps the towel from the top across its
width and drags it over the spill in contact with the table (`skills.wipe.stroke_plan`). Success:
at least `success_fraction` of the spill's cells wiped (`tasks.stain.StainTracker`, as before).
Subgoals: reached, grasped (the towel), on_stain (a first cell wiped), wiped_half, wiped.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.skills.wipe import WipeGeometry, stroke_path, stroke_plan
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import check_objects, describe, drawn_geom_ids, scatter_by_height
from sim2d3d.tasks.objects import body_xy_yaw
from sim2d3d.tasks.scene_objects import drawn_geoms, prefixed_geoms, scene_object
from sim2d3d.tasks.spill import SPILLS, SpillLook, SpillShape, add_spill
from sim2d3d.tasks.stain import CELL_PREFIX, StainTracker
from sim2d3d.tasks.subgoals import Subgoal, fingers_hold, tcp_near_body

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class WipeTableConfig(TaskConfig):
    """Object choices (library names), randomization ranges (uniform, [m] / [rad]) and the success
    threshold of wipe_table."""

    instruction: str = "Wipe the stain off the table with the {towel}"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink")
    towel_object: str = "towel"  # a free library object whose first collider is a box (the wiper)
    towel_x: tuple[float, float] = (0.38, 0.5)
    towel_abs_y: tuple[float, float] = (0.17, 0.26)  # side (sign of y) drawn at random
    towel_yaw: tuple[float, float] = (-0.25, 0.25)
    towel_mass: float = 0.08
    stain_x: tuple[float, float] = (0.45, 0.58)
    stain_y: tuple[float, float] = (-0.06, 0.06)
    stain_semi_x: tuple[float, float] = (0.045, 0.075)
    stain_semi_y: tuple[float, float] = (0.05, 0.085)
    spills: tuple[str, ...] = tuple(SPILLS)
    # no bottle or can: the Panda's wrist, ~9 cm past the hand and ~20 cm up, sweeps over what stands in
    # front of the towel's path (2 of 40 dev seeds knocked one over); taller clutter keeps more clear
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "banana", "lemon", "orange", "mug_red",
                                           "mug_white", "cup_green")
    clutter_clear_above_m: float = 0.06  # clutter taller than this keeps half its extra height more clear
    success_fraction: float = 0.8

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        d = catalog.load(self.towel_object)  # a ValueError naming the valid ones
        if d.base != "free" or not d.collision or d.collision[0].type != "box":
            raise ValueError(f"towel_object must be a free library object with a box collider, got {self.towel_object!r}")
        bad = [k for k in self.spills if k not in SPILLS]
        if bad or not self.spills:
            raise ValueError(f"spills must name some of {', '.join(SPILLS)}, got {self.spills}")
        if not self.towel_mass > 0:
            raise ValueError(f"towel_mass must be > 0 kg, got {self.towel_mass}")


@dataclass(frozen=True, kw_only=True)
class WipeTableState(TaskState):
    """The towel (library object; its wiper box's full size x, y, height [m]; its pose, origin at its
    bottom), the spill and its tracker (mutable: it marks the cells wiped so far, every control step)."""

    towel_size: np.ndarray
    towel_xy: np.ndarray
    towel_yaw: float
    stain: SpillShape
    spill: str
    tracker: StainTracker


class WipeTable(Task, name="wipe_table", skill="wipe", config=WipeTableConfig, state=WipeTableState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        color = palette.pick(draw.rng, c.colors)[0]
        side = draw.sign()
        towel_xy = np.array([draw.uniform(c.towel_x), side * draw.uniform(c.towel_abs_y)])
        towel_yaw = draw.uniform(c.towel_yaw)
        stain = SpillShape(
            center_xy=(draw.uniform(c.stain_x), draw.uniform(c.stain_y) - side * 0.02),
            semi_axes=(draw.uniform(c.stain_semi_x), draw.uniform(c.stain_semi_y)),
            seed=int(draw.rng.integers(2**31)),
        )
        spill = draw.choice(c.spills)

        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        towel_def = catalog.load(c.towel_object)._replace(mass=c.towel_mass)
        catalog.build(spec, towel_def, name="towel", pos=(*towel_xy, TABLE_TOP_Z), yaw=towel_yaw,
                      rgba=palette.rgba(color))
        add_spill(spec, stain, SpillLook(spill, stain.seed), TABLE_TOP_Z)
        keep = [Keepout(*towel_xy, 0.1), Keepout(*stain.center_xy, float(np.hypot(*stain.semi_axes)) + 0.06)]
        keep += segment_keepouts(towel_xy, stain.center_xy, 0.09)
        distractors = scatter_by_height(spec, draw.rng, c.distractor_objects, c.n_distractors, keep,
                                        c.clutter_clear_above_m)
        named = Named.of([c.towel_object], color, categories=["stain"])
        distractors += extra_distractors(spec, keep, named, distractors, camera=self.view_name)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)

        wiper = model.geom("towel/collision0").id
        size = 2 * model.geom_size[wiper].copy()
        tracker = StainTracker(model, wiper, model.geom("table_top").id)
        towel = describe(c.towel_object, color)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(towel=towel, color=color),
            affordance_geom_ids=drawn_geom_ids(model, "towel"),
            attributes={"color": color, "towel": towel},
            state=WipeTableState(towel_size=size, towel_xy=towel_xy, towel_yaw=towel_yaw, stain=stain, spill=spill,
                                 tracker=tracker, distractors=distractors),
        )

    def replan_state(self, episode: Episode) -> WipeTableState:
        """The towel where it lies now (a later round grasps it there and wipes the whole stain again)."""
        xy, yaw = body_xy_yaw(episode, "towel")
        return dataclasses.replace(episode.state, towel_xy=xy, towel_yaw=yaw)

    def own_objects(self, episode: Episode) -> tuple:
        """The towel and the stain it wipes (the clutter: `common_objects`)."""
        m = episode.model
        return (scene_object("towel", catalog.load(self.config.towel_object).category, "task_object",
                             drawn_geoms(m, "towel")),
                scene_object("stain", "stain", "reference", prefixed_geoms(m, CELL_PREFIX)))

    def expert(self, episode: Episode) -> Expert:
        """Boustrophedon strokes over the stain it knows (`stroke_path`), wiped stroke by stroke with the
        towel held on the table (`skills.wipe.stroke_plan`); the trace is the strokes' ends at grasp height."""
        s = episode.state
        geom = WipeGeometry(
            grasp_xy=s.towel_xy,  # the wiper box's centre is over the body origin
            yaw=s.towel_yaw,
            object_height=float(s.towel_size[2]),
            support_z=TABLE_TOP_Z,
        )
        strokes = stroke_path(s.stain, s.towel_size, s.towel_yaw, s.towel_xy).reshape(-1, 2, 2)
        plan, trace_world = stroke_plan(geom, strokes, retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace_world)

    subgoals = (
        Subgoal("reached", lambda task, ep: tcp_near_body(ep, "towel")),
        Subgoal("grasped", lambda task, ep: fingers_hold(ep, "towel")),
        Subgoal("on_stain", lambda task, ep: ep.state.tracker.fraction > 0.0),
        Subgoal("wiped_half", lambda task, ep: ep.state.tracker.fraction >= task.config.success_fraction / 2),
        Subgoal("wiped", lambda task, ep: ep.state.tracker.fraction >= task.config.success_fraction),
    )

    def on_control_step(self, episode: Episode) -> None:
        episode.state.tracker.update(episode.data)

    def evaluate(self, episode: Episode) -> Outcome:
        tracker = episode.state.tracker
        frac = tracker.fraction
        return Outcome(
            success=frac >= self.config.success_fraction,
            measure=frac,
            details={"wiped_fraction": frac, "stain_cells": int(tracker.wiped.size)},
        )


TASK = WipeTable
