"""Named suites of scenes a user sweeps at once (`scenes=suite:<name>`), each a rule over the registry,
so a task declared later joins the suites its data puts it in:

- `scenes`: the hand-written scenes (scenes/<name>/task.py);
- `pick_place`: every task declared from the pick_place family;
- `spatial`: the declared pick_place and push_to tasks whose relations all place the item beside the
  reference (next_to, left_of, right_of, in_front_of, behind);
- `containers`: those whose relations all put it in or on the reference;
- `pick_up`, `stack`, `push_to`, `press`, `open`, `close`, `turn`, `slide`, `wipe`, `insert`: every task declared from that family;
- `open_close`: every task declared from the open or the close family (a drawer or a door);
- `articulated`: every task, hand-written or declared, whose skill moves an articulated part (press a
  button, pull a drawer or a door open, push one closed, turn a lever, slide a lid: `ARTICULATED_SKILLS`);
- `sequence`: every task declared from the sequence family (two or three steps in a row);
- `long_horizon`: every task, hand-written or declared, of more than one step (`min_rounds` > 1);
- `families`: every declared task, of any family.
"""

from __future__ import annotations

from sim2d3d.families.relations import SIDE_RELATIONS

BESIDE = frozenset({"next_to", *SIDE_RELATIONS})
ARTICULATED_SKILLS = ("press", "pull", "close", "turn", "slide")
"""The skills that move a part on a joint (a button's slide, a drawer's slide, a door's hinge, a lever's
hinge, a lid's slide)."""


def _family(cls) -> str:
    return getattr(cls, "family", "") if getattr(cls, "declared_in", None) else ""


def _relations(cls) -> frozenset:
    return frozenset(cls.config_class().relations)


SUITES = {
    "scenes": lambda cls: not getattr(cls, "declared_in", None),
    "pick_place": lambda cls: _family(cls) == "pick_place",
    "spatial": lambda cls: _family(cls) in ("pick_place", "push_to") and _relations(cls) <= BESIDE,
    "containers": lambda cls: _family(cls) == "pick_place" and _relations(cls) <= {"in", "on"},
    "pick_up": lambda cls: _family(cls) == "pick_up",
    "stack": lambda cls: _family(cls) == "stack",
    "push_to": lambda cls: _family(cls) == "push_to",
    "press": lambda cls: _family(cls) == "press",
    "open": lambda cls: _family(cls) == "open",
    "close": lambda cls: _family(cls) == "close",
    "turn": lambda cls: _family(cls) == "turn",
    "slide": lambda cls: _family(cls) == "slide",
    "wipe": lambda cls: _family(cls) == "wipe",
    "insert": lambda cls: _family(cls) == "insert",
    "open_close": lambda cls: _family(cls) in ("open", "close"),
    "articulated": lambda cls: cls.skill in ARTICULATED_SKILLS,
    "sequence": lambda cls: _family(cls) == "sequence",
    "long_horizon": lambda cls: cls.min_rounds > 1,
    "families": lambda cls: bool(_family(cls)),
}
"""Suite name -> its rule on a registered task class."""


def suite_scenes(name: str) -> list[str]:
    """The registered scenes of suite `name`, sorted; ValueError naming the suites for another name."""
    from sim2d3d.tasks.registry import scene_names, task_class

    if name not in SUITES:
        raise ValueError(f"suite {name!r} not one of {', '.join(SUITES)}")
    return [n for n in scene_names() if SUITES[name](task_class(n))]
