"""push_to_target: "Push the {color} block to the {target_color} mark".

A block rests on the table among thin coloured marks (the named one and decoys of other colours);
the Panda pushes it with its closed fingers. Success: the block's centre ends within
`success_radius_m` of the named mark's centre.
Subgoals: reached, contacted, moved (2 cm), halfway (to the success radius), at_target.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim2d3d.skills.push import PushParams, push_plan, push_start_xy, push_stop_xy
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Placed, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.scene_objects import drawn_geoms, named_geoms, placed_objects, scene_object
from sim2d3d.tasks.subgoals import Subgoal, body_geoms, robot_touches_geoms, tcp_near_body

HERE = Path(__file__).resolve().parent
MOVED_M = 0.02  # subgoal `moved`: the block's centre this far from its start [m]


@dataclass(frozen=True)
class PushToTargetConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success threshold of push_to_target."""

    instruction: str = "Push the {color} block to the {target_color} mark"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    block_size_xy: tuple[float, float] = (0.04, 0.05)  # side of the (nearly square) footprint
    block_height: tuple[float, float] = (0.035, 0.05)
    block_mass: float = 0.15
    block_friction: float = 0.5
    block_x: tuple[float, float] = (0.42, 0.58)
    block_y: tuple[float, float] = (-0.15, 0.15)
    block_yaw_off: tuple[float, float] = (-0.3, 0.3)  # block yaw relative to the push direction
    push_distance: tuple[float, float] = (0.12, 0.2)  # block centre -> target mark centre
    target_x: tuple[float, float] = (0.36, 0.66)
    target_abs_y: float = 0.24
    start_x: tuple[float, float] = (0.3, 0.7)  # where the TCP must be able to start behind the block
    mark_radius: tuple[float, float] = (0.028, 0.034)
    mark_thickness: float = 0.001
    n_decoys: tuple[int, int] = (1, 2)  # decoy marks of other colours (inclusive range)
    decoy_x: tuple[float, float] = (0.33, 0.68)
    decoy_abs_y: float = 0.27
    success_radius_m: float = 0.03


@dataclass(frozen=True, kw_only=True)
class PushToTargetState(TaskState):
    """The block (size x, y, height [m], start xy, yaw, body id), the push direction [rad], the named
    mark's centre and the marks' radius [m], and the decoy marks."""

    block_size: np.ndarray
    block_xy0: np.ndarray
    block_yaw: float
    push_angle: float
    target_xy: np.ndarray
    mark_radius: float
    decoys: tuple[Placed, ...]
    block_body: int


class PushToTarget(Task, name="push_to_target", skill="push", config=PushToTargetConfig, state=PushToTargetState):

    def __init__(self, config: PushToTargetConfig | None = None):
        super().__init__(config)
        self.push = PushParams()

    def _layout(self, rng: np.random.Generator, half_x: float):
        """Block centre, push direction and target mark centre inside the reachable workspace."""
        c = self.config
        for _ in range(1000):
            block = np.array([rng.uniform(*c.block_x), rng.uniform(*c.block_y)])
            ang = rng.uniform(-np.pi, np.pi)
            d = np.array([np.cos(ang), np.sin(ang)])
            target = block + d * rng.uniform(*c.push_distance)
            start = push_start_xy(block, d, half_x, self.push)
            if (c.target_x[0] <= target[0] <= c.target_x[1] and abs(target[1]) <= c.target_abs_y
                    and c.start_x[0] <= start[0] <= c.start_x[1]):
                return block, ang, target
        raise RuntimeError("no push layout found: check the PushToTargetConfig ranges")

    def _decoys(self, rng, n: int, block, target, radius: float) -> list[np.ndarray]:
        """Decoy mark centres away from the target, the block and the push lane."""
        c = self.config
        placed: list[np.ndarray] = []
        for _ in range(400):
            if len(placed) == n:
                break
            p = np.array([rng.uniform(*c.decoy_x), rng.uniform(-c.decoy_abs_y, c.decoy_abs_y)])
            seg = target - block
            t = np.clip(np.dot(p - block, seg) / np.dot(seg, seg), 0.0, 1.0)
            lane = np.linalg.norm(p - (block + t * seg))
            if (np.linalg.norm(p - target) > 0.1 and lane > radius + 0.06
                    and all(np.linalg.norm(p - q) > 2 * radius + 0.03 for q in placed)):
                placed.append(p)
        return placed

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        n_dec = int(draw.rng.integers(c.n_decoys[0], c.n_decoys[1] + 1))
        color, target_color, *decoy_colors = palette.pick(draw.rng, c.colors, k=2 + n_dec)
        size = np.array([draw.uniform(c.block_size_xy), draw.uniform(c.block_size_xy), draw.uniform(c.block_height)])
        block_xy, push_ang, target_xy = self._layout(draw.rng, size[0] / 2)
        yaw = push_ang + draw.uniform(c.block_yaw_off)  # block local x roughly along the push
        radius = draw.uniform(c.mark_radius)
        decoys = self._decoys(draw.rng, n_dec, block_xy, target_xy, radius)

        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        body = spec.worldbody.add_body(name="block", pos=[*block_xy, TABLE_TOP_Z + size[2] / 2],
                                       quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
        body.add_freejoint(name="block_free")
        body.add_geom(name="block", type=mujoco.mjtGeom.mjGEOM_BOX, size=(size / 2).tolist(),
                      rgba=palette.rgba(color), mass=c.block_mass,
                      friction=[c.block_friction, 0.005, 0.0001], group=0)
        marks = [("target", target_xy, target_color)] + [
            (f"decoy{k}", xy, col) for k, (xy, col) in enumerate(zip(decoys, decoy_colors))]
        for name, xy, col in marks:
            spec.worldbody.add_geom(
                name=f"mark_{name}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, c.mark_thickness / 2, 0],
                pos=[*xy, TABLE_TOP_Z + c.mark_thickness / 2], rgba=palette.rgba(col), group=1,
                contype=0, conaffinity=0)
        d = np.array([np.cos(push_ang), np.sin(push_ang)])
        keep = [Keepout(*block_xy, 0.08), Keepout(*target_xy, radius + 0.06)]
        keep += [Keepout(*xy, radius + 0.03) for xy in decoys]
        keep += segment_keepouts(block_xy - 0.06 * d, target_xy + 0.03 * d, 0.08)
        used = (color, target_color, *decoy_colors[: len(decoys)])
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors, exclude_colors=used)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)

        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(color=color, target_color=target_color),
            affordance_geom_ids=(model.geom("block").id,),
            attributes={"color": color, "target_color": target_color},
            state=PushToTargetState(
                block_size=size, block_xy0=block_xy, block_yaw=yaw, push_angle=push_ang, target_xy=target_xy,
                mark_radius=radius, block_body=model.body("block").id, distractors=distractors,
                decoys=tuple(Placed(f"mark_decoy{k}", "disc", col, tuple(xy.round(4).tolist()))
                             for k, (xy, col) in enumerate(zip(decoys, decoy_colors)))),
        )

    def replan_state(self, episode: Episode) -> PushToTargetState:
        """The block where it is now, pushed straight at the mark from there."""
        s = episode.state
        xy = self._block_xy(episode)
        d = s.target_xy - xy
        return dataclasses.replace(s, block_xy0=xy, push_angle=float(np.arctan2(d[1], d[0])))

    def own_objects(self, episode: Episode) -> tuple:
        """The block, the target mark it is pushed onto, the decoy marks."""
        m = episode.model
        return (scene_object("block", "block", "task_object", drawn_geoms(m, "block")),
                scene_object("mark_target", "mark", "reference", named_geoms(m, "mark_target")),
                *placed_objects(m, episode.state.decoys))

    def expert(self, episode: Episode) -> Expert:
        s, p = episode.state, self.push
        d = np.array([np.cos(s.push_angle), np.sin(s.push_angle)])
        half = float(s.block_size[0]) / 2  # the face that ends up against the fingers
        start = push_start_xy(s.block_xy0, d, half, p)
        end = push_stop_xy(s.target_xy, d, half, p)
        plan, trace = push_plan(start, end, TABLE_TOP_Z + float(s.block_size[2]), TABLE_TOP_Z, p,
                                retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    subgoals = (
        Subgoal("reached", lambda task, ep: tcp_near_body(ep, ep.state.block_body)),
        Subgoal("contacted", lambda task, ep: robot_touches_geoms(ep, body_geoms(ep, ep.state.block_body))),
        Subgoal("moved", lambda task, ep: np.linalg.norm(task._block_xy(ep) - ep.state.block_xy0) >= MOVED_M),
        Subgoal("halfway", lambda task, ep: task._to_target(ep) <= 0.5),
        Subgoal("at_target", lambda task, ep: task._to_target(ep) <= 0.0),
    )

    def _to_target(self, episode: Episode) -> float:
        """The block's distance to the mark beyond the success radius, over the start's (0: arrived)."""
        s, r = episode.state, self.config.success_radius_m
        dist = float(np.linalg.norm(self._block_xy(episode) - s.target_xy))
        return (dist - r) / max(float(np.linalg.norm(s.block_xy0 - s.target_xy)) - r, 1e-6)

    def _block_xy(self, episode: Episode) -> np.ndarray:
        return episode.data.xpos[episode.state.block_body, :2].copy()

    def evaluate(self, episode: Episode) -> Outcome:
        s = episode.state
        xy = self._block_xy(episode)
        dist = float(np.linalg.norm(xy - s.target_xy))
        dist0 = float(np.linalg.norm(s.block_xy0 - s.target_xy))
        r = self.config.success_radius_m
        measure = float(np.clip(1.0 - (dist - r) / max(dist0 - r, 1e-6), 0.0, 1.0))  # 1 inside the radius
        return Outcome(
            success=dist <= self.config.success_radius_m,
            measure=measure,
            details={"distance_to_target_m": round(dist, 4), "initial_distance_m": round(dist0, 4),
                     "block_xy": xy.round(4).tolist()},
        )


TASK = PushToTarget
