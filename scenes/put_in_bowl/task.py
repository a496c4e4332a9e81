"""put_in_bowl: "Put the {color} block in the bowl".

One bowl (a floor disc and outward-tilted wall boxes: MuJoCo has no hollow solids) and several
blocks of distinct palette colours; the instruction's colour picks the block. The skill lifts the
block over the rim and releases it with its bottom `release_above_rim_m` above the rim.
Success: the block's centre within the bowl's floor radius (xy), below the rim top, and released.
Subgoals: reached, grasped, lifted, transported (over the bowl's rim radius), placed (inside), released.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as pick_place
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Placed, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.objects import (add_block, add_bowl, add_decoy_blocks, body_xy_yaw, draw_block_half, support_z,
                                   touches_robot)
from sim2d3d.tasks.scene_objects import drawn_geoms, placed_objects, scene_object
from sim2d3d.tasks.subgoals import pick_place_subgoals

HERE = Path(__file__).resolve().parent
G = mujoco.mjtGeom


@dataclass(frozen=True)
class PutInBowlConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success thresholds of put_in_bowl."""

    instruction: str = "Put the {color} block in the bowl"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    bowl_rgba: tuple[tuple[float, float, float, float], ...] = (
        (0.92, 0.92, 0.9, 1), (0.55, 0.42, 0.3, 1), (0.35, 0.38, 0.42, 1))  # white, wood, slate
    block_half: tuple[float, float] = (0.02, 0.024)  # across the fingers
    block_half_height: tuple[float, float] = (0.019, 0.023)
    block_mass: float = 0.07
    block_x: tuple[float, float] = (0.38, 0.5)
    block_abs_y: tuple[float, float] = (0.15, 0.25)  # side (sign of y) drawn at random
    block_yaw: tuple[float, float] = (-0.6, 0.6)
    bowl_x: tuple[float, float] = (0.47, 0.6)
    bowl_y: tuple[float, float] = (0.0, 0.12)  # on the side opposite the block
    bowl_radius: tuple[float, float] = (0.055, 0.062)  # rim radius
    bowl_height: float = 0.04
    n_decoy_blocks: int = 2
    release_above_rim_m: float = 0.02
    n_distractors: int = 1


@dataclass(frozen=True, kw_only=True)
class PutInBowlState(TaskState):
    """The block (half extents x, y, z [m], start xy, yaw), the bowl (xy, rim and floor radii [m])
    and the decoy blocks."""

    block_half: np.ndarray
    block_xy: np.ndarray
    block_yaw: float
    bowl_xy: np.ndarray
    bowl_radius: float
    bowl_floor_radius: float
    decoys: tuple[Placed, ...]
    support_z: float = TABLE_TOP_Z  # what the block rests on [m] (a later round: maybe not the table)


class PutInBowl(Task, name="put_in_bowl", skill="pick_place", config=PutInBowlConfig, state=PutInBowlState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        colors = palette.pick(draw.rng, c.colors, k=1 + c.n_decoy_blocks)
        side = draw.sign()
        half = draw_block_half(draw, c.block_half, c.block_half_height)
        block_xy = np.array([draw.uniform(c.block_x), side * draw.uniform(c.block_abs_y)])
        block_yaw = draw.uniform(c.block_yaw)
        bowl_xy = np.array([draw.uniform(c.bowl_x), -side * draw.uniform(c.bowl_y)])
        bowl_r = draw.uniform(c.bowl_radius)
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        add_block(spec, "block", block_xy, block_yaw, half, palette.rgba(colors[0]), c.block_mass)
        r_floor = add_bowl(spec, "bowl", bowl_xy, draw.choice(c.bowl_rgba),
                           bowl_r, c.bowl_height)
        keep = [Keepout(*block_xy, 0.09), Keepout(*bowl_xy, bowl_r + 0.06)]
        keep += segment_keepouts(block_xy, bowl_xy, 0.07)
        decoys = add_decoy_blocks(spec, draw, colors[1:], keep, c.block_half, c.block_half_height, c.block_mass)
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors, exclude_colors=tuple(colors))
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(color=colors[0]),
            affordance_geom_ids=(model.geom("block").id,), attributes={"color": colors[0]},
            state=PutInBowlState(block_half=half, block_xy=block_xy, block_yaw=block_yaw, bowl_xy=bowl_xy,
                                 bowl_radius=bowl_r, bowl_floor_radius=r_floor, decoys=decoys,
                                 distractors=distractors),
        )

    def skill_params(self, episode: Episode) -> dict:
        c = self.config  # the rim height is a constant of the scene, not per-episode state
        return {"mode": "place", "place_height_m": c.bowl_height + c.release_above_rim_m, "grasp_height_frac": 0.4}

    def own_objects(self, episode: Episode) -> tuple:
        """The named block, the bowl it goes in, the decoy blocks."""
        m = episode.model
        return (scene_object("block", "block", "task_object", drawn_geoms(m, "block")),
                scene_object("bowl", "bowl", "reference", drawn_geoms(m, "bowl")),
                *placed_objects(m, episode.state.decoys))

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        geom = pick_place.GraspGeometry(s.block_xy, s.block_yaw, 2 * float(s.block_half[2]), s.support_z)
        p = pick_place.PickPlaceParams.resolve(self.skill_params(episode))
        plan, trace = pick_place.pick_place_plan(geom, np.zeros((0, 2)), s.bowl_xy, p,
                                                 retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    def replan_state(self, episode: Episode) -> PutInBowlState:
        """The block where it lies now (a later round picks it up from there)."""
        xy, yaw = body_xy_yaw(episode, "block")
        s = episode.state
        return dataclasses.replace(s, block_xy=xy, block_yaw=yaw,
                                   support_z=support_z(episode, "block", float(s.block_half[2])))

    subgoals = pick_place_subgoals(
        "block", rest_z=lambda task, ep: TABLE_TOP_Z + float(ep.state.block_half[2]),
        over_goal=lambda task, ep: task._block_to_bowl(ep)[1] <= ep.state.bowl_radius,
        placed=lambda task, ep: task._inside(ep))

    def _block_to_bowl(self, episode: Episode) -> tuple[np.ndarray, float]:
        """The block's position [m] and its xy distance to the bowl's centre [m]."""
        pos = episode.data.xpos[episode.model.body("block").id]
        return pos, float(np.hypot(*(pos[:2] - episode.state.bowl_xy)))

    def _inside(self, episode: Episode) -> bool:
        """The block's centre within the floor radius and below the rim top."""
        pos, dist = self._block_to_bowl(episode)
        return dist <= episode.state.bowl_floor_radius and pos[2] < TABLE_TOP_Z + self.config.bowl_height

    def evaluate(self, episode: Episode) -> Outcome:
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("block").id
        pos, dist = self._block_to_bowl(episode)
        inside = self._inside(episode)
        released = not touches_robot(m, d, bid, episode.robot.root_body)
        start = float(np.hypot(*(s.block_xy - s.bowl_xy)))
        measure = 1.0 if inside else float(np.clip((start - dist) / max(start - s.bowl_floor_radius, 1e-6), 0, 1))
        return Outcome(success=bool(inside and released), measure=measure,
                       details={"dist_to_bowl_centre_m": round(dist, 4), "block_z_m": round(float(pos[2]), 4),
                                "released": released})


TASK = PutInBowl
