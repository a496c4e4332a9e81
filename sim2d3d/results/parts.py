"""The parts an episode's record and each of its rounds hold: parse, 2D geometry, execution, objects in view.

`EpisodeResult` (:mod:`sim2d3d.results.record`) and `RoundResult` (:mod:`sim2d3d.results.round`)
both hold them and read them back from dicts with :func:`nested`.
"""

from __future__ import annotations

from typing import NamedTuple


class ParseInfo(NamedTuple):
    """What the parser made of the answer: its category, every problem it saw, the convention read."""

    failure: str = "none"
    failures: tuple[str, ...] = ()
    convention: str = ""


class Geometry2D(NamedTuple):
    """A box (xyxy) and a trace ((N, 2) as lists) in `convention` (always `norm1000` in records)."""

    box: list | None
    trace: list | None
    convention: str = "norm1000"


class ExecutionInfo(NamedTuple):
    """How the executed plan went: the controller's status and its step counts."""

    status: str
    sim_time_s: float = 0.0
    n_ik_solves: int = 0
    n_physics_steps: int = 0


class ObjectInView(NamedTuple):
    """An object the prompt image shows: name, category noun, role (`tasks.scene_objects.ROLES`), its
    visible box xyxy in canonical [0,1000) (`box`, like the ground truth's) and in pixels (`box_px`:
    [x0, y0, x1 + 1, y1 + 1] of its extreme pixels), and how many pixels show it (`pixels`)."""

    name: str
    category: str
    role: str
    box: list
    box_px: list
    pixels: int


def nested(cls, value):
    """`value` (None, a `cls`, a dict of its fields or a sequence) as a `cls` NamedTuple; unknown keys dropped."""
    if value is None or isinstance(value, cls):
        return value
    if isinstance(value, dict):
        known = {k: v for k, v in value.items() if k in cls._fields}
        if "failures" in known:
            known["failures"] = tuple(known["failures"] or ())
        return cls(**known)
    return cls(*value)
