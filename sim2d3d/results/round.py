"""`RoundResult`: what one round of an episode did (`rounds=K`: look, answer, act, up to K times).

An episode's record holds one per round played (`EpisodeResult.rounds`) and `success_round`, the
first round after which the task was done. Each round is scored against its own ground truth: the
expert's plan from the state that round started in, seen in that round's image.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from sim2d3d.results.failure import Failure
from sim2d3d.results.parts import ExecutionInfo, Geometry2D, ObjectInView, ParseInfo, nested
from sim2d3d.results.schema import check_round


@dataclass(frozen=True)
class RoundResult:
    """One round: its answer and parse, open-loop metrics against this round's ground truth, the lift /
    skill / record flags, how execution went, and the task's subgoals, progress, measure and success after it.

    `index` counts from 1. `failure` is the round's own category (`none`: its plan ran to the end).
    `progress` derives from the subgoals (see `EpisodeResult`), `measure` is the task's physical one.
    """

    index: int
    skill: str = ""  # the skill that planned this round's step ("" in records written before it was kept)
    failure: Failure = Failure.NONE
    failure_detail: str = ""
    success: bool = False
    progress: float = 0.0
    measure: float | None = None  # the task's physical measure in [0, 1] (None: a record older than it)
    answers: tuple = ()
    parse: object = None  # ParseInfo | None (None: the expert's plan, nothing parsed)
    metrics: dict = field(default_factory=dict)
    ground_truth: object = None  # Geometry2D of this round
    prediction: object = None  # Geometry2D | None
    lift_flags: tuple[str, ...] = ()
    lift_depth: dict | None = None  # the answer's own depth per trace point vs the surface (None: a 2D answer)
    skill_flags: tuple[str, ...] = ()
    flags: tuple[str, ...] = ()
    execution: object = None  # ExecutionInfo | None (None: nothing was executed this round)
    subgoals: dict = field(default_factory=dict)
    outcome: dict = field(default_factory=dict)
    objects: tuple = ()  # ObjectInView: what this round's prompt image shows (records before schema 5: none)

    def __post_init__(self):
        object.__setattr__(self, "index", int(self.index))
        object.__setattr__(self, "failure", Failure.parse(self.failure))
        for name in ("answers", "lift_flags", "skill_flags", "flags"):
            object.__setattr__(self, name, tuple(getattr(self, name) or ()))
        for name, cls in (("parse", ParseInfo), ("ground_truth", Geometry2D), ("prediction", Geometry2D),
                          ("execution", ExecutionInfo)):
            object.__setattr__(self, name, nested(cls, getattr(self, name)))
        object.__setattr__(self, "objects", tuple(nested(ObjectInView, o) for o in self.objects or ()))

    def as_raw(self) -> dict:
        """Its fields as a dict, the nested records as dicts (json_safe makes the rest plain)."""
        raw = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for name in ("parse", "ground_truth", "prediction", "execution"):
            if raw[name] is not None:
                raw[name] = raw[name]._asdict()
        raw["objects"] = [o._asdict() for o in self.objects]
        return raw

    @classmethod
    def from_dict(cls, data: dict) -> "RoundResult":
        """One round as `as_raw` / a record file holds it, every field type-checked (`results.schema`)."""
        return cls(**check_round(data))


def first_success_round(rounds) -> int | None:
    """The index of the first round after which the task was done, or None."""
    return next((r.index for r in rounds if r.success), None)
