"""`perturb.language` for a sequence task (sim2d3d.families.sequence): its frame is made from its steps'
own frames (`language.frame_of` of each step, on the step's view of the episode), not written per task.

The frame's template is the task's sentence template with each step's frame template in its place
(as `SequenceTask.sentence` joins the steps' sentences). Its paraphrases join one paraphrase per step,
in step order, as a person joins them: `plain` ("..., then ...", "... and then ...") from the steps'
plain templates, `reordered` ("First, ..., then ...") from their reordered ones, each split's from
that split's steps' templates and joiners only (`JOINS`); inside the sentence only a step's templates
that start with its action (none with a fronted phrase, "On the panel, press ...": its plain ones
where it has no other). Every step's template keeps its meaning (its
relation, side, end or part words), so the joined one keeps every step's, in order. A later step's
things and verbs whose keys an earlier step's use are renamed `<key><k>` ({item2}, {put2}); its things'
library objects are read from its own state and its scene objects are its own bodies (`Task.body`).
No frame (None) when a step has none, or when the steps together name more things or verbs than a
paraphrase draws uniforms for (`language.MAX_THINGS`, `MAX_VERBS`: the three-step task's five things).
"""

from __future__ import annotations

import string
from typing import Mapping, Sequence

from sim2d3d.perturb.language_bank import Frame, Parts, Thing

JOINS = {
    2: {"plain": (("{0} and {1}", "{0}, then {1}", "{0}, and then {1}"), ("{0}; after that, {1}",)),
        "reordered": (("First, |{0}, then {1}", "First, |{0}; then {1}"),
                      ("To begin, |{0}; once that is done, {1}",))},
    3: {"plain": (("{0}, {1} and {2}", "{0}, then {1}, then {2}"), ("{0}; after that, {1}; finally, {2}",)),
        "reordered": (("First, |{0}, then {1}, then {2}",),
                      ("To begin, |{0}; next, {1}; once that is done, {2}",))},
}
"""Per number of steps and template kind: (joiners split=in may use, held-out joiners); {k}: step k+1;
"|": where the politeness form starts ("First, please put ...")."""


def rename(template: str, names: Mapping[str, str]) -> str:
    """`template` with its fields renamed by `names` (a field not in it kept), literal braces kept."""
    out = []
    for literal, field, spec, conv in string.Formatter().parse(template):
        out.append(literal.replace("{", "{{").replace("}", "}}"))
        if field is not None:
            tail = (f"!{conv}" if conv else "") + (f":{spec}" if spec else "")
            out.append("{" + names.get(field, field) + tail + "}")
    return "".join(out)


def _lower_first(template: str) -> str:
    """A step's template as it reads inside the sentence: its first letter, or its first verb field's
    ("{Put}" -> "{put}"), lower case."""
    if template.startswith("{") and len(template) > 1:
        return "{" + template[1].lower() + template[2:]
    return template[:1].lower() + template[1:]


def _verb_first(templates: Sequence[str], fallback: Sequence[str]) -> list[str]:
    """The templates that start with their action (no fronted phrase before a "|": "On the panel, |press
    ..." reads badly after "First"), else `fallback`'s."""
    return [t for t in templates if "|" not in t] or [t for t in fallback if "|" not in t]


def _step_names(frame: Frame, taken: set, k: int) -> dict[str, str]:
    """Step `k`'s (1-based) field renames: each thing key and verb placeholder an earlier step took,
    `<key><k>`, its capitalised verb field with it ("Put" -> "Put2")."""
    names = {}
    for key in (*frame.things, *frame.verbs):
        names[key] = f"{key}{k}" if key in taken else key
    for verb in frame.verbs:
        names[verb.capitalize()] = names[verb].capitalize()
    return names


def _joined(joins: Sequence[str], steps: Sequence[Sequence[str]]) -> tuple[str, ...]:
    """Every joiner with the steps' templates, step k's i-th (cycling) for the i-th combination."""
    n = max(len(s) for s in steps)
    out = [j.format(*(_lower_first(s[(i + k) % len(s)]) for k, s in enumerate(steps))) for j in joins for i in range(n)]
    return tuple(dict.fromkeys(out))


def sequence_frame(sentence: str, frames: Sequence[Frame], libraries: Sequence[Mapping[str, str]],
                   bodies: Sequence[Mapping[str, str]], max_things: int, max_verbs: int) -> Frame | None:
    """The frame of a sequence task's sentence template `sentence` ({step1}, {step2}, ...) from its steps'
    `frames`, each thing's library object resolved (`libraries[k][key]`: a library name or "") and its
    scene object renamed to the step's body (`bodies[k]`: role -> body); None when the steps name more
    than `max_things` things or `max_verbs` verbs together."""
    if len(frames) not in JOINS:
        return None
    taken: set = set()
    things, verbs, position, templates = {}, {}, [], {}
    plain_in, plain_out, re_in, re_out = [], [], [], []
    for k, (frame, libs, body) in enumerate(zip(frames, libraries, bodies), 1):
        names = _step_names(frame, taken, k)
        for key, t in frame.things.items():
            things[names[key]] = Thing(rename(t.phrase, names), libs[key], t.category, body.get(t.name, t.name),
                                       t.role, t.on_table, t.words)
        verbs |= {names[v]: g for v, g in frame.verbs.items()}
        position += [names[p] for p in frame.position]
        taken |= set(names.values())
        said = rename(frame.template, names)
        templates[f"step{k}"] = said[:1].lower() + said[1:]
        (p_in, p_out), (r_in, r_out) = ([[rename(t, names) for t in ts] for ts in part]
                                        for part in (frame.plain, frame.reordered))
        plain_in.append(_verb_first(p_in, p_in))
        plain_out.append(_verb_first(p_out, p_out))
        re_in.append(_verb_first(r_in, p_in))
        re_out.append(_verb_first(r_out, p_out))
    if len(things) > max_things or len(verbs) > max_verbs:
        return None
    whole = sentence.format(**templates)
    whole = whole[:1].upper() + whole[1:]
    joins = JOINS[len(frames)]
    plain = Parts((whole, *(t for t in _joined(joins["plain"][0], plain_in) if t != whole)),
                  _joined(joins["plain"][1], plain_out))
    reordered = Parts(_joined(joins["reordered"][0], re_in), _joined(joins["reordered"][1], re_out))
    return Frame(whole, things, verbs, tuple(dict.fromkeys(position)), plain, reordered)
