"""`perturb.language` for the tasks of a family (sim2d3d.families): their frames are made here, not
written per task in language_bank.yaml, since a family task's sentence is its template with the
relation's words (`relations.WORDS`) and any of its items and references.

The frame of a sentence template ("Put the {item} in the {reference}") paraphrases it as the bank's
scene frames do: `plain.in` starts with the sentence itself, then the relation said other ways
(`RELATION_WORDS`: "into", "inside"; held-out ones in `plain.out`); `reordered` moves the reference
first or says "pick up ... and put it ...". Its things: the item (`state.item`, scene object "item")
and the reference (`state.reference`, "reference"), both standing on the table.

A push (the push_to family: its task's `language_verb` is "push") keeps the item on the table, so its
frame never picks it up: "{Push} the block next to the bowl", "Go to the block and {push} it next to
the bowl", and `on` is said "onto" (the push_to template's word).

A family whose sentence names no relation gives its frame itself (`Task.language_frame(episode)`):
`lift_frame` (pick_up: "Pick up the {item}"), `press_frame` (a button of the library panel, "Press the
{button}"), `part_frame` (a drawer or a door of a unit, "Open the {part} of the {cabinet}", also for
close: "Shut the door of ..."), `moved_part_frame` (turn a tap's lever to a side, slide a box's lid
open or shut: "Turn the {part} of the {object} to the left", the side or the end kept),
`insert_frame` (a peg into its hole: "Insert the {peg} into the square hole of the {receptacle}") and
`wipe_frame` (a spill wiped with a tool: "Wipe the coffee spill to the left of the {reference} using the
{tool}", "Wipe up the orange juice with the {tool}": what spilled, its side and the tool kept).
"""

from __future__ import annotations

import functools
import re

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


PUSH_RELATION_WORDS = {**RELATION_WORDS, "on": (("onto", "on to"), ("on top of",))}
"""A push's relation words: as a placing's, but `on` is where the item ends up riding onto a zone."""
STATIC_WORDS = {"in": "in", "on": "on", "next_to": "next to", "left_of": "to the left of",
                "right_of": "to the right of", "in_front_of": "in front of", "behind": "behind"}
"""Where the item ends up, said after "should end up" (a push's held-out reordering)."""
VERBS = ("put", "push")
"""The verb groups a family frame may say its action with (language_bank.yaml's `verbs`)."""


@functools.lru_cache(maxsize=None)
def family_frame(sentence: str, relation: str, verb: str = "put") -> Frame:
    """The frame of a family task's sentence template (the relation's words filled in) for `relation`,
    said with verb group `verb` ("put": a placing; "push": a push, never lifted)."""
    if verb not in VERBS:
        raise ValueError(f"perturb.language: verb {verb!r} not one of {VERBS}")
    if relation not in RELATION_WORDS:
        raise ValueError(f"perturb.language: relation {relation!r} not one of {tuple(RELATION_WORDS)}")
    if verb == "push":
        return _push_frame(sentence, relation)
    inside, held = RELATION_WORDS[relation]
    say = "{Put} the {item} %s the {reference}"
    plain = Parts((sentence, *(say % w for w in inside[1:])), tuple(say % w for w in held))
    first = inside[0][0].upper() + inside[0][1:]
    reordered = Parts((f"Pick up the {{item}} and {{put}} it {inside[0]} the {{reference}}",
                       f"{first} the {{reference}}, |{{put}} the {{item}}"),
                      (f"The {{item}} belongs {held[0]} the {{reference}}: |{{put}} it there",))
    return Frame(sentence, _THINGS, {"put": "put"}, ("reference", "item"), plain, reordered)


def _push_frame(sentence: str, relation: str) -> Frame:
    inside, held = PUSH_RELATION_WORDS[relation]
    say = "{Push} the {item} %s the {reference}"
    plain = Parts((sentence, *(say % w for w in inside[1:])), tuple(say % w for w in held))
    first = inside[0][0].upper() + inside[0][1:]
    reordered = Parts((f"Go to the {{item}} and {{push}} it {inside[0]} the {{reference}}",
                       f"{first} the {{reference}}, |{{push}} the {{item}}"),
                      (f"The {{item}} should end up {STATIC_WORDS[relation]} the {{reference}}: |{{push}} it there",))
    return Frame(sentence, _THINGS, {"push": "push"}, ("reference", "item"), plain, reordered)


def press_frame(sentence: str) -> Frame:
    """The frame of a press family sentence ("Press the {button}": the button by colour or by place)."""
    things = {"button": Thing("{button}", "", "button", "", "task_object", False, Parts((), ()))}
    plain = Parts((sentence, "{Press} the {button} on the panel", "{Press} the {button} of the panel"),
                  ("{Press} the {button} found on the panel",))
    reordered = Parts(("On the panel, |{press} the {button}", "Look at the panel and {press} the {button}"),
                      ("The panel has buttons; |{press} the {button}",))
    return Frame(sentence, things, {"press": "press"}, ("button",), plain, reordered)


PART_VERBS = {("open", "drawer"): "open_drawer", ("open", "door"): "open_door",
              ("close", "drawer"): "close_drawer", ("close", "door"): "close_door"}
"""The bank's verb group of each (action, part) of the open / close families."""


@functools.lru_cache(maxsize=None)
def part_frame(sentence: str, action: str, part: str, unit_object: str) -> Frame:
    """The frame of an open / close sentence ("Open the {part} of the {cabinet}") for `action` (open,
    close) on a `part` (drawer, door) of the library unit `unit_object` (its nouns name the cabinet)."""
    if (action, part) not in PART_VERBS:
        raise ValueError(f"perturb.language: (action, part) {(action, part)} not one of {tuple(PART_VERBS)}")
    things = {"part": Thing("{part}", "", part, "", "task_object", False, Parts((), ())),
              "cabinet": Thing("{cabinet}", unit_object, "", "cabinet", "furniture", False, Parts((), ()))}
    v = "{%s}" % action.capitalize()
    plain = Parts((sentence, f"{v} the {{part}} belonging to the {{cabinet}}", f"{v} the {{cabinet}}'s {{part}}"),
                  (f"{v} the {{part}} in the {{cabinet}}",))
    reordered = Parts((f"Go to the {{cabinet}} and {{{action}}} its {{part}}", f"On the {{cabinet}}, |{{{action}}} the {{part}}"),
                      (f"The {{part}} of the {{cabinet}} needs {'opening' if action == 'open' else 'closing'}: "
                       f"|{{{action}}} the {{part}}",))
    return Frame(sentence, things, {action: PART_VERBS[(action, part)]}, (), plain, reordered)


def lift_frame(sentence: str) -> Frame:
    """The frame of a pick_up family sentence ("Pick up the {item}": lifted off the table and held)."""
    things = {"item": _THINGS["item"]}
    plain = Parts((sentence, "{Lift} the {item} off the table", "{Lift} the {item} and hold it up"),
                  ("{Lift} the {item} clear of the table",))
    # no "{lift} it": a particle verb ("pick up", held out "lift up") cannot take a pronoun before its particle
    reordered = Parts(("From the table, |{lift} the {item}", "With the gripper, |{lift} the {item} off the table"),
                      ("Off the table and into the air, |{lift} the {item}",))
    return Frame(sentence, things, {"lift": "lift"}, ("item",), plain, reordered)


MOVED_PART_TEMPLATES = {
    # action: (plain in, plain out, reordered in, reordered out); %s is where the part ends up
    "turn": (("{Turn} the {part} of the {object} %s", "{Turn} the {object}'s {part} %s"),
             ("{Turn} the {part} on the {object} %s",),
             ("Go to the {object} and {turn} its {part} %s", "On the {object}, |{turn} the {part} %s"),
             ("The {part} of the {object} should end up pointing %s: |{turn} the {part}",)),
    "slide": (("{Slide} the {part} of the {object} %s", "{Slide} the {object}'s {part} %s"),
              ("{Slide} the {part} on the {object} %s",),
              ("Go to the {object} and {slide} its {part} %s", "On the {object}, |{slide} the {part} %s"),
              ("The {part} of the {object} should end up %s: |{slide} the {part} along its rail",)),
}
"""The templates of `moved_part_frame` per action (its verb group in language_bank.yaml has its name)."""


@functools.lru_cache(maxsize=None)
def moved_part_frame(sentence: str, action: str, end: str, object_lib: str, part_category: str) -> Frame:
    """The frame of a turn / slide sentence (its `{side}` / `{to}` filled in): the `part` (category
    `part_category`, e.g. lever, lid) of library object `object_lib`, moved `end` ("to the left",
    "open", "shut": every template keeps it)."""
    if action not in MOVED_PART_TEMPLATES:
        raise ValueError(f"perturb.language: action {action!r} not one of {tuple(MOVED_PART_TEMPLATES)}")
    things = {"part": Thing("{part}", "", part_category, "", "task_object", False, Parts((), ())),
              "object": Thing("{object}", object_lib, "", "", "furniture", False, Parts((), ()))}
    plain_in, plain_out, re_in, re_out = ([t % end for t in ts] for ts in MOVED_PART_TEMPLATES[action])
    return Frame(sentence, things, {action: action}, (), Parts((sentence, *plain_in), tuple(plain_out)),
                 Parts(tuple(re_in), tuple(re_out)))


@functools.lru_cache(maxsize=None)
def insert_frame(sentence: str, hole: str) -> Frame:
    """The frame of an insert family sentence (its `{hole}` filled in with the hole's shape word, which
    every template keeps): the peg (`state.peg`, scene object "peg") into its hole of the receptacle
    (`state.receptacle`, "receptacle")."""
    things = {"peg": Thing("{peg}", "state.peg", "", "peg", "task_object", True, Parts((), ())),
              "receptacle": Thing("{receptacle}", "state.receptacle", "", "receptacle", "reference", False,
                                  Parts((), ()))}
    plain = Parts((sentence, f"{{Insert}} the {{peg}} into the {hole} hole of the {{receptacle}}",
                   f"{{Insert}} the {{peg}} in the {hole} hole of the {{receptacle}}"),
                  (f"{{Insert}} the {{peg}} into the {{receptacle}}'s {hole} hole",))
    reordered = Parts((f"Pick up the {{peg}} and {{insert}} it into the {hole} hole of the {{receptacle}}",
                       f"Into the {hole} hole of the {{receptacle}}, |{{insert}} the {{peg}}"),
                      (f"The {hole} hole of the {{receptacle}} is for the {{peg}}: |{{insert}} it there",))
    return Frame(sentence, things, {"insert": "insert"}, ("peg",), plain, reordered)


SPILL_NOUNS = ("spill", "stain", "mess", "puddle")
"""Nouns a wipe sentence may say after its spill's kind ("the {spill} spill"): part of the spill's words."""


def spill_words(kind: str) -> Parts:
    """A spill's nouns by its kind's last word ("orange juice": "juice", "juice spill", "juice stain";
    held out "juice mess"): every one keeps what spilled, the kind's first words staying before it."""
    k = kind.split()[-1]
    return Parts((k, f"{k} spill", f"{k} stain"), (f"{k} mess",))


def wipe_sentence(instruction: str, relation: str) -> str:
    """The template a wipe frame matches: `instruction` with its `{relation}` said (`RELATION_WORDS`'s
    first words; "" under naming kind) and a noun after `{spill}` taken into the spill's words."""
    said = instruction.replace("{relation}", RELATION_WORDS[relation][0][0] if relation else "")
    return re.sub(r"\{spill\} (?:%s)\b" % "|".join(SPILL_NOUNS), "{spill}", said)


@functools.lru_cache(maxsize=None)
def wipe_frame(sentence: str, kind: str, relation: str, kind_words: tuple[str, ...] = ()) -> Frame:
    """The frame of a wipe family sentence (`wipe_sentence`): the spill of `kind` (scene object "spill",
    its kind's words kept), named `relation` (left_of, right_of) of the reference (`state.reference`)
    or, with relation "", by its kind alone, wiped with the tool (`state.tool`, "with" or "using" it).
    The tool and the reference are never called by a noun with one of `kind_words` (the words of what
    may spill: no "tea towel", no "coffee mug"). Only the tool may be placed by position: a spill's
    colour word is its kind ("orange juice")."""
    if relation and relation not in RELATION_WORDS:
        raise ValueError(f"perturb.language: relation {relation!r} not one of {tuple(RELATION_WORDS)}")
    none = Parts((), ())
    things = {"spill": Thing("{spill}", "", "stain", "spill", "reference", False, spill_words(kind)),
              "tool": Thing("{tool}", "state.tool", "", "tool", "task_object", True, none, kind_words)}
    if relation:
        inside, held = RELATION_WORDS[relation]
        things["reference"] = Thing("{reference}", "state.reference", "", "reference", "reference", True, none,
                                    kind_words)
        first, second, out = (f" {w} the {{reference}}" for w in (inside[0], inside[-1], held[0]))
    else:
        first, second, out = "", " off the table", " off the tabletop"
    plain = Parts((sentence, f"{{Wipe}} the {{spill}}{first} using the {{tool}}",
                   f"{{Wipe}} the {{spill}}{second} with the {{tool}}"),
                  (f"{{Wipe}} the {{spill}}{out} with the {{tool}}",))
    # no "{wipe} it": a particle verb ("wipe up", held out "mop up") takes no pronoun before its particle
    reordered = Parts((f"Using the {{tool}}, |{{wipe}} the {{spill}}{first}",
                       f"Take the {{tool}} and {{wipe}} the {{spill}}{second} with it"),
                      (f"With the {{tool}} in the gripper, |{{wipe}} the {{spill}}{out}",))
    return Frame(sentence, things, {"wipe": "wipe_spill"}, ("tool",), plain, reordered)
