"""`EpisodeHooks`: the documented way for tools (benchmarks, recorders) to watch an episode run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import mujoco

ControlStepHook = Callable[[mujoco.MjModel, mujoco.MjData, float], None]


@dataclass
class EpisodeHooks:
    """Callbacks `run_episode` calls; they must not change the simulation (results stay the same).

    on_control_step: after each control step, after the task's own per-step update, with
        (model, data, sim time [s]); `data.ctrl` holds the command that step applied.
    """

    on_control_step: list[ControlStepHook] = field(default_factory=list)

    def control_step(self, model: mujoco.MjModel, data: mujoco.MjData, t: float) -> None:
        for hook in self.on_control_step:
            hook(model, data, t)
