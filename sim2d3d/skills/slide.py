"""Slide: close the fingers round a sliding part's upright knob from above (a box lid's peg) and carry it
in a straight line along the trace, e.g. a lid slid open or shut on its rail.

The turn skill's contract and plan (`skills.turn`: the box is the knob, the trace its axis at the grasp
height, the grasp top-down with the closing axis along the motion, so the trailing finger pushes), the
path always the straight line from the trace's first lifted point to its last: a part on a rail moves
on a line, however the trace bows. A trace whose ends meet asks for no motion: grasp and let go.
"""

from __future__ import annotations

import numpy as np

from sim2d3d.skills.base import register
from sim2d3d.skills.turn import TurnParams, TurnSkill


def slide_path(points: np.ndarray, p: TurnParams) -> tuple[np.ndarray, np.ndarray, str]:
    """The knob's path (2, 3) first -> last at the first point's height, its unit direction (2, 3), and
    kind 'line' (or 'none': a path of one point, when the ends meet)."""
    pts = np.asarray(points, float)
    a, b = pts[0], np.array([pts[-1, 0], pts[-1, 1], pts[0, 2]])
    d = b - a
    length = float(np.hypot(d[0], d[1]))
    if length < 1e-6:
        return a[None].copy(), np.array([[1.0, 0.0, 0.0]]), "none"
    u = d / length
    return np.vstack([a, b]), np.vstack([u, u]), "line"


class SlideSkill(TurnSkill):
    name = "slide"

    def path(self, points: np.ndarray, p: TurnParams) -> tuple[np.ndarray, np.ndarray, str]:
        return slide_path(points, p)


register(SlideSkill())
