"""Find box and trace *candidates* in answer text, in linear time, without raising.

The text is tokenized once by a regex with bounded backtracking (brackets, numbers, JSON keys,
quoted strings); brackets of any kind (``[] () {}``) nest into groups, tolerating mismatches (a
closer closes the innermost open group; unclosed groups close at the end, and one that holds numbers
or groups marks the region ``truncated``: the answer was cut off, e.g. ``[[1, 2], [400, 5``).  Groups are finalized
iteratively, so deep nesting cannot overflow the stack.

- a *box candidate* is a leaf group of numbers (``[x1, y1, x2, y2]``, ``(..)``);
- a *trace candidate* is a maximal run of sibling groups that are (x, y) pairs, where a group
  holding exactly one group (``{"point_2d": [x, y]}``) counts as that group.  Inside a bracket a
  loose number or a non-pair group ends a run; at the top level loose numbers (list numbering,
  free text) are skipped.
"""

from __future__ import annotations

import math
import re
import unicodedata
from dataclasses import dataclass, field

BOX_KEYS = frozenset({"bbox_2d", "bbox", "box", "affordance", "affordance_box", "bounding_box"})
TRACE_KEYS = frozenset({"trace", "trajectory", "points", "path", "waypoints", "trajectory_points"})
#: keys whose scalar value is metadata, not a coordinate (``{"point_2d": [x, y], "label": "1"}``)
META_KEYS = frozenset({"label", "id", "index", "idx", "step", "order", "confidence", "score", "prob", "frame", "time", "t"})

_NUM = r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"  # ASCII digits only
_TOKEN = re.compile(
    r"(?P<open>[\[({])"
    r"|(?P<close>[\])}])"
    r'|"(?P<str>[^"\n\[\](){}]{0,200})"(?P<colon>[ \t]{0,20}:)?'
    r"|'(?P<skey>[A-Za-z_][A-Za-z0-9_]{0,40})'[ \t]{0,20}:"
    rf"|(?<![\w.])(?P<num>{_NUM})(?![\w.])"
    r"|(?<![\w.])(?P<nonfin>[-+]?(?:nan|inf(?:inity)?))(?!\w)",
    re.IGNORECASE,
)
#: No answer shape nests deeper than a few brackets; deeper text stops the tokenizer (linear, but
#: "[" * 100_000 would otherwise cost a group object per character).
MAX_DEPTH = 32
_NUM_FULL = re.compile(rf"\s{{0,20}}{_NUM}\s{{0,20}}")


#: Unicode minus signs and dashes read as ASCII "-" (U+2212 minus, U+2010-U+2015 hyphens and dashes,
#: U+FE58/U+FE63 small dash/hyphen-minus, U+FF0D full-width hyphen-minus, U+2796 heavy minus).
MINUS_SIGNS = "\u2212\u2010\u2011\u2012\u2013\u2014\u2015\ufe58\ufe63\uff0d\u2796"
_NON_ASCII = re.compile(r"[^\x00-\x7f]")


def _ascii_char(m: re.Match) -> str:
    ch = m.group()
    if ch in MINUS_SIGNS:
        return "-"
    digit = unicodedata.decimal(ch, None)  # every Unicode decimal digit (Nd): full-width, Arabic-Indic, ...
    if digit is not None:
        return str(digit)
    if "\uff01" <= ch <= "\uff5e":  # full-width ASCII forms (brackets, comma, period, plus), as NFKC
        return chr(ord(ch) - 0xFEE0)
    return ch


def normalize_text(text: str) -> str:
    """NFKC-style per-character folding of signs, digits and full-width punctuation to ASCII.

    One character in, one out (positions are kept), so a non-ASCII minus is read as a minus and a
    Unicode digit as its digit instead of being skipped (which could form a different answer).
    """
    return text if text.isascii() else _NON_ASCII.sub(_ascii_char, text)


def _to_float(s: str) -> float:
    try:
        return float(s)
    except (ValueError, OverflowError):
        return math.inf


@dataclass
class Group:
    """One bracket group: its items in order (floats or Groups) and what it reduces to."""

    key: str | None = None
    items: list = field(default_factory=list)
    flat: tuple | None = None  # numbers of a leaf group, or of the only child group (unwrapped)
    flat_key: str | None = None
    leaf: bool = False


@dataclass
class Candidates:
    """Everything found in one region, in order of appearance."""

    boxes: list = field(default_factory=list)  # (values tuple, key, order); any leaf length
    traces: list = field(default_factory=list)  # (list of (x, y), key, clean, order)
    flats: list = field(default_factory=list)  # all leaf tuples (diagnosis / flat fallback)
    n_numbers: int = 0
    truncated: bool = False  # the text ends inside a bracket that holds numbers or groups
    too_deep: bool = False  # brackets nested deeper than MAX_DEPTH: tokenizing stopped there


def _finalize(g: Group, out: Candidates, order: list, is_root: bool) -> None:
    nums = [it for it in g.items if not isinstance(it, Group)]
    kids = [it for it in g.items if isinstance(it, Group)]
    if nums and not kids:
        g.flat, g.flat_key, g.leaf = tuple(nums), g.key, True
        order[0] += 1
        out.boxes.append((g.flat, g.key, order[0]))
        out.flats.append(g.flat)
    elif len(kids) == 1 and not nums and kids[0].flat is not None:
        g.flat, g.flat_key = kids[0].flat, kids[0].flat_key or g.key
    if g.flat is not None and not is_root:  # a leaf, or one group in a wrapper: the parent sees it as a pair
        return
    run: list = []
    n_items = 0

    def close_run():
        if run:
            order[0] += 1
            clean = (not is_root) and len(run) == n_items
            key = g.key if clean else None
            out.traces.append((list(run), key, clean, order[0]))
            run.clear()

    for it in g.items:
        n_items += 1
        if isinstance(it, Group) and it.flat is not None and len(it.flat) == 2:
            run.append(it.flat)
        elif not isinstance(it, Group) and is_root:
            n_items -= 1  # loose numbers in free text neither break nor spoil a run
        else:
            close_run()
    close_run()


_ANY_NUMBER = re.compile(r"[0-9]|nan|inf", re.IGNORECASE)


def find_candidates(text: str) -> Candidates:
    """Tokenize ``text`` and collect box/trace candidates (never raises on a str)."""
    out = Candidates()
    if not _ANY_NUMBER.search(text):  # fast path: nothing to find ("<answer>" * 10_000)
        return out
    root = Group()
    stack = [root]
    pending_key: str | None = None
    order = [0]
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind == "open":
            if len(stack) > MAX_DEPTH:
                out.too_deep = True
                break
            g = Group(key=pending_key)
            stack[-1].items.append(g)
            stack.append(g)
            pending_key = None
        elif kind == "close":
            if len(stack) > 1:
                _finalize(stack.pop(), out, order, is_root=False)
            pending_key = None
        elif kind in ("str", "colon"):
            s = m.group("str")
            if m.group("colon"):
                pending_key = s.strip().lower()
            elif _NUM_FULL.fullmatch(s) and pending_key not in META_KEYS:
                stack[-1].items.append(_to_float(s.strip()))
                out.n_numbers += 1
            pending_key = None if not m.group("colon") else pending_key
        elif kind == "skey":
            pending_key = m.group("skey").lower()
        elif pending_key in META_KEYS:  # "id": 3 -- metadata, not a coordinate
            pending_key = None
        else:  # num / nonfin
            value = _to_float(m.group(kind)) if kind == "num" else math.nan
            stack[-1].items.append(value)
            out.n_numbers += 1
            pending_key = None
    while len(stack) > 1:
        g = stack.pop()
        out.truncated = out.truncated or (bool(g.items) and not out.too_deep)  # "[400, 5": cut off, not "(see below"
        _finalize(g, out, order, is_root=False)
    _finalize(root, out, order, is_root=True)
    return out


_TAG = re.compile(r"<\s*(/?)\s*(think|answer)\s*>", re.IGNORECASE)


@dataclass
class Regions:
    """Where to look for the answer: answer blocks (last is most recent) or the post-think text."""

    texts: list
    has_think: bool  # a closed <think>...</think> block precedes the answer region
    has_answer: bool  # at least one <answer> block (opened or closed)


def answer_regions(text: str) -> Regions:
    """Split ``text`` into answer regions using <think>/<answer> tags (tolerant, linear)."""
    tags = [(m.start(), m.end(), m.group(1) == "/", m.group(2).lower()) for m in _TAG.finditer(text)]
    think_end = 0
    has_think = False
    for start, end, closing, name in tags:
        if name == "think" and closing:
            think_end, has_think = end, True
    blocks = _answer_blocks(text, [t for t in tags if t[3] == "answer" and t[0] >= think_end], think_end)
    if not blocks and think_end:
        blocks = _answer_blocks(text, [t for t in tags if t[3] == "answer"], 0)
    if blocks:
        return Regions(blocks, has_think, True)
    rest = text[think_end:]
    if not has_think:  # an unclosed <think>: drop the tag itself, keep the text
        rest = _TAG.sub(" ", rest)
    return Regions([rest], has_think, False)


def _answer_blocks(text: str, tags: list, region_start: int) -> list:
    blocks, start = [], None
    for s, e, closing, _ in tags:
        if not closing:
            if start is not None:  # <answer> ... <answer>: the first one was never closed
                blocks.append(text[start:s])
            start = e
        elif start is not None:
            blocks.append(text[start:s])
            start = None
        elif not blocks:  # "...]</answer>" with the opening tag in the prompt suffix
            blocks.append(text[region_start:s])
    if start is not None:
        blocks.append(text[start:])
    return blocks
