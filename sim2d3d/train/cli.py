"""The training scripts' command line: `key=value` items checked against a settings dataclass."""

from __future__ import annotations

import sys
from dataclasses import fields
from typing import Callable, Sequence

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sim2d3d.config import ConfigError
from sim2d3d.config.load import dotlist
from sim2d3d.report.files import OutError, check_out
from sim2d3d.config.keys import check_repeated, check_text, nearest


def out_dir_check(value) -> None:
    """`out=` names a folder to write to (not empty, not a file): known before training, not after."""
    try:
        check_out(value)
    except OutError as e:
        raise ConfigError(str(e)) from None


def parse(argv: Sequence[str], schema: type, required: Sequence[str] = ()):
    """`schema` filled from `key=value` items (typed: a wrong type or an unknown key names the valid keys)."""
    valid = [f.name for f in fields(schema)]
    check_text(argv)
    check_repeated(argv, "scripts/train_*.py")
    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"expected key=value items, got {bad}; keys: {', '.join(valid)}")
    unknown = [a.split("=", 1)[0] for a in argv if a.split("=", 1)[0] not in valid]
    if unknown:
        guess = nearest(unknown[0], valid)
        mean = f"; did you mean {' or '.join(g + '=' for g in guess)}?" if guess else ""
        raise ConfigError(f"{unknown[0]!r}: not a key of this script{mean} (--help lists its keys)")
    try:
        cfg = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(schema), dotlist(argv)))
    except OmegaConfBaseException as e:
        raise ConfigError(f"{e.full_key or 'value'}: {e.msg.splitlines()[0]}") from None
    missing = [k for k in required if not getattr(cfg, k)]
    if missing:
        raise ConfigError(f"missing {', '.join(k + '=' for k in missing)}")
    for key, ok, expected in getattr(schema, "rules", ()):  # before minutes of loading a model
        value = getattr(cfg, key)
        if value is not None and not ok(value):
            raise ConfigError(f"{key}: expected {expected}, got {value!r}")
    if hasattr(cfg, "out"):
        out_dir_check(cfg.out)
    return cfg


def main(argv: Sequence[str] | None, schema: type, run: Callable, doc: str, required: Sequence[str]) -> int:
    """A script's main: help, parse (exit 2 on a bad command line), run, print its result."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or any(a in ("-h", "--help") for a in argv):
        print(doc)
        print("keys: " + ", ".join(f"{f.name}={f.default}" for f in fields(schema)))
        return 0 if argv else 2
    try:
        cfg = parse(argv, schema, required)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        result = run(cfg)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(result)
    return 0
