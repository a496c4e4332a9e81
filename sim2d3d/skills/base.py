"""Skill interface and registry: new tasks reuse a skill by name, not a new pipeline.

One rule for skill parameters: each skill declares `params_class`, a frozen dataclass deriving from
`SkillParams`; a task's `skill_params` overrides its defaults. An unknown key or an invalid value
**raises ValueError** naming the valid fields. Skill parameters are written by task code, not typed
by users, so a typo is a bug to fix at once, never a flag on an episode that quietly runs with the
defaults. Bad *input* (a short trace, an empty box, rays that miss) is the policy's doing and is
flagged in the `SkillPlan`, never raised.

Robot facts (where to retreat after the motion) come from the `RobotInfo` passed to `Skill.plan`.
"""

from __future__ import annotations

import abc
import dataclasses
from typing import TYPE_CHECKING, Any, Iterable, Mapping, NamedTuple

import numpy as np

from sim2d3d.execute.plan import Plan, Waypoint
from sim2d3d.lift.depth import LiftResult
from sim2d3d.results import Failure

if TYPE_CHECKING:
    from sim2d3d.robot.loader import RobotInfo


class SkillPlan(NamedTuple):
    """A skill's output: the plan to execute, the planned TCP polyline (N, 3) [m], and flags."""

    plan: Plan
    path_world: object  # np.ndarray (N, 3)
    flags: tuple[str, ...]
    failure: Failure  # Failure.NONE, or the episode failure category found at planning

    @classmethod
    def failed(cls, failure: Failure, flags: Iterable[str]) -> "SkillPlan":
        """No plan: the episode fails at planning with `failure` (e.g. Failure.INVALID_OUTPUT)."""
        return cls((), np.zeros((0, 3)), tuple(flags), Failure.parse(failure))


class SkillParams:
    """Base of the skills' frozen parameter dataclasses: the override rule and positivity checks.

    Subclasses name the fields that must be > 0 in the class attribute `positive`.
    """

    positive: tuple[str, ...] = ()

    def __post_init__(self):
        for k in self.positive:
            if not getattr(self, k) > 0:
                raise ValueError(f"{type(self).__name__}.{k} must be > 0, got {getattr(self, k)}")

    @classmethod
    def resolve(cls, overrides: Mapping[str, Any] | None = None):
        """The defaults with `overrides` applied; an unknown key raises ValueError naming the valid ones."""
        overrides = dict(overrides or {})
        names = sorted(f.name for f in dataclasses.fields(cls))
        bad = sorted(set(overrides) - set(names))
        if bad:
            raise ValueError(f"unknown {cls.__name__} fields {bad}; valid: {names}")
        return cls(**overrides)


def has_trace(lift: LiftResult) -> bool:
    """Whether the answer's trace has the two points (start, end) every skill needs."""
    return lift.trace_px is not None and len(lift.trace_px) >= 2


def retreat(retreat_world, quat: np.ndarray, gripper: float, speed: float) -> Waypoint:
    """The last waypoint of every skill: the TCP out of the camera's view at `retreat_world` [m]."""
    return Waypoint(np.array(retreat_world, float), quat, gripper, speed, 0.0)


class Skill(abc.ABC):
    """Maps (lifted box + trace, task parameters, robot) to a plan, using only observable information."""

    name: str = ""
    params_class: type[SkillParams] = SkillParams
    refine_box_min_height_m: float | None = None  # `execution.assist=refined` snaps the box to the region
    # this far above the support nearest its centre (lift.refine); None: the box is used as given
    refine_box_measure: str = "height"  # "above the support" is world height, or "protrusion" from a front
    refine_box_max_area_ratio: float = 4.0  # a region over this many times the box's area is searched on top of

    def resolve_params(self, overrides: Mapping[str, Any] | None) -> SkillParams:
        """This skill's parameters with a task's overrides (see the module docstring for the rule)."""
        return self.params_class.resolve(overrides)

    def plan(self, lift: LiftResult, params: Mapping[str, Any] | None, robot: "RobotInfo", *,
             assist: str = "literal") -> SkillPlan:
        """Plan from a lifted answer. Raises ValueError on bad params; flags bad input instead.

        A trace without its two points (start, end) fails here for every skill (``trace_too_short``).
        `assist="refined"` plans with `plan_refined` (what a deployed stack adds, from observations only).
        """
        p = self.resolve_params(params)
        if not has_trace(lift):
            return SkillPlan.failed(Failure.INVALID_OUTPUT, (*self.flags_without_trace(lift, p), "trace_too_short"))
        return self.plan_refined(lift, p, robot) if assist == "refined" else self.plan_with(lift, p, robot)

    def plan_refined(self, lift: LiftResult, p: SkillParams, robot: "RobotInfo") -> SkillPlan:
        """`execution.assist=refined`'s plan (default: `plan_with`; the refined lift does the rest)."""
        return self.plan_with(lift, p, robot)

    def flags_without_trace(self, lift: LiftResult, p: SkillParams) -> tuple[str, ...]:
        """What a skill reports besides ``trace_too_short`` when the trace is too short (default: nothing)."""
        return ()

    @abc.abstractmethod
    def plan_with(self, lift: LiftResult, p: SkillParams, robot: "RobotInfo") -> SkillPlan:
        """Plan with resolved parameters and a trace of two or more points; never raises on bad
        input, flags it instead."""


SKILLS: dict[str, Skill] = {}


def register(skill: Skill) -> Skill:
    """Adds a skill instance to the registry under its name."""
    SKILLS[skill.name] = skill
    return skill


def _import_all() -> None:
    """Imports every module of this package, so each skill registers itself."""
    import importlib
    import pkgutil
    from pathlib import Path

    for info in pkgutil.iter_modules([str(Path(__file__).parent)]):  # this package's folder
        importlib.import_module(f"sim2d3d.skills.{info.name}")


def get_skill(name: str) -> Skill:
    """The registered skill `name`; the error names the valid choices."""
    _import_all()
    if name not in SKILLS:
        raise ValueError(f"skill {name!r} not one of {tuple(sorted(SKILLS))}")
    return SKILLS[name]
