"""Linear-time readers that find exactly what two of the peers' regexes find.

Python's backtracking ``re`` takes time quadratic in the text for these patterns on hostile
answers (``'[[1],' * 10**4``, ``'<answer>' * 10**4``: seconds; ten times longer: minutes), so
the protocols use these equivalents (the tests check them against the regexes on random text):

- `first_list`: ``re.search(r"\\[\\s*\\[[^\\]]+\\](?:\\s*,\\s*\\[[^\\]]+\\])*\\s*\\]", text)``
  (FlagEvalMM's first ``[[..], ..]``);
- `answer_block`: ``re.search(r"<answer>(.*?)</answer>", text, re.DOTALL).group(1)``.
"""

from __future__ import annotations

import re
from bisect import bisect_right

_SPACE = re.compile(r"\s*")
OPEN, CLOSE = "<answer>", "</answer>"


def _skip_space(text: str, pos: int) -> int:
    return _SPACE.match(text, pos).end()


def first_list(text: str) -> str | None:
    """The first ``[`` + one or more comma-separated ``[...]`` groups (no ``]`` inside, not
    empty) + ``]``, whitespace allowed between them; None when there is none.

    The match from a group's ``[`` on is fixed (the group ends at the next ``]``, then comes the
    closing ``]`` or ``,`` and the next group), so each group is followed once and remembered."""
    closes = [m.start() for m in re.finditer(r"\]", text)]
    end_from = {}  # a group's '[' -> where the whole match from it ends (-1: no match)

    def follow(p: int) -> int:
        path, end = [], -1
        while p not in end_from:
            path.append(p)
            i = bisect_right(closes, p)
            if i == len(closes) or closes[i] == p + 1:
                break
            q = _skip_space(text, closes[i] + 1)
            if q < len(text) and text[q] == "]":
                end = q + 1
                break
            r = _skip_space(text, q + 1) if q < len(text) and text[q] == "," else len(text)
            if r >= len(text) or text[r] != "[":
                break
            p = r
        else:
            end = end_from[p]
        for x in path:
            end_from[x] = end
        return end

    start = text.find("[")
    while start >= 0:
        inner = _skip_space(text, start + 1)
        if inner < len(text) and text[inner] == "[":
            end = follow(inner)
            if end >= 0:
                return text[start:end]
        start = text.find("[", start + 1)
    return None


def answer_block(text: str) -> str | None:
    """The text between the first ``<answer>`` and the first ``</answer>`` after it (None when
    either is missing: a later ``<answer>`` has no closing tag either)."""
    i = text.find(OPEN)
    j = text.find(CLOSE, i + len(OPEN)) if i >= 0 else -1
    return text[i + len(OPEN):j] if j >= 0 else None
