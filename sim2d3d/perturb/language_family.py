"""`perturb.language` for the tasks of a family (sim2d3d.families): their frames are made here, not
written per task in language_bank.yaml, since a family task's sentence is its template with the
relation's words (`relations.WORDS`) and any of its items and references.

The frame of a sentence template ("Put the {item} in the {reference}") paraphrases it as the bank's
scene frames do: `plain.in` starts with the sentence itself, then the relation said other ways
(`RELATION_WORDS`: "into", "inside"; held-out ones in `plain.out`); `reordered` moves the reference
first or says "pick up ... and put it ...". Its things: the item (`state.item`, scene object "item")
and the reference (`state.reference`, "reference"), both standing on the table.

The other verbs' families have their own frames, their verbs from the bank's groups (`frame_for`):
push_to ("Push the {item} onto the {reference}": the push group, the relation said other ways as
above), press ("Press the {button}": the press group; the button a panel's, no library object) and
open / close ("Open the {part} of the {cabinet}": the open_drawer / open_door / close group; the part a
drawer or door of the library unit, `furniture.DRAWER_UNIT` / the cupboard's `cabinet_door`).
"""

from __future__ import annotations

import functools

from sim2d3d.perturb.language_bank import Frame, Parts, Thing

RELATION_WORDS = {
    "in": (("in", "into", "inside"), ("within",)),
    "on": (("on", "onto", "on top of"), ("upon",)),
    "next_to": (("next to", "beside"), ("alongside",)),
    "left_of": (("to the left of", "on the left of"), ("left of",)),
    "right_of": (("to the right of", "on the right of"), ("right of",)),
    "in_front_of": (("in front of",), ("before",)),
    "behind": (("behind", "in back of"), ("at the back of",)),
}
"""Per relation: (words split=in may say it with, the first as the template says it; held-out words)."""

_THINGS = {"item": Thing("{item}", "state.item", "", "item", "task_object", True, Parts((), ())),
           "reference": Thing("{reference}", "state.reference", "", "reference", "reference", True, Parts((), ()))}


@functools.lru_cache(maxsize=None)
def family_frame(sentence: str, relation: str) -> Frame:
    """The frame of a family task's sentence template (the relation's words filled in) for `relation`."""
    if relation not in RELATION_WORDS:
        raise ValueError(f"perturb.language: relation {relation!r} not one of {tuple(RELATION_WORDS)}")
    inside, held = RELATION_WORDS[relation]
    say = "{Put} the {item} %s the {reference}"
    plain = Parts((sentence, *(say % w for w in inside[1:])), tuple(say % w for w in held))
    first = inside[0][0].upper() + inside[0][1:]
    reordered = Parts((f"Pick up the {{item}} and {{put}} it {inside[0]} the {{reference}}",
                       f"{first} the {{reference}}, |{{put}} the {{item}}"),
                      (f"The {{item}} belongs {held[0]} the {{reference}}: |{{put}} it there",))
    return Frame(sentence, _THINGS, {"put": "put"}, ("reference", "item"), plain, reordered)


def _push_frame(sentence: str, relation: str) -> Frame:
    """push_to: the item pushed `relation` the reference, as `family_frame` says a put."""
    inside, held = RELATION_WORDS[relation]
    say = "{Push} the {item} %s the {reference}"
    plain = Parts((sentence, *(say % w for w in inside if w not in sentence)), tuple(say % w for w in held))
    first = inside[0][0].upper() + inside[0][1:]
    reordered = Parts((f"Go to the {{item}} and {{push}} it {inside[0]} the {{reference}}",
                       f"{first} the {{reference}}, |{{push}} the {{item}}"),
                      (f"The {{item}} should end up {held[0]} the {{reference}}: |{{push}} it there",))
    return Frame(sentence, _THINGS, {"push": "push"}, ("reference", "item"), plain, reordered)


_BUTTON = {"button": Thing("{button}", "", "button", "", "task_object", False, Parts((), ()))}


def _press_frame(sentence: str) -> Frame:
    """press: the named button of the panel (its colour or place words kept as they are)."""
    plain = Parts((sentence, "{Press} the {button} on the panel"), ("{Press} the {button} found on the panel",))
    reordered = Parts(("On the panel, |{press} the {button}", "Look at the panel and {press} the {button}"),
                      ("The panel has buttons; |{press} the {button}",))
    return Frame(sentence, _BUTTON, {"press": "press"}, (), plain, reordered)


def _part_frame(sentence: str, part: str, group: str, unit_object: str) -> Frame:
    """open / close: the named drawer or door of the unit (library `unit_object`), verb group `group`."""
    things = {"part": Thing("{part}", "", part, "", "task_object", False, Parts((), ())),
              "cabinet": Thing("{cabinet}", unit_object, "", "cabinet", "furniture", False, Parts((), ()))}
    verb = "{Open}" if group.startswith("open") else "{Close}"
    low = verb.lower()
    plain = Parts((sentence, f"{verb} the {{part}} belonging to the {{cabinet}}"), (f"{verb} the {{part}} in the {{cabinet}}",))
    reordered = Parts((f"Go to the {{cabinet}} and {low} its {{part}}", f"On the {{cabinet}}, |{low} the {{part}}"),
                      (f"At the {{cabinet}}: |{low} the {{part}}",))
    return Frame(sentence, things, {low[1:-1]: group}, (), plain, reordered)


def frame_for(task, episode) -> Frame:
    """The frame of a family task's episode (its `sentence_template`), by its family: pick_place's and
    stack's `family_frame`, push_to's, press's, open's and close's own."""
    sentence, family = task.sentence_template(episode), getattr(task, "family", "")
    if family == "push_to":
        return _push_frame(sentence, episode.state.relation)
    if family == "press":
        return _press_frame(sentence)
    if family in ("open", "close"):
        from sim2d3d.families.furniture import DRAWER_UNIT
        from sim2d3d.tasks.cupboard import LIBRARY_OBJECT

        unit = episode.state.unit
        obj = DRAWER_UNIT if unit.part == "drawer" else LIBRARY_OBJECT
        group = ("open_drawer" if unit.part == "drawer" else "open_door") if family == "open" else "close"
        return _part_frame(sentence, unit.part, group, obj)
    return family_frame(sentence, episode.state.relation)
