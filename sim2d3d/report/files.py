"""Writing a tool's output files whatever the records hold: one checked `out=` folder, UTF-8 text
that never fails on a lone surrogate, and files that appear whole or not at all.

Any string of a record may hold a lone UTF-16 surrogate (a model's answer cut inside a ``\\ud83d``
escape reads back as one); UTF-8 cannot encode it, so :func:`safe_text` writes it as U+FFFD (a
surrogate *pair* becomes the character it stands for). Every file goes to a temporary name next to
its target and is renamed over it (:func:`write_text`, :func:`copy_file`): an error leaves the old
file, or none, never an empty or half-written one, and no temporary file behind.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from sim2d3d.config.paths import expand
from sim2d3d.results.jsonsafe import utf8_text

REPLACEMENT = "\ufffd"


class OutError(ValueError):
    """An `out=` that cannot be a folder of outputs (empty, a file, not creatable): one line."""


safe_text = utf8_text
"""`text` as UTF-8 can hold it (results.jsonsafe.utf8_text, the one such function)."""


def check_out(value, key: str = "out") -> Path:
    """The folder `value` names (not created yet); `OutError` when it is empty or names a file."""
    text = "" if value is None else os.fspath(value)
    if not str(text).strip():
        raise OutError(f"{key}= is empty: give the folder to write to")
    try:
        path = expand(str(text))
    except ValueError as e:
        raise OutError(f"{key}={safe_text(str(text))}: {e}") from None
    if path.exists() and not path.is_dir():
        raise OutError(f"{key}={safe_text(str(text))} is a file, not a folder: give a folder to write to")
    return path


def make_out(value, key: str = "out") -> Path:
    """`check_out`, and the folder made (parents too); `OutError` when it cannot be."""
    path = check_out(value, key)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutError(f"{key}={safe_text(str(value))}: cannot make the folder ({e.strerror or e})") from None
    return path


def _tmp(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def write_text(path: Path, text: str) -> Path:
    """Writes `text` (UTF-8, see `safe_text`) to `path` via a temporary file and a rename."""
    return write_bytes(path, safe_text(text).encode("utf-8"))


def write_bytes(path: Path, data: bytes) -> Path:
    path = Path(path)
    tmp = _tmp(path)
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def copy_file(src: Path, dst: Path) -> Path:
    """Copies the regular file `src` to `dst` (via a temporary file and a rename)."""
    dst = Path(dst)
    tmp = _tmp(dst)
    try:
        shutil.copyfile(src, tmp)
        os.replace(tmp, dst)
    finally:
        tmp.unlink(missing_ok=True)
    return dst
