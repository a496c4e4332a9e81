"""episodes.jsonl: one `EpisodeResult` per line (``to_dict()``), appended (flush + fsync) as each
episode ends; read back with ``EpisodeResult.from_dict``.

One line per episode: a resume that runs an episode again (its worker was lost, see
:mod:`sim2d3d.sweep.attempts`) appends the new record, and closing the store rewrites the file
without the superseded lines (a temporary file, fsync'd, then renamed over it: an interruption at any
point leaves either file whole). A store killed before it closed leaves both lines; readers take the
last one, and the next open compacts the file.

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

from sim2d3d.results import EpisodeResult
from sim2d3d.results.fields import printable
from sim2d3d.results.read import lines, parse_line, record_of

EPISODES = "episodes.jsonl"
MANIFEST = "sweep.json"


def iter_records(path: str | Path) -> Iterator[EpisodeResult]:
    """Records of an episodes.jsonl (read with :func:`sim2d3d.results.read.lines`), skipping lines that
    are not JSON objects (a truncated line) or have no ``key``.

    A keyed line that is not a record (a field of the wrong type, a failure category no version
    knows) is an error naming the file, line and field: corrupt data is never silently re-run.
    """
    p = Path(path)
    if not p.exists():
        return
    for i, data in lines(p):
        if not (isinstance(data, dict) and "key" in data):
            continue
        got = record_of(data)
        if not isinstance(got, EpisodeResult):
            raise ValueError(f"{printable(str(p))}:{i}: not an episode record: {printable(got, 400)}")
        yield got


def load_records(path: str | Path) -> dict[str, EpisodeResult]:
    """Records by key (the last one wins)."""
    return {r.key: r for r in iter_records(path)}


def _line_key(line: bytes) -> str | None:
    data = parse_line(line)
    key = data.get("key") if isinstance(data, dict) else None
    return key if isinstance(key, str) else None


def compact(path: str | Path) -> int:
    """Rewrites `path` keeping only the last line of each key (other lines as they are, in their
    order); returns how many lines were dropped. The new file replaces the old one atomically."""
    p = Path(path)
    if not p.exists():
        return 0
    with open(p, "rb") as f:
        keys = [_line_key(line) for line in f]
    last = {k: i for i, k in enumerate(keys) if k is not None}
    drop = len(keys) - len(last) - keys.count(None)
    if not drop:
        return 0
    tmp = p.with_name(p.name + ".compact.tmp")
    try:
        with open(p, "rb") as src, open(tmp, "wb") as dst:
            dst.writelines(line for i, (line, k) in enumerate(zip(src, keys)) if k is None or last[k] == i)
            dst.flush()
            os.fsync(dst.fileno())
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)
    dir_fd = os.open(p.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return drop


def _old_manifest(path: Path) -> dict:
    """The sweep.json already in a folder; ManifestMismatch (one line) when it is not one (a folder,
    not UTF-8, not JSON, nested too deeply, not an object): a sweep never resumes from what it cannot read."""
    try:
        old = json.loads(path.read_bytes())
        why = "" if isinstance(old, dict) else f"JSON {type(old).__name__}, not an object"
    except RecursionError:
        why = "nested too deeply"
    except (OSError, ValueError) as e:
        why = getattr(e, "strerror", None) or str(e)[:120]
    if not why:
        return old
    raise ManifestMismatch(f"{printable(str(path))} is not a sweep manifest ({printable(why)}); use another out=, "
                           "or move it away to start this sweep there")


class ManifestMismatch(RuntimeError):
    pass


def config_diff(was: dict, now: dict, limit: int = 6) -> str:
    """The dotted keys whose values differ between two nested configs, as `key: old -> new` (at most `limit`)."""
    def flat(d, prefix=""):
        out = {}
        for k, v in (d.items() if isinstance(d, dict) else ()):
            if isinstance(v, dict) and v:
                out.update(flat(v, f"{prefix}{k}."))
            else:
                out[f"{prefix}{k}"] = v
        return out

    a, b = flat(was), flat(now)
    keys = sorted(k for k in a.keys() | b.keys() if a.get(k, "<absent>") != b.get(k, "<absent>"))
    shown = [f"{k}: {json.dumps(a.get(k, '<absent>'))} -> {json.dumps(b.get(k, '<absent>'))}" for k in keys[:limit]]
    more = f", and {len(keys) - limit} more" if len(keys) > limit else ""
    return ", ".join(shown) + more if keys else "the same values, another layout"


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
        self.compacted = compact(self.path)  # superseded lines left by a store that was killed
        self.records = load_records(self.path)
        self._superseded = 0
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

    def check_manifest(self, manifest: dict, force: bool = False, write: bool = True) -> None:
        """Refuses another base config in this folder; writes `manifest` (unless `write` is false)."""
        path = self.dir / MANIFEST
        if path.exists():
            old = _old_manifest(path)
            if old.get("base_hash") != manifest["base_hash"] and not force:
                base = old.get("base_config")
                diff = config_diff(base if isinstance(base, dict) else {}, manifest["base_config"])
                raise ManifestMismatch(f"out={self.dir} holds a sweep with another base config (was -> now: {diff}); "
                                       f"use another out=, or the same settings to resume")
            if old.get("base_hash") == manifest["base_hash"]:
                return
        if not write:
            return
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True, default=str) + "\n")
        os.replace(tmp, path)

    def done(self, key: str) -> bool:
        return key in self.records

    def append(self, record: EpisodeResult) -> EpisodeResult:
        """Appends `record` (a sweep's: its `key` set) as one line; returns it as a later read will load it."""
        if not record.key:
            raise ValueError(f"record of {record.episode_id} has no sweep key")
        data = record.to_dict()  # strict JSON: NaN / inf already null (and flagged)
        stored = EpisodeResult.from_dict(data)  # checked before it is written: the file holds only records
        line = json.dumps(data, allow_nan=False, separators=(",", ":")) + "\n"
        self._f.write(line.encode())
        self._f.flush()
        os.fsync(self._f.fileno())
        self._superseded += stored.key in self.records
        self.records[stored.key] = stored
        return stored

    def write_file(self, rel: str, data: bytes) -> Path:
        p = self.dir / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_bytes(data)
        os.replace(tmp, p)
        return p

    def close(self) -> None:
        """Closes the file, dropping the lines of the records this store superseded, and the lock."""
        try:
            self._f.close()
            if self._superseded:
                try:
                    compact(self.path)
                except OSError:  # e.g. disk full: readers take the last line; the next open compacts
                    pass
        finally:
            self._lock.close()
