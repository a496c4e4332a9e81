"""A library object written by its own generator (assets/objects/<name>/generate.py): the file's text
(comment lines, then the definition as YAML in a stable form) and its writing beside the generator,
once the library's schema (`schema.parse`) accepts it: a generator never writes a file the library
would refuse to load.
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

from sim2d3d import yaml_io
from sim2d3d.library import schema

FILE_NAME = "object.yaml"
"""The object file a generator writes (the library reads `<name>/object.yaml`)."""


def r6(x: float) -> float:
    """`x` rounded to 1e-6 (and -0.0 written as 0.0): a generated file's numbers stay the same."""
    return round(float(x), 6) + 0.0


def object_text(header: str, definition: dict) -> str:
    """The object file's text: `header` (its comment lines), then `definition` as YAML (keys in the
    definition's order, short lists inline, lines up to 120 characters)."""
    return header + yaml.safe_dump(definition, sort_keys=False, default_flow_style=None, width=120)


def write_beside(generator: str, text: str) -> Path:
    """Writes `text` to the object file beside `generator` (the generator's `__file__`) and says so on
    stderr; `schema.ObjectFileError` (nothing written) when the library would refuse it."""
    out = Path(generator).resolve().parent / FILE_NAME
    schema.parse(yaml_io.safe_load(text), out)
    out.write_text(text)
    print(f"wrote {out}", file=sys.stderr)
    return out
