"""Skill interface and registry: new tasks reuse a skill by name, not a new pipeline."""

from __future__ import annotations

import abc
from typing import NamedTuple

from sim2d3d.execute.plan import Plan
from sim2d3d.lift.depth import LiftResult


class SkillPlan(NamedTuple):
    """A skill's output: the plan to execute, the planned TCP polyline (N, 3) [m], and flags."""

    plan: Plan
    path_world: object  # np.ndarray (N, 3)
    flags: tuple[str, ...]
    failure: str  # "none" or an episode failure category (e.g. "unreachable") found at planning


class Skill(abc.ABC):
    """Maps (lifted box + trace, task parameters) to a plan, using only observable information."""

    name: str = ""

    @abc.abstractmethod
    def plan(self, lift: LiftResult, params: dict) -> SkillPlan:
        """Plan from a lifted answer; never raises on bad input, flags it instead."""


SKILLS: dict[str, Skill] = {}


def register(skill: Skill) -> Skill:
    """Adds a skill instance to the registry under its name."""
    SKILLS[skill.name] = skill
    return skill


def _import_all() -> None:
    """Imports every module of this package, so each skill registers itself."""
    import importlib
    import pkgutil

    import sim2d3d.skills as pkg

    for info in pkgutil.iter_modules(pkg.__path__):
        importlib.import_module(f"sim2d3d.skills.{info.name}")


def get_skill(name: str) -> Skill:
    """The registered skill `name`; the error names the valid choices."""
    _import_all()
    if name not in SKILLS:
        raise ValueError(f"skill {name!r} not one of {tuple(sorted(SKILLS))}")
    return SKILLS[name]
