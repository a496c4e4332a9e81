"""open_door: "Open the cabinet door".

A cabinet on the robot's -y side, its front turned towards the camera, with one overlay door hinged
on its robot-side edge (opening towards the robot) and a vertical bar handle near the free edge.
Skill `pull`: enclosure grasp of the bar, then a pull along the arc the trace shows, the TCP yaw
following the door. Success: hinge angle >= `success_angle_rad`.
Subgoals: reached, handle_grasped, opened_half (half the success angle), opened.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim2d3d.skills.pull import PullParams, pull_plan
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.cabinet import CabinetSpec, HandleSpec, add_carcass, add_door
from sim2d3d.tasks.distractors import Keepout, add_distractors
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import handle_subgoals

HERE = Path(__file__).resolve().parent

CARCASS_RGBA = ((0.92, 0.9, 0.86, 1), (0.82, 0.84, 0.86, 1), (0.7, 0.6, 0.5, 1))
FRONT_RGBA = ((0.55, 0.4, 0.28, 1), (0.3, 0.45, 0.6, 1), (0.45, 0.55, 0.4, 1),
              (0.6, 0.25, 0.2, 1))
HANDLE_RGBA = ((0.2, 0.2, 0.22, 1), (0.78, 0.78, 0.8, 1), (0.8, 0.65, 0.3, 1))


@dataclass(frozen=True)
class OpenDoorConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success threshold of open_door."""

    instruction: str = "Open the cabinet door"
    front_x: tuple[float, float] = (0.46, 0.54)  # cabinet front-centre position on the table
    front_y: tuple[float, float] = (-0.25, -0.21)
    front_yaw: tuple[float, float] = (0.2, 0.4)  # front normal from +y towards +x (the camera)
    width: tuple[float, float] = (0.26, 0.32)
    depth: tuple[float, float] = (0.2, 0.24)
    height: tuple[float, float] = (0.22, 0.28)
    plinth: tuple[float, float] = (0.03, 0.04)
    handle_length: tuple[float, float] = (0.07, 0.1)
    handle_radius: tuple[float, float] = (0.006, 0.007)
    handle_standoff: tuple[float, float] = (0.04, 0.046)
    handle_inset: tuple[float, float] = (0.035, 0.05)  # bar axis from the door's free edge
    max_angle_rad: float = 1.9
    pull_angle_rad: float = 1.3  # the expert opens the door this far
    arc_step_rad: float = 0.1  # expert trace sampling along the arc
    success_angle_rad: float = 0.87  # ~50 degrees

    def __post_init__(self):
        super().__post_init__()
        if not (0 < self.success_angle_rad < self.max_angle_rad and 0 < self.pull_angle_rad <= self.max_angle_rad):
            raise ValueError("need 0 < success_angle_rad < max_angle_rad and 0 < pull_angle_rad <= max_angle_rad")


@dataclass(frozen=True, kw_only=True)
class OpenDoorState(TaskState):
    """The cabinet and handle drawn, the hinge axis point [m] (world), the handle-bar axis point in
    the door frame [m] and the hinge joint's name."""

    cabinet: CabinetSpec
    handle: HandleSpec
    hinge_world: np.ndarray
    handle_in_door: np.ndarray
    joint: str


class OpenDoor(Task, name="open_door", skill="pull", config=OpenDoorConfig, state=OpenDoorState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        cab = CabinetSpec(
            pos_xy=(draw.uniform(c.front_x), draw.uniform(c.front_y)),
            front_yaw_rad=draw.uniform(c.front_yaw),
            width=draw.uniform(c.width),
            depth=draw.uniform(c.depth),
            height=draw.uniform(c.height),
            plinth=draw.uniform(c.plinth),
            carcass_rgba=draw.choice(CARCASS_RGBA),
            front_rgba=draw.choice(FRONT_RGBA),
        )
        handle = HandleSpec(length=draw.uniform(c.handle_length), radius=draw.uniform(c.handle_radius),
                            standoff=draw.uniform(c.handle_standoff), rgba=draw.choice(HANDLE_RGBA))
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        body = add_carcass(spec, cab)
        door = add_door(body, cab, handle, "door", c.max_angle_rad, handle_inset=draw.uniform(c.handle_inset))
        hinge_w = cab.to_world(door["hinge_local"])
        reach = float(np.hypot(*door["handle_in_door"][:2]))
        centre = cab.to_world([0, -cab.depth / 2, 0])[:2]
        keep = [Keepout(*centre, float(np.hypot(cab.width, cab.depth)) / 2 + 0.03),
                Keepout(*hinge_w[:2], reach + 0.12)]
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction,
            affordance_geom_ids=tuple(model.geom(g).id for g in door["handle_geoms"]),
            state=OpenDoorState(cabinet=cab, handle=handle, hinge_world=hinge_w,
                                handle_in_door=np.asarray(door["handle_in_door"], float), joint=door["joint"],
                                distractors=distractors),
        )

    def handle_arc(self, episode: Episode, grasp_below_top: float,
                   from_angle_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Bar-axis points at the grasp height along the door's opening arc from hinge angle
        `from_angle_rad` (the door as it is now) to `pull_angle_rad` (at least one arc step), and the
        door normal there."""
        s, c = episode.state, self.config
        hx, hy, hz = s.handle_in_door
        z = TABLE_TOP_Z + s.cabinet.plinth + hz + s.handle.length / 2 - grasp_below_top
        a0 = float(from_angle_rad)
        a1 = max(c.pull_angle_rad, a0 + c.arc_step_rad)
        n = max(2, int(np.ceil((a1 - a0) / c.arc_step_rad)) + 1)
        ang = -s.cabinet.front_yaw_rad + np.linspace(a0, a1, n)
        r, phi = float(np.hypot(hx, hy)), float(np.arctan2(hy, hx))
        path = np.column_stack([s.hinge_world[0] + r * np.cos(ang + phi), s.hinge_world[1] + r * np.sin(ang + phi),
                                np.full(n, z)])
        normal = np.column_stack([-np.sin(ang), np.cos(ang), np.zeros(n)])  # the door's outward normal
        return path, normal

    def own_objects(self, episode: Episode) -> tuple:
        """The door, its handle (the affordance), the cabinet."""
        m = episode.model
        return (scene_object("door", "door", "task_object", drawn_geoms(m, "door")),
                scene_object("door_handle", "handle", "task_object", episode.affordance_geom_ids),
                scene_object("cabinet", "cabinet", "furniture", drawn_geoms(m, "cabinet")))

    def expert(self, episode: Episode) -> Expert:
        p = PullParams.resolve(self.skill_params(episode))
        path, normal = self.handle_arc(episode, p.grasp_below_top_m, self.angle(episode))  # from the door's angle now
        plan = pull_plan(path, normal, p, retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=path)

    def skill_params(self, episode: Episode) -> dict:
        """The handle design's typical standoff (the range's middle, not this seed's value)."""
        return {"handle_standoff_m": float(np.mean(self.config.handle_standoff))}

    subgoals = handle_subgoals(opened=lambda task, ep: task.angle(ep) / task.config.success_angle_rad)

    def angle(self, episode: Episode) -> float:
        m, d = episode.model, episode.data
        return float(d.qpos[m.jnt_qposadr[m.joint(episode.state.joint).id]])

    def evaluate(self, episode: Episode) -> Outcome:
        a = self.angle(episode)
        thr = self.config.success_angle_rad
        return Outcome(a >= thr, float(np.clip(a / thr, 0.0, 1.0)),
                       {"hinge_angle_deg": round(float(np.degrees(a)), 2), "threshold_deg": round(float(np.degrees(thr)), 2)})


TASK = OpenDoor
