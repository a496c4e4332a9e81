"""`perturb.language`: the episode's instruction said another way, from a written bank (no language model).

The bank (`language_bank.yaml`, read by `language_bank`) holds, per scene, the things its instruction
names and templates that say the same thing; verbs ("put" -> "place"), politeness ("Could you ...?"),
clauses (" carefully") and referring expressions by position ("the block on the left"). Nouns come from
the object library (`sim2d3d.library`: each object's nouns), only those that name no object of another
category ("cup" also names mugs: never used). The instruction is recognised against the scene's own
template (`language_scene.slots_of`), so the paraphrase keeps each thing's colour and words, which
object, which target, which relation, and the order of a two-step task's steps. A position is said only
when it is true of the object and of no other object of its category, by a margin; then its colour is
dropped. Only `Episode.instruction` changes: the scene, images and ground truth stay as they were.

Draws: N_UNIFORMS uniforms from the axis's own generator whatever the level; each choice takes its own
(level k uses the same draws as level k-1 plus more), so a level grows the same paraphrase further.
`perturb.split=out` draws every template, verb, politeness form, clause, position phrase and noun
synonym from the bank's held-out part only (a noun stays the scene's own when its object has no
held-out synonym); `in` never draws from it.
"""

from __future__ import annotations

import re

import numpy as np

from sim2d3d.perturb.axis import EPISODE, Axis
from sim2d3d.perturb.language_bank import RELATIONS, Bank, Frame, bank, library_entry
from sim2d3d.perturb.language_scene import has_position_word, referents, relations, slots_of, synonyms

LEVELS = {
    1: "the scene's word order; its verbs and nouns swapped for bank verbs ('put' -> 'place') and library "
       "synonyms ('block' -> 'toy block'), and a politeness form ('Please ...', 'Could you ...?')",
    2: "level 1's words in another word order (a reordered bank template; a two-step task's steps keep their "
       "order), plus a trailing clause (' carefully') and one extra true description of a thing (a library "
       "adjective, 'that is on the table')",
    3: "level 2 plus a leading clause ('When you are ready, ') and, when true and unambiguous, a position in "
       "place of a thing's colour: 'the block on the left' (its centre >= 6% of the image height left of every "
       "other object of its category), 'the bowl nearest the robot' (>= 5 cm nearer the robot's base)",
}
MAX_CHARS = 240
"""Longest paraphrase the bank can make [characters] (tests check it on every scene; prompts quote it)."""
MAX_VERBS, MAX_THINGS = 3, 4  # the uniforms U_VERB.. and U_NOUN.. hold one per verb placeholder / thing
U_POLITE, U_TEMPLATE, U_VERB, U_NOUN = 0, 1, 2, 2 + MAX_VERBS
U_EXTRA, U_ONTABLE, U_LEAD, U_TRAIL, U_REL, U_POS = range(U_NOUN + MAX_THINGS, U_NOUN + MAX_THINGS + 6)
N_UNIFORMS = U_POS + 1
"""The uniforms each episode draws (whatever the level): one per choice, at these indices."""


def draw(level: int, rng: np.random.Generator, split: str = "in") -> dict:
    """N_UNIFORMS uniforms (whatever the level), the level and the split; `apply` turns them into words."""
    return {"split": split, "_level": int(level), "_u": [float(x) for x in rng.random(N_UNIFORMS)]}


def pick(options, u: float):
    """The option a uniform `u` in [0, 1) selects (the same `u` picks the same index of the same list)."""
    return options[min(int(u * len(options)), len(options) - 1)]


def _lower_first(text: str) -> str:
    return text if re.match(r"I\b", text) else text[:1].lower() + text[1:]


def _upper_first(text: str) -> str:
    return text[:1].upper() + text[1:]


def _position(frame: Frame, refs, split: str, u, b: Bank, relations_of) -> tuple[dict | None, str]:
    """(the referring expression by position of the first thing of `frame.position` it is true of and
    unambiguous for, or None, and why none)."""
    if not frame.position:
        return None, "the scene names nothing a position could"
    reason = ""
    for key in frame.position:
        ref = refs[key]
        if has_position_word(ref, b):
            reason = reason or "the scene's words already place it"
            continue
        if ref.scene_object is None:
            reason = reason or "no scene object"
            continue
        found = relations_of(ref)
        if not found:
            reason = "no relation unambiguous"
            continue
        rel = pick([r for r in RELATIONS if r in found], u[U_REL])
        unit = "margin_image_heights" if rel in ("left", "right") else "margin_m"
        return {"thing": key, "relation": rel, "pattern": pick(b.positions[rel].of(split), u[U_POS]),
                unit: found[rel], "colour_dropped": " ".join(ref.colours)}, ""
    return None, reason


def _extras(refs, nouns, positioned: str, split: str, u, b: Bank) -> list[tuple[str, str, str]]:
    """The extra true descriptions verbosity may add: (thing, kind, words), library adjectives that the
    thing's words lack, and "on the table" for what stands on it (not for a thing placed by position)."""
    out = []
    for key, ref in refs.items():
        have = set(ref.adjectives) | set(nouns[key].split())
        if ref.library:
            for adj in library_entry(ref.library).adjectives:
                if adj in (*b.adjectives_before, *b.adjectives_material) and adj not in have:
                    out.append((key, "adjective", adj))
        if ref.thing.on_table and key != positioned:
            out.append((key, "on_table", pick(b.on_table.of(split), u[U_ONTABLE])))
    return out


def _phrase(ref, noun: str, extra, position, b: Bank) -> str:
    """A thing's noun phrase (no article): its adjectives (less its colour when placed by position),
    an extra adjective, the noun, then the position or "on the table" form."""
    placed = bool(position) and position["thing"] == ref.key
    adjectives = [a for a in ref.adjectives if not (placed and a in ref.colours)]
    if extra and extra[0] == ref.key and extra[1] == "adjective":
        if extra[2] in b.adjectives_material:
            adjectives.append(extra[2])
        else:
            adjectives.insert(0, extra[2])
    words = " ".join([a for a in adjectives if a not in noun.split()] + [noun])
    if placed:
        return position["pattern"].format(noun=words)
    if extra and extra[0] == ref.key and extra[1] == "on_table":
        return extra[2].format(thing=words)
    return words


def paraphrase(frame: Frame, refs, level: int, split: str, u, b: Bank, relations_of) -> tuple[str, dict]:
    """(the paraphrase, what was chosen) of an instruction whose things are `refs` at `level`;
    `relations_of(referent)` gives the relations true of a thing (`language_scene.relations`)."""
    if len(frame.verbs) > MAX_VERBS or len(refs) > MAX_THINGS:
        raise ValueError(f"perturb.language: a scene may have {MAX_VERBS} verbs and {MAX_THINGS} things")
    template = pick((frame.plain if level == 1 else frame.reordered).of(split), u[U_TEMPLATE])
    verbs = {ph: pick(b.verbs[g].of(split), u[U_VERB + i]) for i, (ph, g) in enumerate(frame.verbs.items())}
    nouns = {k: pick(synonyms(r, split, b), u[U_NOUN + i]) for i, (k, r) in enumerate(refs.items())}
    position, skipped = _position(frame, refs, split, u, b, relations_of) if level >= 3 else (None, "level < 3")
    extras = _extras(refs, nouns, position["thing"] if position else "", split, u, b) if level >= 2 else []
    extra = pick(extras, u[U_EXTRA]) if extras else None
    fills = {k: _phrase(r, nouns[k], extra, position, b) for k, r in refs.items()}
    fills |= {ph: v for ph, v in verbs.items()} | {ph.capitalize(): _upper_first(v) for ph, v in verbs.items()}
    head, _, tail = template.format(**fills).rpartition("|")
    clauses = []
    if level >= 2:
        clauses.append(pick(b.trail.of(split), u[U_TRAIL]))
        tail += clauses[-1]
    form = pick(b.politeness.of(split), u[U_POLITE])
    polite = form.format(s=tail if form.startswith("{s}") else _lower_first(tail))
    sentence = head + (_lower_first(polite) if head else polite)
    if level >= 3:
        clauses.insert(0, pick(b.lead.of(split), u[U_LEAD]))
        sentence = clauses[0] + _lower_first(sentence)
    sentence = _upper_first(sentence)
    record = {"template": template, "politeness": form, "verbs": verbs, "nouns": nouns,
              "extra": None if extra is None else {"thing": extra[0], "kind": extra[1], "words": extra[2]},
              "clauses": clauses, "position": position, "position_skipped": skipped, "chars": len(sentence)}
    return sentence, record


def has_frame(task, episode=None) -> bool:
    """Whether the bank (or, for a family task, its sentence template or its own frame) can paraphrase
    `task`'s scene."""
    if episode is not None and hasattr(task, "language_frame"):  # None: a task whose frame cannot be made
        return task.language_frame(episode) is not None
    return (episode is not None and hasattr(task, "sentence_template")) or task.name in bank().scenes


def frame_of(task, episode=None) -> Frame:
    """The bank's entry of `task`'s scene (a family task's: made from its episode's sentence template,
    `language_family`); ValueError when it has none or its template is not the scene's."""
    if episode is not None and hasattr(task, "language_frame"):
        frame = task.language_frame(episode)
        if frame is None:
            raise ValueError(f"perturb.language: the bank has no paraphrases for scene {task.name!r}")
        return frame
    if episode is not None and hasattr(task, "sentence_template"):
        from sim2d3d.perturb.language_family import family_frame

        verb = getattr(task, "language_verb", "put")
        return family_frame(task.sentence_template(episode), episode.state.relation, verb)
    frame = bank().scenes.get(task.name)
    if frame is None:
        raise ValueError(f"perturb.language: the bank has no paraphrases for scene {task.name!r}")
    if task.config.instruction != frame.template:
        raise ValueError(f"perturb.language: scene {task.name!r} has the instruction template "
                         f"{task.config.instruction!r}; the bank paraphrases {frame.template!r} only")
    return frame


def recolourless(episode, template: str) -> tuple[str, str]:
    """(the instruction to paraphrase, a colour word dropped from it or ""). `perturb.appearance` may name
    a new colour where the scene's template has no field (open_door: "Open the teal door of ..."): such a
    word is dropped, so the paraphrase still matches the template and names no colour the object lacks."""
    said = episode.instruction
    if slots_of(template, said) is not None:
        return said, ""
    for p in getattr(episode, "perturbation", ()):
        if p.axis != "appearance":
            continue
        for o in p.values.get("objects", ()):
            bare = re.sub(rf"\b{re.escape(str(o['to']))} ", "", said, count=1)
            if bare != said and slots_of(template, bare) is not None:
                return bare, str(o["to"])
    return said, ""


def apply(task, episode, values: dict, rng: np.random.Generator) -> dict:
    """Replaces `episode.instruction` by its paraphrase; returns the recorded values (what was chosen,
    the original instruction, the split)."""
    level, split, u = int(values["_level"]), str(values["split"]), list(values["_u"])
    if not has_frame(task, episode):  # nothing to paraphrase: recorded and left out of a robustness table
        return {"split": split, "original": episode.instruction, "excluded": True,
                "reason": f"the bank has no paraphrases for scene {task.name!r}"}
    frame = frame_of(task, episode)
    said, dropped = recolourless(episode, frame.template)
    slots = slots_of(frame.template, said)
    if slots is None:
        raise ValueError(f"perturb.language: {episode.instruction!r} is not the template {frame.template!r}")
    objects = task.scene_objects(episode)
    refs = referents(task, episode, frame, slots, objects)
    text, record = paraphrase(frame, refs, level, split, u, bank(),
                              lambda ref: relations(episode, ref.scene_object, objects))
    out = {"split": split, "original": episode.instruction, **record, **({"dropped_colour": dropped} if dropped else {})}
    episode.instruction = text
    return out


AXIS = Axis("language", EPISODE, LEVELS, draw, apply,
            heldout="templates, verbs, politeness forms, clauses, position phrases and noun synonyms of the "
                    "bank's held-out part")
