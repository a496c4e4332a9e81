"""Where the shipped data folders are, in a source checkout and in an installed wheel."""

from __future__ import annotations

import functools
from pathlib import Path

_PKG = Path(__file__).resolve().parent


@functools.lru_cache(maxsize=None)
def _data_dir(name: str) -> Path:
    """The shipped folder `name` (found once per process: a scene build asks ~800 times)."""
    installed = _PKG / "_data" / name  # wheel layout: sim2d3d/_data/{assets,scenes}
    if installed.is_dir():
        return installed
    source = _PKG.parent / name  # source checkout / editable install
    if source.is_dir():
        return source
    raise FileNotFoundError(f"sim2d3d data folder {name!r} not found at {installed} or {source}")


def assets_dir() -> Path:
    """Folder holding robot and object MJCF (top-level `assets/`)."""
    return _data_dir("assets")


def scenes_dir() -> Path:
    """Folder holding one sub-folder per scene (top-level `scenes/`)."""
    return _data_dir("scenes")
