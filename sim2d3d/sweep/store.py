"""episodes.jsonl: one full result record per line, appended (flush + fsync) as each episode ends.

Opening tolerates a truncated last line (a SIGKILL mid-write): it is dropped and the file cut back
to the last complete line, so the next append starts on a line of its own. An exclusive lock
(``.lock``, released by the kernel however the process ends) keeps two sweeps out of one folder.
``sweep.json`` holds the base config hash; a rerun with a different base config is refused.
"""

from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path
from typing import Iterator

EPISODES = "episodes.jsonl"
MANIFEST = "sweep.json"


def iter_records(path: str | Path) -> Iterator[dict]:
    """Records of a episodes.jsonl, skipping lines that do not parse (a truncated last line)."""
    p = Path(path)
    if not p.exists():
        return
    with open(p, "rb") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                rec = json.loads(line)
            except (json.JSONDecodeError, UnicodeDecodeError):
                continue
            if isinstance(rec, dict) and "key" in rec:
                yield rec


def load_records(path: str | Path) -> dict[str, dict]:
    """Records by key (the last one wins)."""
    return {r["key"]: r for r in iter_records(path)}


def _finite(obj):
    import math

    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


class ManifestMismatch(RuntimeError):
    pass


class EpisodeStore:
    def __init__(self, out_dir: str | Path):
        self.dir = Path(out_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.path = self.dir / EPISODES
        self._lock = open(self.dir / ".lock", "w")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise RuntimeError(f"another sweep is writing to {self.dir} (lock {self.dir / '.lock'})") from None
        self.dropped_bytes = self._repair()
        self.records = load_records(self.path)
        self._f = open(self.path, "ab")

    def _repair(self) -> int:
        """Cuts an incomplete last line off (returns how many bytes were dropped)."""
        if not self.path.exists():
            return 0
        size = self.path.stat().st_size
        if size == 0:
            return 0
        with open(self.path, "rb+") as f:
            f.seek(-1, os.SEEK_END)
            if f.read(1) == b"\n":
                return 0
            pos = size
            chunk = 65536
            while pos > 0:  # find the last newline
                start = max(0, pos - chunk)
                f.seek(start)
                buf = f.read(pos - start)
                i = buf.rfind(b"\n")
                if i >= 0:
                    keep = start + i + 1
                    break
                pos = start
            else:
                keep = 0
            f.truncate(keep)
            f.flush()
            os.fsync(f.fileno())
            return size - keep

    def check_manifest(self, manifest: dict, force: bool = False) -> None:
        path = self.dir / MANIFEST
        if path.exists():
            old = json.loads(path.read_text())
            if old.get("base_hash") != manifest["base_hash"] and not force:
                raise ManifestMismatch(
                    f"{self.dir} holds a sweep with another base config ({old.get('base_hash')} != "
                    f"{manifest['base_hash']}):\n  was: {json.dumps(old.get('base_config'), sort_keys=True)}\n"
                    f"  now: {json.dumps(manifest['base_config'], sort_keys=True)}\nuse another out=")
            if old.get("base_hash") == manifest["base_hash"]:
                return
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True, default=str) + "\n")
        os.replace(tmp, path)

    def done(self, key: str) -> bool:
        return key in self.records

    def append(self, record: dict) -> None:
        try:
            line = json.dumps(record, allow_nan=False, default=str, separators=(",", ":")) + "\n"
        except ValueError:  # NaN / inf somewhere: stored as null
            line = json.dumps(_finite(record), allow_nan=False, default=str, separators=(",", ":")) + "\n"
        self._f.write(line.encode())
        self._f.flush()
        os.fsync(self._f.fileno())
        self.records[record["key"]] = record

    def write_file(self, rel: str, data: bytes) -> Path:
        p = self.dir / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_bytes(data)
        os.replace(tmp, p)
        return p

    def close(self) -> None:
        try:
            self._f.close()
        finally:
            self._lock.close()
