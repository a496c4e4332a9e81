"""perturb.language's written paraphrase bank: `language_bank.yaml` read into checked, frozen tuples.

Every list of the bank has an in-domain part and a held-out part (`Parts`: `perturb.split=in` draws
from `inside`, `out` from `held_out` only; no entry is in both). A scene's entry (`Frame`) holds its
default instruction template, the things that template names (`Thing`: their words in the template
and where their library object is), the verb groups of its verbs and the templates of a paraphrase:
`plain` in the scene's word order, `reordered` in another. A bad bank is a ValueError naming the entry.
"""

from __future__ import annotations

import functools
import string
from pathlib import Path
from typing import Mapping, NamedTuple

from sim2d3d import yaml_io

from sim2d3d.library import catalog

BANK_PATH = Path(__file__).with_name("language_bank.yaml")
RELATIONS = ("left", "right", "near", "far")
"""Referring expressions by position: leftmost / rightmost in the image, nearest / farthest from the robot."""


class Parts(NamedTuple):
    """One list of the bank, split: `inside` (perturb.split=in) and `held_out` (perturb.split=out)."""

    inside: tuple[str, ...]
    held_out: tuple[str, ...]

    def of(self, split: str) -> tuple[str, ...]:
        """The entries `split` ("in" or "out") may draw."""
        return self.held_out if split == "out" else self.inside


class Thing(NamedTuple):
    """Something an instruction names: its words in the scene's template (`phrase`, e.g. "{color}
    block"), where its library object is ("state.<field>[.<key>]", "config.<field>", an object name,
    or "" for none), its scene object (`name`, else the one of `role` and `category`), whether it
    stands on the table, its nouns when it is no library object (`words`) and the words no library
    synonym of it may have (`avoid`: a wipe's tool is never the "tea towel" beside a tea spill)."""

    phrase: str
    library: str
    category: str
    name: str
    role: str
    on_table: bool
    words: Parts
    avoid: tuple[str, ...] = ()


class Frame(NamedTuple):
    """A scene's entry: its default template, things, verbs ({placeholder: verb group}), the things a
    position may name (in order), and its plain and reordered templates."""

    template: str
    things: Mapping[str, Thing]
    verbs: Mapping[str, str]
    position: tuple[str, ...]
    plain: Parts
    reordered: Parts


class Bank(NamedTuple):
    """The whole bank (see language_bank.yaml for what each part means)."""

    heldout_nouns: frozenset[str]
    adjectives_before: tuple[str, ...]
    adjectives_material: tuple[str, ...]
    position_words: frozenset[str]
    politeness: Parts
    lead: Parts
    trail: Parts
    on_table: Parts
    positions: Mapping[str, Parts]
    verbs: Mapping[str, Parts]
    scenes: Mapping[str, Frame]


@functools.lru_cache(maxsize=None)
def library_entry(obj: str):
    """Library object `obj`'s definition (`catalog.load`, read once: the library is data)."""
    return catalog.load(obj)


@functools.lru_cache(maxsize=1)
def noun_categories() -> Mapping[str, frozenset[str]]:
    """Every library noun -> the categories of the library objects it names ("cup": cup and mug)."""
    out: dict[str, set[str]] = {}
    for obj in catalog.names():
        d = library_entry(obj)
        for noun in d.nouns:
            out.setdefault(noun, set()).add(d.category)
    return {n: frozenset(c) for n, c in out.items()}


def fields_of(template: str) -> tuple[str, ...]:
    """The placeholder names of a format string, in order ("{Put} the {object}" -> ("Put", "object"))."""
    return tuple(f for _, f, _, _ in string.Formatter().parse(template) if f is not None)


def _parts(raw, where: str) -> Parts:
    if not isinstance(raw, Mapping) or set(raw) != {"in", "out"}:
        raise ValueError(f"language bank: {where} must have exactly the keys in, out")
    inside, out = (tuple(str(x) for x in raw[k] or ()) for k in ("in", "out"))
    if not inside or not out:
        raise ValueError(f"language bank: {where} needs entries in both in and out")
    both = sorted(set(inside) & set(out))
    if both:
        raise ValueError(f"language bank: {where}: {both} are in both in and out")
    return Parts(inside, out)


def _thing(raw: Mapping, where: str) -> Thing:
    known = {"phrase", "library", "category", "name", "role", "on_table", "words"}
    if set(raw) - known or "phrase" not in raw or "role" not in raw:
        raise ValueError(f"language bank: {where} needs phrase and role (keys {sorted(known)}), got {sorted(raw)}")
    library = str(raw.get("library", ""))
    fixed = library and "." not in library
    if fixed and library not in catalog.names():
        raise ValueError(f"language bank: {where}: library {library!r} is not a library object")
    if not library and not raw.get("category"):
        raise ValueError(f"language bank: {where}: a thing without a library object needs its category")
    words = _parts(raw["words"], f"{where}.words") if "words" in raw else Parts((), ())
    return Thing(str(raw["phrase"]), library, str(raw.get("category", "")), str(raw.get("name", "")),
                 str(raw["role"]), bool(raw.get("on_table", False)), words)


def _frame(raw: Mapping, name: str, verb_groups: Mapping[str, Parts]) -> Frame:
    where = f"scenes.{name}"
    things = {k: _thing(v, f"{where}.things.{k}") for k, v in (raw.get("things") or {}).items()}
    verbs = {str(k): str(v) for k, v in (raw.get("verbs") or {}).items()}
    bad = sorted(g for g in verbs.values() if g not in verb_groups)
    if bad:
        raise ValueError(f"language bank: {where}: verb groups {bad} not in verbs")
    slots = set(fields_of(raw["template"]))
    for k, t in things.items():
        extra = set(fields_of(t.phrase)) - slots
        if extra:
            raise ValueError(f"language bank: {where}.things.{k}: phrase fields {sorted(extra)} not in the template")
    position = tuple(raw.get("position") or ())
    if set(position) - set(things):
        raise ValueError(f"language bank: {where}: position names {sorted(set(position) - set(things))}, not things")
    plain, reordered = _parts(raw["plain"], f"{where}.plain"), _parts(raw["reordered"], f"{where}.reordered")
    allowed = set(things) | set(verbs) | {v.capitalize() for v in verbs}
    for template in (*plain.inside, *plain.held_out, *reordered.inside, *reordered.held_out):
        unknown = set(fields_of(template)) - allowed
        if template.count("|") > 1:
            raise ValueError(f"language bank: {where}: template {template!r} has more than one '|'")
        if unknown:
            raise ValueError(f"language bank: {where}: template {template!r} has unknown fields {sorted(unknown)}")
    return Frame(str(raw["template"]), things, verbs, position, plain, reordered)


def parse_bank(raw: Mapping) -> Bank:
    """A checked `Bank` of the YAML document `raw` (ValueError naming the bad entry)."""
    nouns = set(noun_categories())
    heldout = frozenset(str(n) for n in raw["heldout_nouns"])
    if heldout - nouns:
        raise ValueError(f"language bank: heldout_nouns {sorted(heldout - nouns)} are no library nouns")
    verbs = {str(g): _parts(v, f"verbs.{g}") for g, v in raw["verbs"].items()}
    positions = {str(r): _parts(v, f"positions.{r}") for r, v in raw["positions"].items()}
    if set(positions) != set(RELATIONS):
        raise ValueError(f"language bank: positions must be exactly {RELATIONS}, got {sorted(positions)}")
    for rel, p in positions.items():
        if any("{noun}" not in e for e in (*p.inside, *p.held_out)):
            raise ValueError(f"language bank: positions.{rel}: every entry needs {{noun}}")
    politeness = _parts(raw["politeness"], "politeness")
    if any("{s}" not in e for e in (*politeness.inside, *politeness.held_out)):
        raise ValueError("language bank: politeness: every entry needs {s}")
    on_table = _parts(raw["on_table"], "on_table")
    if any("{thing}" not in e for e in (*on_table.inside, *on_table.held_out)):
        raise ValueError("language bank: on_table: every entry needs {thing}")
    adjectives = raw["extra_adjectives"]
    return Bank(
        heldout_nouns=heldout,
        adjectives_before=tuple(adjectives["before"]), adjectives_material=tuple(adjectives["material"]),
        position_words=frozenset(raw["position_words"]), politeness=politeness,
        lead=_parts(raw["clauses"]["lead"], "clauses.lead"), trail=_parts(raw["clauses"]["trail"], "clauses.trail"),
        on_table=on_table, positions=positions, verbs=verbs,
        scenes={str(s): _frame(f, str(s), verbs) for s, f in raw["scenes"].items()})


@functools.lru_cache(maxsize=1)
def bank() -> Bank:
    """The project's bank (language_bank.yaml), read and checked once."""
    return parse_bank(yaml_io.safe_load(BANK_PATH.read_text(encoding="utf-8")))
