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

from sim2d3d.library.generated import object_text, r6, write_beside
from sim2d3d.library.sorter_holes import HoleSizes, plate_colliders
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
_r = r6


def half_polygon(side: int) -> list:
    """The half board on the side `side` (-1: x <= 0, +1: x >= 0) as a polygon (x, y) [m]."""
    return sorter_polygon(side, HOLES, HALF_X, HALF_Y, SIZES)


def collision() -> list:
    cells = [(yc - PITCH / 2, yc + PITCH / 2) for _, yc in HOLES]  # each hole's cell is PITCH long
    return plate_colliders(HOLES, cells, HALF_X, HEIGHT / 2, HEIGHT / 2, SIZES)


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
