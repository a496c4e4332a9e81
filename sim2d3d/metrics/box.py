"""Intersection over union of axis-aligned xyxy boxes (any consistent units)."""

from __future__ import annotations

import math

import numpy as np


def box_from_xywh(x: float, y: float, width: float, height: float) -> np.ndarray:
    """ShareRobot's ``{x, y, width, height}`` (top-left + size) -> xyxy."""
    return np.array([x, y, x + width, y + height], dtype=float)


def iou(box_a, box_b) -> float:
    """IoU of two xyxy boxes in [0, 1].

    Robust by definition: corners are sorted first (a box given as x2, y2, x1, y1 means the same
    region); a zero-area box or any non-finite coordinate gives 0.0 (no measurable overlap).
    """
    a = np.asarray(box_a, dtype=float).reshape(4)
    b = np.asarray(box_b, dtype=float).reshape(4)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return 0.0
    ax1, ax2 = sorted((a[0], a[2]))
    ay1, ay2 = sorted((a[1], a[3]))
    bx1, bx2 = sorted((b[0], b[2]))
    by1, by2 = sorted((b[1], b[3]))
    iw = max(0.0, min(ax2, bx2) - max(ax1, bx1))
    ih = max(0.0, min(ay2, by2) - max(ay1, by1))
    inter = iw * ih
    union = (ax2 - ax1) * (ay2 - ay1) + (bx2 - bx1) * (by2 - by1) - inter
    if not (union > 0.0) or not math.isfinite(union):
        return 0.0
    return float(min(1.0, max(0.0, inter / union)))
