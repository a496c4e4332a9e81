"""The files and folders a command line names (`out=`, `answer=`, a sweep folder): checked before any
work starts, each a one-line ConfigError naming the key, never a traceback after the first episode."""

from __future__ import annotations

import tempfile
from pathlib import Path

from sim2d3d.config.sections import ConfigError


def expand(text: str) -> Path:
    """`text` as a path, a leading ``~`` or ``~user`` expanded; ValueError for a ``~user`` of no known user
    (or a ``~`` without a home folder), which `Path.expanduser` raises as a RuntimeError."""
    try:
        return Path(text).expanduser()
    except RuntimeError:
        raise ValueError(f"{text.split('/', 1)[0]} is no home folder (no such user)") from None


def _given(value, key: str, sep: str = "=") -> Path:
    text = "" if value is None else str(value)
    if not text.strip():
        raise ConfigError(f"{key}= is empty; give a path")
    try:
        return expand(text)
    except ValueError as e:
        raise ConfigError(f"{key}{sep}{text}: {e}") from None


def out_dir(value, key: str = "out") -> Path:
    """The folder `value`, made (parents too) and checked writable."""
    path = _given(value, key)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{key}={value}: is a file, not a folder")
    _writable_folder(path, key, value)
    return path


def _writable_folder(folder: Path, key: str, value) -> None:
    """Makes `folder` (parents too) and checks a file can be made in it; a ConfigError naming `key=value`."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        raise ConfigError(f"{key}={value}: cannot write there ({e.strerror or e})") from None


def out_file(value, key: str) -> Path:
    """The file `value` will be written to: not a folder, in a folder that is made and can be written."""
    path = _given(value, key)
    if path.is_dir():
        raise ConfigError(f"{key}={value}: is a folder, not a file")
    parent = path.parent
    if parent.exists() and not parent.is_dir():
        raise ConfigError(f"{key}={value}: {parent} is a file, not a folder")
    _writable_folder(parent, key, value)
    return path


def in_file(value, key: str) -> Path:
    """The existing, readable file `value`."""
    path = _given(value, key)
    if path.is_dir():
        raise ConfigError(f"{key}={value}: is a folder, not a file")
    if not path.is_file():
        raise ConfigError(f"{key}={value}: {'not a regular file' if path.exists() else 'no such file'}")
    try:
        with open(path, "rb"):
            pass
    except OSError as e:
        raise ConfigError(f"{key}={value}: cannot read it ({e.strerror or e})") from None
    return path


def in_dir(value, key: str, holds: str = "", sep: str = "=") -> Path:
    """The existing folder `value` (holding the file `holds`, when given); `sep`: between key and value
    in the message (`out=DIR`, `summarize DIR`)."""
    path = _given(value, key, sep)
    if not path.is_dir():
        raise ConfigError(f"{key}{sep}{value}: {'is a file, not a folder' if path.exists() else 'no such folder'}")
    if holds and not (path / holds).is_file():
        raise ConfigError(f"{key}{sep}{value}: holds no {holds}")
    return path
