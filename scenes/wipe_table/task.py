"""wipe_table: "Wipe the table with the {color} towel".

The towel is a folded cloth (a soft-looking box) the Panda grasps from the top and drags over the
stain in contact with the table. Success: at least `success_fraction` of the stain cells wiped.
Subgoals: reached, grasped (the towel), on_stain (a first cell wiped), wiped_half, wiped.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim2d3d.skills.wipe import WipeGeometry, stroke_plan
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.scene_objects import drawn_geoms, prefixed_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, fingers_hold, tcp_near_body
from sim2d3d.tasks.objects import add_block, body_xy_yaw
from sim2d3d.tasks.stain import CELL_PREFIX, StainShape, StainTracker, add_stain

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class WipeTableConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success threshold of wipe_table."""

    instruction: str = "Wipe the table with the {color} towel"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink")
    towel_size_x: tuple[float, float] = (0.045, 0.055)  # across the fingers
    towel_size_y: tuple[float, float] = (0.085, 0.11)
    towel_height: tuple[float, float] = (0.03, 0.04)
    towel_x: tuple[float, float] = (0.38, 0.5)
    towel_abs_y: tuple[float, float] = (0.17, 0.26)  # side (sign of y) drawn at random
    towel_yaw: tuple[float, float] = (-0.25, 0.25)
    towel_mass: float = 0.08
    stain_x: tuple[float, float] = (0.45, 0.58)
    stain_y: tuple[float, float] = (-0.06, 0.06)
    stain_semi_x: tuple[float, float] = (0.045, 0.075)
    stain_semi_y: tuple[float, float] = (0.05, 0.085)
    stain_rgba: tuple[float, float, float, float] = (0.33, 0.2, 0.09, 1.0)
    success_fraction: float = 0.8


@dataclass(frozen=True, kw_only=True)
class WipeTableState(TaskState):
    """The towel's size (x, y, height) [m] and pose, the stain, and its tracker (mutable: it marks the
    cells wiped so far, every control step)."""

    towel_size: np.ndarray
    towel_xy: np.ndarray
    towel_yaw: float
    stain: StainShape
    tracker: StainTracker


class WipeTable(Task, name="wipe_table", skill="wipe", config=WipeTableConfig, state=WipeTableState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        color = palette.pick(draw.rng, c.colors)[0]
        size = np.array([draw.uniform(c.towel_size_x), draw.uniform(c.towel_size_y), draw.uniform(c.towel_height)])
        side = draw.sign()
        towel_xy = np.array([draw.uniform(c.towel_x), side * draw.uniform(c.towel_abs_y)])
        towel_yaw = draw.uniform(c.towel_yaw)
        stain = StainShape(
            center_xy=(draw.uniform(c.stain_x), draw.uniform(c.stain_y) - side * 0.02),
            semi_axes=(draw.uniform(c.stain_semi_x), draw.uniform(c.stain_semi_y)),
            phases=tuple(float(p) for p in draw.rng.uniform(0, 2 * np.pi, 3)),
        )

        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        add_block(spec, "towel", towel_xy, towel_yaw, size / 2, palette.rgba(color), c.towel_mass)
        add_stain(spec, stain, c.stain_rgba, TABLE_TOP_Z)
        keep = [Keepout(*towel_xy, 0.1), Keepout(*stain.center_xy, float(np.hypot(*stain.semi_axes)) + 0.08)]
        keep += segment_keepouts(towel_xy, stain.center_xy, 0.09)
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors, exclude_colors=(color,))
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)

        towel_geom = model.geom("towel").id
        tracker = StainTracker(model, towel_geom, model.geom("table_top").id)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(color=color),
            affordance_geom_ids=(towel_geom,),
            attributes={"color": color},
            state=WipeTableState(towel_size=size, towel_xy=towel_xy, towel_yaw=towel_yaw, stain=stain,
                                 tracker=tracker, distractors=distractors),
        )

    def replan_state(self, episode: Episode) -> WipeTableState:
        """The towel where it lies now (a later round grasps it there and wipes the whole stain again)."""
        xy, yaw = body_xy_yaw(episode, "towel")
        return dataclasses.replace(episode.state, towel_xy=xy, towel_yaw=yaw)

    def own_objects(self, episode: Episode) -> tuple:
        """The towel and the stain it wipes."""
        m = episode.model
        return (scene_object("towel", "towel", "task_object", drawn_geoms(m, "towel")),
                scene_object("stain", "stain", "reference", prefixed_geoms(m, CELL_PREFIX)))

    def expert(self, episode: Episode) -> Expert:
        """Boustrophedon strokes over the stain it knows (`stroke_path`), wiped stroke by stroke with the
        towel held on the table (`skills.wipe.stroke_plan`); the trace is the strokes' ends at grasp height."""
        s = episode.state
        geom = WipeGeometry(
            grasp_xy=s.towel_xy,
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


def stroke_path(stain: StainShape, towel_size, yaw: float, start_xy) -> np.ndarray:
    """Boustrophedon strokes along x that cover the stain's bounding box with the towel footprint:
    (2K, 2) xy [m], each stroke's start then end (`skills.wipe.stroke_plan` wipes them)."""
    hx, hy = towel_size[0] / 2, towel_size[1] / 2
    hy_eff = hy * np.cos(yaw) - hx * abs(np.sin(yaw))  # footprint half-width along y when yawed
    cx, cy = stain.center_xy
    ax, ay = stain.semi_axes
    inset = 0.7 * hy_eff  # strokes overlap: the outer ones reach 0.3 hy_eff past the stain edge
    n = min(4, max(1, int(np.ceil((2 * ay - 2 * inset) / (2 * inset))) + 1))
    ys = [cy] if n == 1 else np.linspace(cy - ay + inset, cy + ay - inset, n)
    if start_xy[1] > cy:  # begin with the stroke nearest the towel
        ys = ys[::-1]
    x0, x1 = cx - ax, cx + ax
    if abs(start_xy[0] - x1) < abs(start_xy[0] - x0):
        x0, x1 = x1, x0
    pts = []
    for k, y in enumerate(ys):
        a, b = (x0, x1) if k % 2 == 0 else (x1, x0)
        pts += [(a, y), (b, y)]
    return np.asarray(pts)


TASK = WipeTable
