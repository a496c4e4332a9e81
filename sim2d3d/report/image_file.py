"""Reading and writing image files by any path: OpenCV's own `imread` / `imwrite` crash the process
(a segmentation fault) on a path that is not UTF-8 (a lone surrogate: a folder named with a byte
such as 0xff), so the bytes go through Python's file functions and OpenCV only codes them."""

from __future__ import annotations

import os

import cv2
import numpy as np


def read_image(path, flags: int = cv2.IMREAD_COLOR):
    """The BGR image at `path`, or None when it is not one (missing, unreadable, not an image)."""
    try:
        data = np.fromfile(os.fspath(path), np.uint8)
    except (OSError, ValueError):
        return None
    return cv2.imdecode(data, flags) if data.size else None


def write_image(path, bgr, params=()) -> bool:
    """Writes `bgr` to `path`, coded by its extension (``.png``, ``.jpg``); False when it cannot be."""
    ext = os.path.splitext(os.fspath(path))[1] or ".png"
    try:
        ok, data = cv2.imencode(ext, bgr, list(params))
    except cv2.error:
        return False
    if not ok:
        return False
    with open(path, "wb") as f:
        f.write(data.tobytes())
    return True
