"""put_both_in_bowl: "Put the {color_a} and the {color_b} block in the bowl" (two steps).

One wide bowl, two named blocks of palette colours on either side of it, a decoy block of another
colour. One trace moves one block, so the task takes two rounds with the same instruction: the
model has to see which block is still outside. The expert's next step is the first named block not
in the bowl, grasped where it lies now and released over the free half of the bowl (the side of the
bowl's centre line along world y away from a block already inside, else its own side), so the two
blocks end side by side. The skill is pick_place, as in put_in_bowl.
Success: both blocks' centres within the floor radius (xy), below the rim top, and released.
Measure: the mean of the two blocks' put_in_bowl measure.
Subgoals: first_reached ... first_released, then second_reached ... second_released (reached,
grasped, lifted, transported, placed, released for whichever named block is still outside; placed:
one, then both in the bowl).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import mujoco
import numpy as np

from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Placed, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.objects import add_block, add_bowl, add_decoy_blocks, draw_block_half, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, placed_objects, scene_object
from sim2d3d.tasks.steps import block_grasp, pick_place_expert
from sim2d3d.tasks.subgoals import body_id, carry_subgoals

HERE = Path(__file__).resolve().parent
BLOCKS = ("block_a", "block_b")  # body (and geom) names, in the instruction's order


@dataclass(frozen=True)
class PutBothInBowlConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success thresholds of put_both_in_bowl."""

    instruction: str = "Put the {color_a} and the {color_b} block in the bowl"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    bowl_rgba: tuple[tuple[float, float, float, float], ...] = (
        (0.92, 0.92, 0.9, 1), (0.55, 0.42, 0.3, 1), (0.35, 0.38, 0.42, 1))  # white, wood, slate
    block_half: tuple[float, float] = (0.02, 0.023)  # across the fingers
    block_half_height: tuple[float, float] = (0.019, 0.023)
    block_mass: float = 0.07
    block_x: tuple[float, float] = (0.38, 0.5)
    block_abs_y: tuple[float, float] = (0.19, 0.26)  # block_a's side (sign of y) drawn, block_b opposite
    block_yaw: tuple[float, float] = (-0.6, 0.6)
    bowl_x: tuple[float, float] = (0.5, 0.58)
    bowl_y: tuple[float, float] = (-0.03, 0.03)
    bowl_radius: tuple[float, float] = (0.086, 0.092)  # rim radius: wide enough for two blocks
    bowl_height: float = 0.04
    slot_fraction: float = 0.45  # release points: the bowl's centre +- this x its floor radius along world y
    n_decoy_blocks: int = 1
    release_above_rim_m: float = 0.02
    n_distractors: int = 1

    def __post_init__(self):
        super().__post_init__()
        if not 0.0 <= self.slot_fraction < 1.0:
            raise ValueError(f"slot_fraction must be in [0, 1), got {self.slot_fraction}")
        if len(self.colors) < 2 + self.n_decoy_blocks:
            raise ValueError(f"colors needs 2 + n_decoy_blocks = {2 + self.n_decoy_blocks} names, got {self.colors}")


@dataclass(frozen=True, kw_only=True)
class PutBothInBowlState(TaskState):
    """Per named block (`BLOCKS`) its half extents (x, y, z) [m] and start xy [m]; the bowl (xy, rim
    and floor radii [m]) and the decoy blocks."""

    block_half: Mapping[str, np.ndarray]
    block_xy: Mapping[str, np.ndarray]
    bowl_xy: np.ndarray
    bowl_radius: float
    bowl_floor_radius: float
    decoys: tuple[Placed, ...]


class PutBothInBowl(Task, name="put_both_in_bowl", skill="pick_place", config=PutBothInBowlConfig,
                    state=PutBothInBowlState):
    min_rounds = 2

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        colors = palette.pick(draw.rng, c.colors, k=2 + c.n_decoy_blocks)
        side = draw.sign()
        bowl_xy = np.array([draw.uniform(c.bowl_x), draw.uniform(c.bowl_y)])
        bowl_r = draw.uniform(c.bowl_radius)
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        r_floor = add_bowl(spec, "bowl", bowl_xy, draw.choice(c.bowl_rgba), bowl_r, c.bowl_height)
        keep = [Keepout(*bowl_xy, bowl_r + 0.06)]
        halves, starts = {}, {}
        for name, color, sign in zip(BLOCKS, colors, (side, -side)):
            halves[name] = draw_block_half(draw, c.block_half, c.block_half_height)
            starts[name] = np.array([draw.uniform(c.block_x), sign * draw.uniform(c.block_abs_y)])
            add_block(spec, name, starts[name], draw.uniform(c.block_yaw), halves[name], palette.rgba(color),
                      c.block_mass)
            keep += [Keepout(*starts[name], 0.09), *segment_keepouts(starts[name], bowl_xy, 0.07)]
        decoys = add_decoy_blocks(spec, draw, colors[2:], keep, c.block_half, c.block_half_height, c.block_mass)
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors, exclude_colors=tuple(colors))
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(color_a=colors[0], color_b=colors[1]),
            affordance_geom_ids=(model.geom(BLOCKS[0]).id,), attributes={"color_a": colors[0], "color_b": colors[1]},
            state=PutBothInBowlState(block_half=MappingProxyType(halves), block_xy=MappingProxyType(starts),
                                     bowl_xy=bowl_xy, bowl_radius=bowl_r, bowl_floor_radius=r_floor,
                                     decoys=decoys, distractors=distractors),
        )

    # --- the step the current state asks for -------------------------------------------------------

    def _to_bowl(self, episode: Episode, block: str) -> tuple[np.ndarray, float]:
        """A block's position [m] and its xy distance to the bowl's centre [m] now."""
        pos = episode.data.xpos[body_id(episode, block)]
        return pos, float(np.hypot(*(pos[:2] - episode.state.bowl_xy)))

    def _inside(self, episode: Episode, block: str) -> bool:
        """The block's centre within the floor radius and below the rim top."""
        pos, dist = self._to_bowl(episode, block)
        return dist <= episode.state.bowl_floor_radius and pos[2] < TABLE_TOP_Z + self.config.bowl_height

    def _placed(self, episode: Episode) -> tuple[str, ...]:
        return tuple(b for b in BLOCKS if self._inside(episode, b))

    def _left(self, episode: Episode) -> tuple[str, ...]:
        """The named blocks still outside the bowl, in the instruction's order."""
        return tuple(b for b in BLOCKS if not self._inside(episode, b))

    def _next_block(self, episode: Episode) -> str:
        """The block the next step moves: the first one outside (the last one once both are in)."""
        return (*self._left(episode), BLOCKS[-1])[0]

    def _release_xy(self, episode: Episode, block: str) -> np.ndarray:
        """The free half of the bowl along world y: away from a block already inside, else the block's own side."""
        s = episode.state
        others = [b for b in self._placed(episode) if b != block]
        dy = float(self._to_bowl(episode, (others or [block])[0])[0][1] - s.bowl_xy[1])
        side = (1.0 if dy >= 0 else -1.0) * (-1.0 if others else 1.0)
        return s.bowl_xy + [0.0, side * self.config.slot_fraction * s.bowl_floor_radius]

    def affordance_for(self, episode: Episode) -> tuple[int, ...]:
        return (episode.model.geom(self._next_block(episode)).id,)

    def skill_params(self, episode: Episode) -> dict:
        c = self.config  # the rim height is a constant of the scene, not per-episode state
        return {"mode": "place", "place_height_m": c.bowl_height + c.release_above_rim_m, "grasp_height_frac": 0.4}

    def own_objects(self, episode: Episode) -> tuple:
        """Both named blocks, the bowl they go in, the decoy blocks."""
        m = episode.model
        blocks = tuple(scene_object(b, "block", "task_object", drawn_geoms(m, b)) for b in BLOCKS)
        return (*blocks, scene_object("bowl", "bowl", "reference", drawn_geoms(m, "bowl")),
                *placed_objects(m, episode.state.decoys))

    def expert(self, episode: Episode) -> Expert:
        block = self._next_block(episode)
        geom = block_grasp(episode, block, episode.state.block_half[block])
        return pick_place_expert(episode, geom, self._release_xy(episode, block), self.skill_params(episode))

    subgoals = tuple(
        g for k, prefix in enumerate(("first_", "second_"), start=1)
        for g in carry_subgoals(
            lambda task, ep: task._left(ep),
            rest_z=lambda task, ep, b: TABLE_TOP_Z + float(ep.state.block_half[b][2]),
            over_goal=lambda task, ep, b: task._to_bowl(ep, b)[1] <= ep.state.bowl_radius,
            placed=lambda task, ep, k=k: len(task._placed(ep)) >= k,
            placed_bodies=lambda task, ep: task._placed(ep), prefix=prefix))

    def evaluate(self, episode: Episode) -> Outcome:
        s, m, d = episode.state, episode.model, episode.data
        details, measure, done = {}, [], []
        for b in BLOCKS:
            pos, dist = self._to_bowl(episode, b)
            inside = self._inside(episode, b)
            released = not touches_robot(m, d, m.body(b).id, episode.robot.root_body)
            start = float(np.hypot(*(s.block_xy[b] - s.bowl_xy)))
            measure.append(1.0 if inside else float(np.clip((start - dist) / max(start - s.bowl_floor_radius, 1e-6),
                                                             0, 1)))
            done.append(inside and released)
            details[b] = {"dist_to_bowl_centre_m": round(dist, 4), "z_m": round(float(pos[2]), 4),
                          "inside": bool(inside), "released": bool(released)}
        return Outcome(success=bool(all(done)), measure=float(np.mean(measure)), details=details)


TASK = PutBothInBowl
