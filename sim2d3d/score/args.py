"""The arguments of ``python -m sim2d3d.score``: ``key=value`` like the other tools; ``--key value``
and ``--key=value`` (the keys' ``_`` written ``-``) are the same options.

Every value is checked, and the options against each other, before any file is read: a bad one
raises `ArgError`, one line naming the key and what it accepts (an unknown key names the nearest
ones). A word with no ``=`` (or an existing path) is the predictions file.
"""

from __future__ import annotations

import difflib
import os
import re
from typing import Any, Callable, NamedTuple

from ..parsing import coords
from ..prompts import PRESETS, get_preset
from .protocols import CHOICES, DEFAULT

MAX_RESAMPLE = 10_000
"""Most arc-length resampling points (``rmse_n``)."""
MAX_TRACE_POINTS = 10_000
"""Most trace points ``min_points`` / ``max_points`` may name."""
DEFAULT_ONLY = ("preset", "convention", "gt_convention", "rmse_mode", "rmse_n", "min_points", "max_points")
"""Options of our own scoring; a peer protocol fixes all of them itself."""
ALIASES = {"pred": "file", "predictions": "file", "ann": "gt", "annotations": "gt"}
_KEY_VALUE = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*=")
_INT = re.compile(r"[+-]?[0-9]{1,12}")


class ArgError(ValueError):
    """A bad command line (the message is the one line to print)."""


class Option(NamedTuple):
    """One key: how its text is read (``read(key, text)``, ArgError when it does not) and its help."""

    key: str
    read: Callable[[str, str], Any]
    help: str


class ScoreArgs(NamedTuple):
    """The checked options (None: not given, the default applies)."""

    file: str
    gt: str | None = None
    protocol: str = DEFAULT
    preset: str | None = None
    convention: str | None = None
    gt_convention: str | None = None
    rmse_mode: str | None = None
    rmse_n: int | None = None
    min_points: int | None = None
    max_points: int | None = None
    json: str | None = None


def _nearest(word: str, words) -> str:
    words = list(words)
    close = [w for w in words if word and w.startswith(word)][:3] or difflib.get_close_matches(word, words, n=3,
                                                                                             cutoff=0.6)
    return f"did you mean {' or '.join(close)}? " if close else ""


def _path(key: str, text: str) -> str:
    if not text:
        raise ArgError(f"{key}= needs a file path")
    return text


def _choice(*choices: str) -> Callable[[str, str], str]:
    def read(key: str, text: str) -> str:
        if text not in choices:
            raise ArgError(f"{key}= expects one of {', '.join(choices)}; {_nearest(text, choices)}got {text!r}")
        return text

    return read


def _int_in(low: int, high: int) -> Callable[[str, str], int]:
    def read(key: str, text: str) -> int:
        value = int(text) if _INT.fullmatch(text.strip()) else None
        if value is None or not low <= value <= high:
            raise ArgError(f"{key}= expects an integer from {low} to {high}, got {text!r:.40}")
        return value

    return read


def _output(key: str, text: str) -> str:
    _path(key, text)
    if os.path.isdir(text):
        raise ArgError(f"{key}={text} is a folder; give the path of the file to write")
    folder = os.path.dirname(os.path.abspath(text))
    if not os.path.isdir(folder):
        raise ArgError(f"{key}={text}: the folder {folder} does not exist")
    return text


OPTIONS = {o.key: o for o in (
    Option("file", _path, "predictions: JSONL or a JSON array (fields: see sim2d3d/score/default.py); also pred="),
    Option("gt", _path, "annotations (JSONL or JSON array, e.g. ShareRobot's); rows join on id; also ann="),
    Option("protocol", _choice(*CHOICES), f"whose evaluation rules: {', '.join(CHOICES)} (default: ours)"),
    Option("preset", _choice(*sorted(PRESETS)), "convention, point limits, suffix (default: default)"),
    Option("convention", _choice(*coords.ALL_CONVENTIONS), "answer convention (default: the preset's)"),
    Option("gt_convention", _choice(*coords.CONVENTIONS), "ground truth (default pixels)"),
    Option("rmse_mode", _choice("arclength", "truncate"), "default arclength"),
    Option("rmse_n", _int_in(1, MAX_RESAMPLE), f"arc-length resampling count, 1 to {MAX_RESAMPLE} (default 20)"),
    Option("min_points", _int_in(1, MAX_TRACE_POINTS), "trace minimum (default: the preset's)"),
    Option("max_points", _int_in(1, MAX_TRACE_POINTS), "trace maximum (default: the preset's)"),
    Option("json", _output, "also write the numbers as JSON to this file"),
)}


def usage() -> str:
    """The options, one a line."""
    lines = ["usage: python -m sim2d3d.score PREDICTIONS [key=value ...]  (or --key value)", ""]
    lines += [f"  {o.key + '=':<15} {o.help}" for o in OPTIONS.values()]
    return "\n".join(lines)


def _key(raw: str) -> str:
    key = raw.replace("-", "_")
    key = ALIASES.get(key, key)
    if key not in OPTIONS:
        keys = list(OPTIONS) + list(ALIASES)
        raise ArgError(f"unknown key {raw!r}; {_nearest(key, keys)}keys: {', '.join(OPTIONS)}")
    return key


def _pairs(argv: list[str]):
    """Yields ``(key, text)`` of every argument, in order."""
    i = 0
    while i < len(argv):
        arg = argv[i]
        i += 1
        if arg.startswith("--") and len(arg) > 2:
            name, eq, text = arg[2:].partition("=")
            key = _key(name)
            if not eq:
                if i == len(argv) or argv[i].startswith("--"):
                    raise ArgError(f"--{name} ({key}=) needs a value")
                text, i = argv[i], i + 1
            yield key, text
        elif _KEY_VALUE.match(arg) and not os.path.exists(arg):
            name, _, text = arg.partition("=")
            yield _key(name), text
        elif arg.startswith("-") and len(arg) > 1:
            raise ArgError(f"unknown option {arg!r}; options are key=value (or --key value): {', '.join(OPTIONS)}")
        else:
            yield "file", arg


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:  # either does not exist (yet)
        return False


def _check_together(args: ScoreArgs, given: dict) -> None:
    if args.protocol != DEFAULT:
        own = [f"{k}=" for k in DEFAULT_ONLY if k in given]
        if own:
            raise ArgError(f"{', '.join(own)} apply to protocol=default only; {args.protocol} fixes its own rules")
    preset = get_preset(args.preset or "default")
    low = preset.min_points if args.min_points is None else args.min_points
    high = preset.max_points if args.max_points is None else args.max_points
    if low > high:
        low_from, high_from = ("" if k in given else f" (preset {preset.name}'s)" for k in ("min_points", "max_points"))
        raise ArgError(f"min_points={low}{low_from} is more than max_points={high}{high_from}")
    if args.json is not None:
        for key in ("file", "gt"):
            if given.get(key) and _same_file(given[key], args.json):
                raise ArgError(f"json={args.json} is the {key}= file; it would be overwritten")


def parse(argv: list[str]) -> ScoreArgs:
    """The checked options of `argv`; `ArgError` on a bad or repeated key, a bad value or options
    that do not go together."""
    given = {}
    for key, text in _pairs(argv):
        if key == "file" and key in given:
            raise ArgError(f"one predictions file expected, got {given[key]!r:.60} and {text!r:.60} "
                           "(annotations go in gt=)")
        if key in given:
            raise ArgError(f"{key} given twice ({given[key]!r:.60} and {text!r:.60})")
        given[key] = text
    if "file" not in given:
        raise ArgError("give the predictions file (file=PATH or as the first word)")
    args = ScoreArgs(**{k: OPTIONS[k].read(k, v) for k, v in given.items()})
    _check_together(args, given)
    return args
