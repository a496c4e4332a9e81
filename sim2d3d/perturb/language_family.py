"""`perturb.language` for the tasks of a family (sim2d3d.families): their frames are made here, not
written per task in language_bank.yaml, since a family task's sentence is its template with the
relation's words (`relations.WORDS`) and any of its items and references.

The frame of a sentence template ("Put the {item} in the {reference}") paraphrases it as the bank's
scene frames do: `plain.in` starts with the sentence itself, then the relation said other ways
(`RELATION_WORDS`: "into", "inside"; held-out ones in `plain.out`); `reordered` moves the reference
first or says "pick up ... and put it ...". Its things: the item (`state.item`, scene object "item")
and the reference (`state.reference`, "reference"), both standing on the table.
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
