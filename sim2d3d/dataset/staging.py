"""What makes a dataset run resumable: per-episode staged files and the folder's manifest.

Each finished episode is staged as `DIR/.staging/<split>/<index>.json` (its rows, or why it was
skipped), written after its image and atomically (temporary file, fsync, rename), so a file that
exists is whole. A rerun of the same command skips staged episodes and episodes already in the
final files. `DIR/dataset.json` holds, per split, what made it (the command's identity), whether it
is complete, and its counts; a rerun with another command into the same folder and split is refused.

Two runs may fill one folder at once with different splits (`split=train` and `split=val`, as the
README's layout has it): each updates the manifest under an exclusive lock (`DIR/.dataset.json.lock`,
held for the read, change and rename only), so neither entry is lost; a second run of a split that
is being written is refused (`DIR/.<split>.lock`, held for the whole run, released by the kernel
however the process ends).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable, Iterator

from sim2d3d.config import ConfigError
from sim2d3d.results.fields import boolean, json_object, json_value, list_of, printable, record, text
from sim2d3d.results.schema import COUNT

MANIFEST = "dataset.json"
STAGING = ".staging"


def atomic_write(path: Path, data: bytes) -> None:
    """`data` to `path` via a temporary file, fsync'd, then renamed (a reader never sees half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    # hidden (`datasets` never reads a half-written shard) and unique (two writers never share one)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp's 0600 is not what a plain open() gives the final file
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def dumps(obj) -> bytes:
    """Canonical JSON bytes (sorted keys: the same record gives the same bytes)."""
    return json.dumps(obj, sort_keys=True, ensure_ascii=False, allow_nan=False).encode("utf-8")


class Staging:
    """The staged episodes of one split of a run in progress."""

    def __init__(self, out: Path, split: str):
        self.dir = Path(out) / STAGING / split

    def _json(self, index: int) -> Path:
        return self.dir / f"{index:08d}.json"

    def png_path(self, index: int) -> Path:
        return self.dir / f"{index:08d}.png"

    def staged(self) -> set[int]:
        """Indices of the episodes staged so far."""
        if not self.dir.is_dir():
            return set()
        return {int(p.stem) for p in self.dir.glob("*.json") if p.stem.isdigit()}

    def put(self, index: int, record: dict, png: bytes | None, png_path: Path | None) -> None:
        """Stages an episode: its image first (when it has one), then its record."""
        if png is not None:
            atomic_write(png_path, png)
        atomic_write(self._json(index), dumps(record))

    def record(self, index: int) -> dict:
        return json.loads(self._json(index).read_text(encoding="utf-8"))

    def drop_images(self, indices) -> None:
        for i in indices:
            self.png_path(i).unlink(missing_ok=True)

    def clear(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)
        try:
            self.dir.parent.rmdir()  # .staging/, once no other split is in progress
        except OSError:
            pass


class DatasetMismatch(ConfigError):
    """The folder already holds this split made by another command (or another format)."""


ENTRY = record({"identity": json_object, "complete": boolean, "episodes": COUNT, "rows": COUNT,
                "files": list_of(text), "skipped": list_of(json_object)}, required=("identity",), rest=json_value)
"""A split's entry in dataset.json (what `finish` writes): a resumed or complete split trusts it."""


def read_manifest(out: Path) -> dict:
    path = Path(out) / MANIFEST
    if not path.exists():
        return {"splits": {}}
    try:
        manifest = json.loads(path.read_bytes())
    except RecursionError:
        raise DatasetMismatch(f"{path}: not a dataset manifest (nested too deeply)") from None
    except (OSError, ValueError) as e:  # a folder, not UTF-8, not JSON
        raise DatasetMismatch(f"{path}: not a dataset manifest ({getattr(e, 'strerror', None) or str(e)[:120]})") from None
    splits = manifest.get("splits") if isinstance(manifest, dict) else None
    if not isinstance(splits, dict) or not all(isinstance(e, dict) and isinstance(e.get("identity"), dict)
                                               for e in splits.values()):
        raise DatasetMismatch(f"{path}: not a dataset manifest (expected {{\"splits\": {{split: {{\"identity\": ...}}}}}})")
    try:
        for split, entry in splits.items():
            splits[split] = ENTRY(entry, f"splits.{split}")
    except (ValueError, RecursionError) as e:  # FieldError: a field of the wrong type
        raise DatasetMismatch(f"{path}: not a dataset manifest ({printable(str(e), 300)})") from None
    return manifest


def _differences(a: dict, b: dict) -> list[str]:
    return sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))


@contextlib.contextmanager
def _locked(path: Path, blocking: bool = True) -> Iterator[bool]:
    """An exclusive flock on `path` (made if missing) while the block runs; yields False when
    `blocking` is false and another process holds it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        except BlockingIOError:
            yield False
            return
        try:
            yield True
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


@contextlib.contextmanager
def split_lock(out: Path, split: str) -> Iterator[None]:
    """Held while a run writes `split` into `out`; RuntimeError when another run is writing it."""
    lock = Path(out) / f".{split}.lock"
    with _locked(lock, blocking=False) as mine:
        if not mine:
            raise RuntimeError(f"another dataset run is writing split={split} into {out} (lock {lock}); "
                               "wait for it, or rerun the same command once it ends to resume")
        yield


def update_manifest(out: Path, change: Callable[[dict], object]) -> object:
    """Reads the manifest, applies `change` to it, writes it back, all under the folder's manifest lock
    (another run's update in between is never lost); returns what `change` returned."""
    with _locked(Path(out) / f".{MANIFEST}.lock"):
        manifest = read_manifest(out)
        result = change(manifest)
        atomic_write(Path(out) / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True).encode())
        return result


def begin(out: Path, identity: dict) -> dict:
    """The split's manifest entry, started or resumed; DatasetMismatch if `out` holds another dataset there."""
    return update_manifest(out, lambda manifest: _begin(manifest, out, identity))


def _begin(manifest: dict, out: Path, identity: dict) -> dict:
    split, fmt = identity["split"], identity["format"]
    others = {s: e["identity"].get("format") for s, e in manifest["splits"].items() if e["identity"].get("format") != fmt}
    if others:
        raise DatasetMismatch(f"{out} holds format={next(iter(others.values()))} splits ({', '.join(others)}); "
                              f"format={fmt} goes into another out=")
    entry = manifest["splits"].get(split)
    if entry is not None and entry["identity"] != identity:
        diff = ", ".join(_differences(entry["identity"], identity))
        raise DatasetMismatch(f"{out} already holds split={split} made by another command (it differs in: {diff}); "
                              "rerun that command to resume it, or use another out=")
    if entry is None:
        entry = {"identity": identity, "complete": False}
        manifest["splits"][split] = entry
    return entry


def finish(out: Path, split: str, summary: dict) -> None:
    """Marks the split complete with its counts and files."""
    update_manifest(out, lambda manifest: manifest["splits"][split].update(summary, complete=True))
