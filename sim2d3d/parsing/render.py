"""Render a canonical box/trace as answer text in every format the parser takes.

Used by the oracle policy (answers in a preset's own format and convention) and by the
round-trip property tests (``parse_answer(render_answer(x)) == x``).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from . import coords

FORMATS = ("json", "bbox_2d", "brace", "list", "tuples", "qwen_json", "text")
NUMBER_STYLES = ("int", "float", "fixed3", "sci")


def _num(v: float, style: str) -> str:
    if style == "int":
        return str(int(round(float(v))))
    if style == "float":
        return repr(float(v))
    if style == "fixed3":
        return f"{float(v):.3f}"
    if style == "sci":
        return f"{float(v):.12e}"
    raise ValueError(f"number_style must be one of {NUMBER_STYLES}, got {style!r}")


def _seq(values, style: str, open_: str = "[", close: str = "]") -> str:
    return open_ + ", ".join(_num(v, style) for v in values) + close


def _trace(points, style: str, point_open: str = "[", point_close: str = "]", outer=("[", "]")) -> str:
    inner = ", ".join(_seq(p, style, point_open, point_close) for p in points)
    return outer[0] + inner + outer[1]


def _payload(box, trace, fmt: str, style: str, label: str) -> str:
    parts = []
    if fmt == "json":
        if box is not None:
            parts.append(f'"box": {_seq(box, style)}')
        if trace is not None:
            parts.append(f'"trace": {_trace(trace, style)}')
        return "{" + ", ".join(parts) + "}"
    if fmt == "qwen_json":
        if box is not None:
            parts.append(f'```json\n[{{"bbox_2d": {_seq(box, style)}, "label": "{label}"}}]\n```')
        if trace is not None:
            pts = ", ".join(f'{{"point_2d": {_seq(p, style)}, "label": "point"}}' for p in trace)
            parts.append(f"```json\n[{pts}]\n```")
        return "\n".join(parts)
    if fmt == "text":
        if box is not None:
            parts.append(f"The affordance area is {_seq(box, style, '(', ')')}.")
        if trace is not None:
            pts = ", ".join(_seq(p, style, "(", ")") for p in trace)
            parts.append(f"The end effector moves through {len(trace)} points: {pts}.")
        return " ".join(parts)
    if box is not None:
        parts.append(f'{{"bbox_2d": {_seq(box, style)}}}' if fmt == "bbox_2d" else _seq(box, style))
    if trace is not None:
        if fmt == "brace":
            parts.append(_trace(trace, style, outer=("{", "}")))
        elif fmt == "tuples":
            parts.append(_trace(trace, style, "(", ")"))
        else:  # bbox_2d, list
            parts.append(_trace(trace, style))
    return "\n".join(parts)


def render_answer(
    box=None,
    trace=None,
    *,
    fmt: str = "json",
    convention: str = coords.NORM1000,
    image_size: Sequence[float] | None = None,
    think: str = "...",
    tags: bool = True,
    number_style: str = "int",
    label: str = "affordance",
    **qwen,
) -> str:
    """Answer text for a canonical ``box`` (4,) and/or ``trace`` (N, 2) in ``fmt`` / ``convention``.

    ``tags=True`` wraps it as ``<think>{think}</think><answer>{payload}</answer>``.
    """
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {FORMATS}, got {fmt!r}")
    if convention not in coords.CONVENTIONS:
        raise ValueError(f"render needs an explicit convention, one of {coords.CONVENTIONS}; got {convention!r}")
    if number_style not in NUMBER_STYLES:
        raise ValueError(f"number_style must be one of {NUMBER_STYLES}, got {number_style!r}")
    if box is None and trace is None:
        raise ValueError("render_answer needs a box, a trace or both")
    b = None if box is None else coords.from_canonical(np.asarray(box, float).reshape(4), convention, image_size, **qwen)
    t = None
    if trace is not None:
        t = coords.from_canonical(np.asarray(trace, float).reshape(-1, 2), convention, image_size, **qwen)
    payload = _payload(b, t, fmt, number_style, label)
    return f"<think>{think}</think><answer>{payload}</answer>" if tags else payload
