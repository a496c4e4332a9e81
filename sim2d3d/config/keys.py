"""Which keys a tool takes: a key it does not take is a one-line error with the nearest valid ones.

Every `key=value` tool (run, sweep, export, dataset) declares its keys; `unknown_key` words the error
the same way for all of them ("did you mean"), instead of listing every valid key.
"""

from __future__ import annotations

import difflib
from typing import Iterable

from sim2d3d.config.sections import ConfigError


def nearest(key: str, valid: Iterable[str], n: int = 3) -> list[str]:
    """Up to `n` valid keys closest to `key` (difflib's ratio), best first; also those `key` is a part of."""
    valid = list(dict.fromkeys(valid))
    close = difflib.get_close_matches(key, valid, n=n, cutoff=0.6)
    if len(close) < n:  # `noise_px` -> policy.noise_px: the key without its section
        close += [v for v in valid if v.rsplit(".", 1)[-1] == key.rsplit(".", 1)[-1] and v not in close]
    return close[:n]


def unknown_key(key: str, valid: Iterable[str], tool: str, hint: str = "") -> ConfigError:
    """The one-line error of `key=` that `python -m sim2d3d.<tool>` does not take."""
    guess = nearest(key, valid)
    mean = f"; did you mean {' or '.join(g + '=' for g in guess)}?" if guess else ""
    more = hint or f"python -m sim2d3d.{tool} --help lists its keys"
    return ConfigError(f"{key if key.strip() else repr(key)}: not a key of python -m sim2d3d.{tool}{mean} ({more})")


def key_values(argv: Iterable[str], keys: tuple[str, ...], tool: str) -> dict[str, str]:
    """{key: value} of a small tool's command line (`python -m sim2d3d.<tool>`, its `keys` only; -h and
    --help left out): a bare word or a key it does not take is a one-line ConfigError."""
    from sim2d3d.results.fields import printable

    argv = [a for a in argv if a not in ("-h", "--help")]
    bare = [a for a in argv if "=" not in a]
    if bare:
        raise ConfigError(f"arguments are key=value ({', '.join(keys)}), got {printable(bare[0])!r}")
    args = dict(a.split("=", 1) for a in argv)
    unknown = [k for k in args if k not in keys]
    if unknown:
        raise unknown_key(printable(unknown[0]), keys, tool, "keys: " + ", ".join(keys))
    return args


def check_keys(keys: Iterable[str], valid: Iterable[str], tool: str, hint: str = "") -> None:
    """Raises `unknown_key` for the first of `keys` not in `valid`."""
    valid = list(valid)
    known = set(valid)
    for key in keys:
        if key not in known:
            raise unknown_key(key, valid, tool, hint)


def check_text(argv: Iterable[str]) -> None:
    """Every `key=value` item is UTF-8 text. A byte the locale cannot decode (``$'\\xff'``) reaches
    Python as a lone surrogate, which YAML, JSON files and file names of the outputs cannot hold: a
    one-line ConfigError naming the key, before anything is parsed."""
    for item in argv:
        try:
            item.encode("utf-8")
        except UnicodeEncodeError as e:
            key = item.split("=", 1)[0] if "=" in item else ""
            where = f"{key}=" if key and key.isprintable() and key.isascii() else repr(item.encode("utf-8", "surrogateescape"))
            byte = item[e.start].encode("utf-8", "surrogateescape")
            raise ConfigError(f"{where}: not UTF-8 text (byte {byte!r} at character {e.start} of the argument); "
                              "give names and paths in UTF-8") from None


GROUP_FIELDS = {"policy": "policy.name", "robot": "robot.kind", "scene": "scene"}
"""`group=NAME` is the same key as its dotted field (`policy=oracle` sets `policy.name`)."""


def check_repeated(argv: Iterable[str], tool: str) -> None:
    """A key given twice (`seed=0 seed=1`, `policy=oracle policy.name=hf`) is one ConfigError: which
    value was meant is not for the tool to guess (Hydra refuses it too). `tool`: `run` (python -m
    sim2d3d.run) or a script's path."""
    seen: set[str] = set()
    for item in argv:
        if "=" not in item or item.startswith("-"):
            continue
        key = item.split("=", 1)[0].strip().lstrip("+")
        key = GROUP_FIELDS.get(key, key)
        if key in seen:  # the values are not echoed: one of them could be a secret
            raise ConfigError(f"{key if key.isprintable() else repr(key)}: given twice to {tool if '/' in tool else 'python -m sim2d3d.' + tool}; "
                              "give each key once")
        seen.add(key)

