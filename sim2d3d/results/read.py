"""The one reader of record files (``episodes.jsonl``: one `EpisodeResult.to_dict` per line) for the
tools that read them back (compare, report, the sweep's store).

Every line is parsed and type-checked (`EpisodeResult.from_dict`, see `results.schema`). A line
that is not a record (not JSON, cut short, a field of the wrong type) is a `Skipped`, which says
where and why (``episodes.jsonl:4: field 'success' must be a bool (true or false), got str``); a tool
that can go on without it counts it and shows `problem_lines`, one that cannot raises it as one line.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Iterator, NamedTuple, Sequence

from sim2d3d.results.fields import printable
from sim2d3d.results.record import EpisodeResult

SHOWN_PROBLEMS = 5  # distinct problems listed one per line; the rest are counted
MAX_LINE_BYTES = 64 << 20  # a longer line is skipped unread (no record is near it: answers are cut at the source)


class Skipped(NamedTuple):
    """A line that is not a record: the file, its line number and why."""

    path: str
    line: int
    reason: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.reason}"


class Records(NamedTuple):
    """What a record file holds: its records in file order and the lines skipped."""

    records: list
    skipped: list


def parse_line(line: bytes, last: bool = False):
    """The JSON object of one line, or the reason it is none (a string)."""
    try:
        data = json.loads(line)
    except RecursionError:
        return "not JSON: nested too deeply"
    except ValueError as e:  # JSONDecodeError, UnicodeDecodeError, an integer of too many digits
        cut = last and not line.endswith(b"\n")
        return "a cut last line (the writer was stopped mid-line)" if cut else f"not JSON ({str(e)[:120]})"
    return data if isinstance(data, dict) else f"not a JSON object but {type(data).__name__}"


def _raw_lines(f, limit: int) -> Iterator[bytes | None]:
    """The lines of binary file `f`; None for one longer than `limit` bytes (read past, never held)."""
    while True:
        line = f.readline(limit + 1)
        if not line:
            return
        if len(line) <= limit or line.endswith(b"\n"):
            yield line
            continue
        while line and not line.endswith(b"\n"):
            line = f.readline(1 << 20)
        yield None


def lines(path: str | Path, limit: int = MAX_LINE_BYTES) -> Iterator[tuple[int, object]]:
    """``(line number, dict or reason)`` for every non-blank line of `path`."""
    with open(path, "rb") as f:
        raw = _raw_lines(f, limit)
        line = next(raw, b"")
        i = 1
        while line != b"":
            following = next(raw, b"")
            if line is None:
                yield i, f"a line longer than {limit} bytes"
            elif line.strip():
                yield i, parse_line(line, last=following == b"")
            line, i = following, i + 1


def record_of(data: dict) -> EpisodeResult | str:
    """The record of a parsed line, or the reason it is none."""
    try:
        return EpisodeResult.from_dict(data)
    except RecursionError:
        return "nested too deeply"
    except (TypeError, ValueError) as e:
        return str(e)


def read_jsonl(path: str | Path) -> Records:
    """Every record of a JSONL file, and every line that is not one (see `Skipped`)."""
    records, skipped = [], []
    for i, data in lines(path):
        got = record_of(data) if isinstance(data, dict) else data
        if isinstance(got, EpisodeResult):
            records.append(got)
        else:
            skipped.append(Skipped(str(path), i, got))
    return Records(records, skipped)


def identity(record: EpisodeResult) -> str:
    """A record's sweep key, or ``scene/seed=N`` for a record without one (a single run's)."""
    return record.key or f"{record.scene}/seed={record.seed}"


def last_by_key(records: Sequence[EpisodeResult]) -> tuple[list, int]:
    """The last record of each key (as every reader of a store does), and how many keys had more than one."""
    last = {identity(r): r for r in records}
    counts = Counter(identity(r) for r in records)
    return list(last.values()), sum(1 for c in counts.values() if c > 1)


def problem_lines(skipped: Sequence[Skipped], limit: int = SHOWN_PROBLEMS) -> list[str]:
    """One line per distinct problem (its first place, and how many more lines have it), at most
    `limit` of them, then a count of the rest."""
    if not skipped:
        return []
    first: dict = {}
    count: Counter = Counter()
    for s in skipped:
        first.setdefault(s.reason, s)
        count[s.reason] += 1
    out = []
    for reason, s in list(first.items())[:limit]:
        more = f" (and {count[reason] - 1} more line(s) like it)" if count[reason] > 1 else ""
        out.append(f"{printable(s.path)}:{s.line}: {printable(reason, 400)}{more}")
    rest = sum(count[r] for r in list(first)[limit:])
    if rest:
        out.append(f"... and {rest} more skipped line(s) with {len(first) - limit} other problem(s)")
    return out
