"""Typed field checks for what is read back from a file: a value of the wrong type is a `FieldError`
naming the field, what it must be and what it is, never a value taken for another.

A check is ``check(value, path) -> value``: it returns the value as Python holds it (an integral
``3.0`` for an int field becomes ``3``; numpy scalars become Python ones) or raises. `bool` is a
real JSON bool (``"false"`` and ``0`` are not), an int a finite integral number in its range
(``0.9`` and ``1e400`` are not), a number a finite one (``null`` stands for a non-finite one, as
:func:`~sim2d3d.results.jsonsafe.json_safe` writes it) except where the schema allows a measurement
that could not be made (:func:`real`: NaN stays NaN, and is written as null again). Free-form JSON
(:func:`json_value`) is walked without recursion: a deeply nested line is an error, not a crash.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import numpy as np

Check = Callable[[Any, str], Any]

MAX_DEPTH = 64  # nesting of free-form JSON a record may hold (config sections, outcome details)


class FieldError(ValueError):
    """One field of a record is missing or of the wrong type; `field` is its path (``rounds[1].success``)."""

    def __init__(self, field: str, message: str):
        super().__init__(f"field {shown(field)} {message}")
        self.field = field


def got(value: Any) -> str:
    """What a value is, for an error: its type, and the number itself for a number."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return "bool"
    if isinstance(value, (int, np.integer)):
        bits = int(value).bit_length()
        return f"int {int(value)}" if bits <= 64 else f"int of {bits} bits"
    if isinstance(value, (float, np.floating)):
        return f"float {float(value)!r}"
    return type(value).__name__


def printable(text: str, limit: int = 200) -> str:
    """`text` with what cannot be printed (lone surrogates, control characters) as escapes, cut to
    `limit` characters: safe on any terminal and in any UTF-8 file."""
    out = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text[:limit])
    return out if len(text) <= limit else out + f"... ({len(text)} characters)"


def shown(name: str, limit: int = 120) -> str:
    """`repr(name)`, cut to `limit` characters: an error line stays one short line whatever a file holds."""
    r = repr(name)
    return r if len(r) <= limit else r[:limit] + f"... ({len(name)} characters)"


def fail(path: str, want: str, value: Any):
    raise FieldError(path, f"must be {want}, got {got(value)}")


def boolean(value: Any, path: str) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    fail(path, "a bool (true or false)", value)


def text(value: Any, path: str) -> str:
    if isinstance(value, str):
        return value
    fail(path, "a string", value)


FLOAT_MAX = float(np.finfo(np.float64).max)


def _number(value: Any) -> float | int | None:
    """`value` as a Python int / float when it is a (non-bool) number a float can hold, else None (JSON
    reads ``1`` followed by 400 zeros as an int that no float, mean or plot takes)."""
    if isinstance(value, (bool, np.bool_)):
        return None
    if isinstance(value, (int, np.integer)):
        return int(value) if abs(int(value)) <= FLOAT_MAX else None
    if isinstance(value, (float, np.floating)):
        return float(value)
    return None


def integer(lo: int | None = None, hi: int | None = None, what: str = "") -> Check:
    """An integral number in [lo, hi) (an integral float such as ``3.0`` reads as 3); `what` says so in words."""
    span = f" in [{lo}, {hi})" if lo is not None and hi is not None else f" >= {lo}" if lo is not None else ""
    want = what or f"an integer{span}"

    def check(value: Any, path: str) -> int:
        x = _number(value)
        if x is None or (isinstance(x, float) and not (math.isfinite(x) and x.is_integer())):
            fail(path, want, value)
        x = int(x)
        if (lo is not None and x < lo) or (hi is not None and x >= hi):
            fail(path, want, value)
        return x
    return check


def number(value: Any, path: str) -> float | int:
    """A finite number (int or float a float can hold; numpy scalars as Python ones)."""
    x = _number(value)
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        fail(path, "a finite number", value)
    return x


def real(value: Any, path: str) -> float | int:
    """A number, non-finite allowed (a measurement that could not be made: NaN; written as null)."""
    x = _number(value)
    if x is None:
        fail(path, "a number", value)
    return x


def one_of(choices: Sequence[str]) -> Check:
    want = f"one of {', '.join(choices)}"

    def check(value: Any, path: str) -> str:
        if not isinstance(value, str):
            fail(path, want, value)
        if value not in choices:
            raise FieldError(path, f"must be {want}, got {shown(value)}")
        return value
    return check


def nullable(check: Check) -> Check:
    """`check`, or null."""
    def nullable_check(value: Any, path: str):
        return None if value is None else check(value, path)
    return nullable_check


def list_of(item: Check, length: int | None = None, what: str = "a list") -> Check:
    """A list (a tuple in memory) of `item`s, of `length` items when given."""
    def check(value: Any, path: str) -> list:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, (list, tuple)) or (length is not None and len(value) != length):
            fail(path, what if length is None else f"{what} of {length}", value)
        return [item(v, f"{path}[{i}]") for i, v in enumerate(value)]
    return check


def dict_of(item: Check) -> Check:
    """A JSON object whose values are `item`s (keys are strings)."""
    def check(value: Any, path: str) -> dict:
        if not isinstance(value, dict):
            fail(path, "an object", value)
        return {_key(k, path): item(v, f"{path}.{k}") for k, v in value.items()}
    return check


def _key(k: Any, path: str) -> str:
    if not isinstance(k, str):
        raise FieldError(path, f"must have string keys, got {got(k)}")
    return k


def json_value(value: Any, path: str) -> Any:
    """Any JSON value (objects, lists, strings, finite numbers, bools, null), at most `MAX_DEPTH` deep;
    numpy values become Python ones. Walked with a stack: no depth makes it recurse."""
    root: list = [None]
    stack = [(value, path, root, 0, 0)]
    while stack:
        v, p, parent, slot, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise FieldError(p, f"is nested more than {MAX_DEPTH} levels deep")
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if isinstance(v, dict):
            out: Any = {}
            for k, x in v.items():
                out[_key(k, p)] = None
                stack.append((x, f"{p}.{k}", out, k, depth + 1))
        elif isinstance(v, (list, tuple)):
            out = [None] * len(v)
            stack.extend((x, f"{p}[{i}]", out, i, depth + 1) for i, x in enumerate(v))
        elif v is None or isinstance(v, str):
            out = v
        elif isinstance(v, (bool, np.bool_)):
            out = bool(v)
        elif isinstance(v, (int, float, np.integer, np.floating)):
            out = number(v, p)
        else:
            fail(p, "a JSON value", v)
        parent[slot] = out
    return root[0]


def json_object(value: Any, path: str) -> dict:
    """A JSON object of free-form values (see `json_value`)."""
    if not isinstance(value, dict):
        fail(path, "an object", value)
    return json_value(value, path)


def fields(specs: dict[str, Check], data: dict, path: str = "", required: Sequence[str] = (),
           rest: Check | None = json_value) -> dict:
    """`data` with each field of `specs` checked (absent ones stay absent, `required` ones must be
    there) and every other field checked with `rest` (None: dropped)."""
    prefix = f"{path}." if path else ""
    for name in required:
        if name not in data:
            raise FieldError(prefix + name, "is missing")
    out = {}
    for k, v in data.items():
        key = _key(k, path or "$")
        if key in specs:
            out[key] = specs[key](v, prefix + key)
        elif rest is not None:
            out[key] = rest(v, prefix + key)
    return out


def record(specs: dict[str, Check], required: Sequence[str] = (), rest: Check | None = None,
           what: str = "an object") -> Check:
    """A nested JSON object with typed fields (see `fields`); unknown fields checked with `rest`."""
    def check(value: Any, path: str) -> dict:
        if not isinstance(value, dict):
            fail(path, what, value)
        return fields(specs, value, path, required, rest)
    return check
