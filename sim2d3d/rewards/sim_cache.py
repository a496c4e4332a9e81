"""SimReward's cache of episode records, keyed by what determines the episode.

The key (:func:`cache_key`) hashes scene, seed, preset, the call the completion answers, the
completion text and the sim settings (the episode's run config without scene and seed, and the
sim2d3d version), so a changed setting never reuses a record. In memory always; with a `path`, also a
JSONL file (``{"key", "record"}`` per line, appended as whole lines and read back at start, see
:mod:`sim2d3d.rewards.jsonl`) that outlives the trainer process. A line that is not an entry this
version can score (cut, binary garbage, JSON of another shape, a record without what the reward
reads) is skipped and counted (`skipped`, logged): its episode runs again.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import numbers
import os
import re
from pathlib import Path

from sim2d3d.results import EpisodeResult, Failure
from sim2d3d.results.record import ParseInfo
from sim2d3d.rewards import jsonl

log = logging.getLogger("sim2d3d.rewards.sim")

KEY = re.compile(r"[0-9a-f]{64}")
"""A cache key: a SHA-256 hex digest."""


def cache_key(scene: str, seed: int, preset: str, asks: str, text: str, settings_hash: str) -> str:
    """A stable hex digest of everything an episode's record depends on (of any str, a lone surrogate too)."""
    blob = json.dumps([scene, int(seed), preset, asks, text, settings_hash], ensure_ascii=False)
    return hashlib.sha256(blob.encode("utf-8", "surrogatepass")).hexdigest()


def _number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def scorable(record) -> bool:
    """`record` holds what `SimReward.reward_of` reads, with its types (a foreign line may not)."""
    return (isinstance(record, EpisodeResult) and isinstance(record.scene, str) and isinstance(record.seed, int)
            and isinstance(record.success, bool) and _number(record.progress) and math.isfinite(record.progress)
            and isinstance(record.subgoals, dict) and isinstance(record.run, dict)
            and isinstance(record.parse, (ParseInfo, type(None))) and record.failure != Failure.ERROR)


def entry(row: dict) -> tuple[str, EpisodeResult] | None:
    """The (key, record) of a cache line's object, or None when it is not one this version can score."""
    key, data = row.get("key"), row.get("record")
    if not (isinstance(key, str) and KEY.fullmatch(key) and isinstance(data, dict)):
        return None
    try:
        record = EpisodeResult.from_dict(data)
    except Exception:  # noqa: BLE001 - a record of another shape, whatever it raises: skipped
        return None
    return (key, record) if scorable(record) else None


class RecordCache:
    """`get(key) -> EpisodeResult | None`, `put(key, record)`; on disk too when `path` is given."""

    def __init__(self, path: str | os.PathLike | None = None):
        self.records: dict[str, EpisodeResult] = {}
        self.skipped = 0  # lines of the file that were not a usable entry
        self.path = Path(path).expanduser() if path else None
        if self.path is not None:
            if self.path.exists() and not self.path.is_file():
                raise ValueError(f"SimReward: cache_path={str(self.path)!r} is not a file (a JSONL file, or none yet)")
            self._load()

    def _load(self) -> None:
        lines = jsonl.read(self.path)
        entries = [entry(row) for row in lines.rows]
        self.records.update(e for e in entries if e is not None)
        self.skipped = lines.skipped + sum(e is None for e in entries)
        if self.skipped:
            log.warning("SimReward: cache %s: %d line(s) unreadable, skipped (their episodes run again); %d "
                        "record(s) kept", self.path, self.skipped, len(self.records))

    def __len__(self) -> int:
        return len(self.records)

    def get(self, key: str) -> EpisodeResult | None:
        return self.records.get(key)

    def put(self, key: str, record: EpisodeResult) -> None:
        """Keeps `record`; on disk as one whole line (a failed write is logged: the record stays in memory)."""
        self.records[key] = record
        if self.path is None:
            return
        try:
            jsonl.append(self.path, [{"key": key, "record": record.to_dict()}])
        except OSError as e:
            log.error("SimReward: cache %s: cannot append (%s); the record is kept in memory only", self.path, e)
