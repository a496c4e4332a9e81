"""The JSONL files of SimReward (its record cache and episode log): whole lines out, any file back in.

`append` writes JSON objects as ASCII lines (non-ASCII characters escaped, as the sweep's store
writes them: a line always encodes, whatever text a record holds) in one write, after a newline when
the file ends inside a line (a writer killed mid-line), so a new line never joins a cut one.
`read` yields every line that is a JSON object and counts the others (cut inside a character or a
line, binary garbage, JSON of another shape): a damaged file costs its damaged lines, never the rest.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Iterable, Iterator, NamedTuple


class Lines(NamedTuple):
    """What `read` found: the JSON objects (`rows`, in file order) and how many lines were not one."""

    rows: list
    skipped: int


def line_of(obj: dict) -> bytes:
    """`obj` as one ASCII JSON line (newline-terminated)."""
    return (json.dumps(obj, separators=(",", ":")) + "\n").encode("ascii")


def append(path: Path, objs: Iterable[dict], *, fsync: bool = False) -> int:
    """Appends `objs` as whole lines to `path` (created with its folder); returns how many."""
    lines = [line_of(o) for o in objs]
    if not lines:
        return 0
    data = b"".join(lines)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a+b") as f:
        if f.seek(0, os.SEEK_END) > 0:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                data = b"\n" + data  # the last line was cut: it stays a (skipped) line of its own
        f.write(data)
        f.flush()
        if fsync:
            os.fsync(f.fileno())
    return len(lines)


def _objects(path: Path) -> Iterator[dict | None]:
    with open(path, "rb") as f:
        for raw in f:
            raw = raw.strip()
            if not raw:
                continue
            try:
                obj = json.loads(raw.decode("utf-8"))
            except (ValueError, RecursionError):  # not UTF-8 (UnicodeDecodeError), not JSON, nested too deep
                obj = None
            yield obj if isinstance(obj, dict) else None


def read(path: Path) -> Lines:
    """The JSON-object lines of `path` (none when it does not exist) and the count of the other lines."""
    if not path.exists():
        return Lines([], 0)
    objs = list(_objects(path))
    rows = [o for o in objs if o is not None]
    return Lines(rows, len(objs) - len(rows))
