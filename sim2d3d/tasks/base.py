"""Task interface: a seeded scene, its privileged expert, its ground truth and its success test.

A task owns everything that is specific to one tabletop scene; the pipeline (render → prompt →
policy → parse → lift → skill → execute → score) is the same for every task.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import mujoco
import numpy as np

from sim2d3d.execute.plan import Plan

TABLE_TOP_Z = 0.0
"""Height of the table surface in the world frame [m]; every scene shares it."""


class Expert(NamedTuple):
    """The scripted expert: its plan and the TCP polyline (N, 3) [m] the ground-truth trace is made of."""

    plan: Plan
    trace_world: np.ndarray


class Outcome(NamedTuple):
    """Physical task result: success and a progress measure in [0, 1]."""

    success: bool
    progress: float
    details: dict


@dataclass
class Episode:
    """One seeded instance of a task: compiled model, state and privileged facts."""

    task_name: str
    seed: int
    instruction: str
    model: mujoco.MjModel
    data: mujoco.MjData
    robot: Any  # sim2d3d.robot.RobotInfo
    camera: str
    affordance_geom_ids: tuple[int, ...]
    attributes: dict = field(default_factory=dict)  # e.g. {"color": "yellow"}
    state: dict = field(default_factory=dict)  # privileged, task-specific (poses, sizes, ...)


class Task(abc.ABC):
    """A registered scene. Subclasses live in `scenes/<name>/task.py` next to their MJCF.

    `config_class` is the task's frozen dataclass config (instruction template, palette,
    randomization ranges, thresholds, `horizon_s`, `camera_jitter`), defined next to it.
    """

    name: str = ""
    skill: str = ""
    camera: str = "front"
    config_class: type | None = None

    def __init__(self, config=None):
        if self.config_class is None:
            raise TypeError(f"{type(self).__name__} must set config_class")
        self.config = config if config is not None else self.config_class()

    def compose(self, spec: mujoco.MjSpec, rng: np.random.Generator, robot_kind: str, robot_path: str | None):
        """Light jitter (and camera jitter when the config asks for it), then the robot.

        Returns (model, data, RobotInfo) at the home pose.
        """
        from sim2d3d.tasks.scene import compose_with_robot, jitter_camera, jitter_lights

        jitter_lights(spec, rng)
        if getattr(self.config, "camera_jitter", False):
            jitter_camera(spec, self.camera, rng)
        return compose_with_robot(spec, robot_kind, robot_path)

    @abc.abstractmethod
    def build(self, seed: int, robot_kind: str = "ours", robot_path: str | None = None) -> Episode:
        """Compile a seeded instance with the robot at home."""

    @abc.abstractmethod
    def expert(self, episode: Episode) -> Expert:
        """A TCP plan from privileged state that solves the task, and the path its trace shows."""

    @abc.abstractmethod
    def skill_params(self, episode: Episode) -> dict:
        """Parameters the task's skill needs beyond the lifted answer (non-privileged)."""

    def on_control_step(self, episode: Episode) -> None:
        """Called after each control step (e.g. to erase wiped stain)."""

    @abc.abstractmethod
    def evaluate(self, episode: Episode) -> Outcome:
        """Success predicate and progress measure on the current state."""

    @property
    def horizon_s(self) -> float:
        """Simulated-time budget for one episode [s] (the config's `horizon_s`, else 30)."""
        return float(getattr(self.config, "horizon_s", 30.0))


def rng_for(task_name: str, seed: int) -> np.random.Generator:
    """Seeded generator independent of call order and worker count."""
    key = [int(b) for b in task_name.encode()]
    return np.random.default_rng(np.random.SeedSequence([seed, *key]))
