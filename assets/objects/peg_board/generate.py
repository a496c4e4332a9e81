"""Writes peg_board/object.yaml: a wooden shape-sorter board with a round, a square and a triangular hole.

Run `python assets/objects/peg_board/generate.py` after changing a dimension here; the test
tests/test_insert_round_peg_library.py checks the committed file is this script's output.

Board frame: the origin at the centre of its bottom, the holes in a row along y (round at -PITCH,
square at 0, triangle at +PITCH, its apex towards +y). Drawn as two extruded halves of the board (split
along x = 0 through the holes' centres, so each half is a simple polygon with notches) and a dark
felt base seen through the holes. Collision: boxes around each opening (MuJoCo collides convex
pieces): the round hole is an octagon of apothem ROUND_R, the square one SQUARE_HALF, the triangle's
boxes lie on its sides. The round peg (radius 19 mm) fits only the round hole.
"""

from __future__ import annotations

import copy
import math

from sim2d3d.library.generated import object_text, r6, write_beside
from sim2d3d.library.sorter_holes import HoleSizes, collider_box
from sim2d3d.library.sorter_holes import half_polygon as sorter_polygon

HEIGHT = 0.035  # board thickness [m]
HALF_X = 0.055  # half width across the row of holes [m]
PITCH = 0.095  # hole spacing along y [m]; each hole's cell is PITCH long
ROUND_R = 0.027  # round hole radius (collision: octagon apothem) [m]
SQUARE_HALF = 0.017  # square hole half side [m] (< the round peg's radius: it does not fit)
TRIANGLE_IN_R = 0.017  # triangular hole's inradius [m] (< the round peg's radius)
ROUND_SEGMENTS = 48  # around the full circle

HOLES = (("round", -PITCH), ("square", 0.0), ("triangle", PITCH))
HALF_Y = 1.5 * PITCH


SIZES = HoleSizes(ROUND_R, SQUARE_HALF, TRIANGLE_IN_R, ROUND_SEGMENTS)
_r, _box = r6, collider_box


def half_polygon(side: int) -> list:
    """The half board on the side `side` (-1: x <= 0, +1: x >= 0) as a polygon (x, y) [m]."""
    return sorter_polygon(side, HOLES, HALF_X, HALF_Y, SIZES)


def _frame(yc: float, ax: float, y_lo: float, y_hi: float) -> list:
    """Four boxes filling the cell around an opening |x| < ax, y_lo < y < y_hi (cell: yc +- PITCH / 2)."""
    h, c = HEIGHT / 2, PITCH / 2
    out = [_box([(HALF_X - ax) / 2, c, h], [s * (ax + HALF_X) / 2, yc, h]) for s in (-1, 1)]
    out.append(_box([ax, (y_lo - (yc - c)) / 2, h], [0.0, (yc - c + y_lo) / 2, h]))
    out.append(_box([ax, ((yc + c) - y_hi) / 2, h], [0.0, (yc + c + y_hi) / 2, h]))
    return out


def collision() -> list:
    h, out = HEIGHT / 2, []
    for shape, yc in HOLES:
        if shape == "round":
            a = ROUND_R
            out += _frame(yc, a, yc - a, yc + a)
            w = 0.5 * a  # corner fillers on the diagonals: the square opening becomes an octagon
            for k in range(4):
                ang = math.pi / 4 + k * math.pi / 2
                out.append(_box([w / 2, 0.45 * a, h], [(a + w / 2) * math.cos(ang), yc + (a + w / 2) * math.sin(ang), h],
                                math.degrees(ang)))
        elif shape == "square":
            out += _frame(yc, SQUARE_HALF, yc - SQUARE_HALF, yc + SQUARE_HALF)
        else:
            r = TRIANGLE_IN_R
            ax = math.sqrt(3) * r
            out += _frame(yc, ax, yc - r, yc + 2 * r)
            side = 2 * ax  # equilateral: a box on each slanted side fills the bounding box's corner beside it
            w = ax * 3 * r / side  # the corner's distance from the side
            for s in (-1, 1):
                mid = (s * ax / 2, yc + r / 2)
                normal = (s * math.sqrt(3) / 2, 0.5)  # away from the triangle
                ang = math.degrees(math.atan2(3 * r, -s * ax))
                out.append(_box([side / 2, w / 2, h], [mid[0] + normal[0] * w / 2, mid[1] + normal[1] * w / 2, h], ang))
    return out


WOOD = {"rgba": [0.78, 0.62, 0.42, 1], "specular": 0.3, "shininess": 0.4, "texture": "wood", "seed": 41,
        "params": {"color": [0.78, 0.62, 0.42], "dark": [0.6, 0.45, 0.28], "planks": 1, "rings": 4.0}}
FELT = {"rgba": [0.12, 0.11, 0.1, 1], "specular": 0.05, "shininess": 0.05}


def definition() -> dict:
    halves = [{"mesh": {"extrude": {"polygon_xy": half_polygon(s), "height": HEIGHT}}, "material": copy.deepcopy(WOOD)}
              for s in (-1, 1)]
    felt = {"mesh": {"rounded_box": {"size": [2 * HALF_X - 0.004, 2 * HALF_Y - 0.004, 0.001], "radius": 0.0004,
                                     "segments": 1}},
            "pos": [0.0, 0.0, 0.0007], "material": FELT}
    return {
        "category": "board",
        "nouns": ["board", "peg board", "shape sorter", "shape sorter board"],
        "adjectives": ["wooden"],
        "base": "fixed",
        "mass": 0.5,
        "friction": [0.8, 0.005, 0.0001],
        "visual": [*halves, felt],
        "collision": collision(),
        "grasp": None,
        "container": {"floor": [0.0, _r(HOLES[0][1]), 0.0], "half": [0.014, 0.014]},
    }


HEADER = ("# peg_board: a wooden shape-sorter board with a round, a square and a triangular hole (round at\n"
          f"# y = {-PITCH} m, square at 0, triangle at +{PITCH}); written by generate.py beside it: edit that, not this\n")


def text() -> str:
    return object_text(HEADER, definition())


if __name__ == "__main__":
    write_beside(__file__, text())
