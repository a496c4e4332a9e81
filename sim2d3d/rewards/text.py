"""Text as the rewards read it: any value TRL passes as a `str` that encodes as UTF-8 (or None).

A model's answer may end in a cut escape (`\\ud83d`, half an emoji: a lone UTF-16 surrogate), which
no UTF-8 file, hash or log can hold; bytes may come from a raw decoder. :func:`utf8_safe` keeps a
valid surrogate pair as its character and makes each lone surrogate U+FFFD (the replacement
character, as a decoder does with a bad byte), so what is scored is what is hashed, logged and cached.
:func:`completion_text` reads every shape of a completion: a str, bytes (UTF-8, bad bytes replaced), a
chat message dict or a list of them, whose `content` is a str, bytes or a list of parts (`{"type":
"text", "text": ...}` or plain strings; other parts, e.g. images, hold no text). Anything else (None,
a number) is no text: None.
"""

from __future__ import annotations

from collections.abc import Mapping

from sim2d3d.results.jsonsafe import utf8_text

REPLACEMENT = "\ufffd"
"""What a lone surrogate becomes."""


utf8_safe = utf8_text
"""`text` with its surrogate pairs joined and every lone surrogate as U+FFFD (results.jsonsafe.utf8_text)."""


def as_text(value) -> str | None:
    """A str or bytes as UTF-8-safe text (bytes decoded as UTF-8, bad bytes replaced); None otherwise."""
    if isinstance(value, str):
        return utf8_safe(str(value))
    if isinstance(value, (bytes, bytearray, memoryview)):
        return bytes(value).decode("utf-8", "replace")
    return None


def _content_text(content) -> str:
    """The text of a message's content: a str / bytes, or the text parts of a list of parts."""
    text = as_text(content)
    if text is not None:
        return text
    if not isinstance(content, (list, tuple)):
        return ""
    parts = [p.get("text") if isinstance(p, Mapping) and p.get("type") == "text" else p for p in content]
    return "".join(t for t in map(as_text, parts) if t is not None)


def completion_text(completion) -> str | None:
    """Plain text of a completion given as text or as chat messages (see the module doc); None: no text."""
    text = as_text(completion)
    if text is not None:
        return text
    if isinstance(completion, Mapping):
        completion = [completion]
    if not isinstance(completion, (list, tuple)):
        return None
    return "".join(_content_text(m.get("content") if isinstance(m, Mapping) else m) for m in completion)
