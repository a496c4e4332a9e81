"""Task families: one module per family (its config, expert, success predicate and subgoals written
against object roles), and tasks declared as data (`scenes/<task>/task.yaml`, see `declared`).

`FAMILIES` names each family's base task class; docs/tasks.md lists the families and their tasks.
"""

from __future__ import annotations

import importlib

FAMILIES = {"pick_place": "sim2d3d.families.pick_place:PickPlaceTask",
            "pick_up": "sim2d3d.families.pick_up:PickUpTask",
            "stack": "sim2d3d.families.stack:StackTask",
            "push_to": "sim2d3d.families.push_to:PushToTask",
            "press": "sim2d3d.families.press:PressTask",
            "open": "sim2d3d.families.open_close:OpenTask",
            "close": "sim2d3d.families.open_close:CloseTask",
            "turn": "sim2d3d.families.turn:TurnTask",
            "slide": "sim2d3d.families.slide:SlideTask",
            "sequence": "sim2d3d.families.sequence:SequenceTask",
            "wipe": "sim2d3d.families.wipe:WipeTask",
            "insert": "sim2d3d.families.insert:InsertTask"}
"""Family name -> "module:class" of its base task (a Task subclass without a name)."""


def family_base(name: str):
    """The base task class of family `name`; the error names the valid families."""
    if name not in FAMILIES:
        raise ValueError(f"family {name!r} not one of {tuple(FAMILIES)}")
    module, _, cls = FAMILIES[name].partition(":")
    return getattr(importlib.import_module(module), cls)
