"""Writes shape_sorter_box/object.yaml: a closed wooden shape-sorter box whose lid has a round, a square and
a triangular hole; a peg dropped through the round hole falls inside.

Run `python assets/objects/shape_sorter_box/generate.py` after changing a dimension here; the test
tests/test_insert_round_peg_library.py checks the committed file is this script's output.

A palette tint (`catalog.tinted`) paints the lid only (the walls have their own wood material).

Box frame: the origin at the centre of its bottom, the holes in a row along y (round at -PITCH, square at
0, triangle at +PITCH, its apex towards +y). Drawn: the lid as two extruded halves (split along x = 0
through the holes' centres, so each half is a simple polygon with notches), four boarded walls, darker
corner posts and a dark floor seen through the holes. Collision (MuJoCo collides convex pieces): boxes
tiling the lid around each opening (the round hole an octagon of apothem ROUND_R, the square one
SQUARE_HALF, boxes on the triangle's sides), the four walls and the floor. The round peg (radius 19 mm) fits only the round hole.
"""

from __future__ import annotations

import copy

from sim2d3d.library.generated import object_text, r6, write_beside
from sim2d3d.library.sorter_holes import HoleSizes, collider_box, plate_colliders
from sim2d3d.library.sorter_holes import half_polygon as sorter_polygon

HEIGHT = 0.095  # the box's height, lid included [m]
LID = 0.008  # lid thickness [m]
WALL = 0.008  # wall thickness [m]
FLOOR = 0.006  # floor thickness [m]
HALF_X = 0.06  # half depth of the walls, across the row of holes [m]
HALF_Y = 0.1  # half width of the walls, along the row [m]
OVERHANG = 0.003  # the lid's rim beyond the walls [m]
PITCH = 0.06  # hole spacing along y [m]
ROUND_R = 0.027  # round hole radius (collision: octagon apothem) [m]
SQUARE_HALF = 0.017  # square hole half side [m] (< the round peg's radius: it does not fit)
TRIANGLE_IN_R = 0.015  # triangular hole's inradius [m] (< the round peg's radius)
ROUND_SEGMENTS = 48  # around the full circle

HOLES = (("round", -PITCH), ("square", 0.0), ("triangle", PITCH))
LID_X, LID_Y = HALF_X + OVERHANG, HALF_Y + OVERHANG  # the lid's half extents [m]
LID_Z = HEIGHT - LID  # the lid's underside [m]


SIZES = HoleSizes(ROUND_R, SQUARE_HALF, TRIANGLE_IN_R, ROUND_SEGMENTS)
_r, _box = r6, collider_box


def half_polygon(side: int) -> list:
    """The half lid on the side `side` (-1: x <= 0, +1: x >= 0) as a polygon (x, y) [m]."""
    return sorter_polygon(side, HOLES, LID_X, LID_Y, SIZES)


def _cells() -> list:
    """Each hole's stretch of lid along y: from the lid's end or the midpoint to the previous hole, to the next."""
    ys = [yc for _, yc in HOLES]
    bounds = [-LID_Y, *((a + b) / 2 for a, b in zip(ys[:-1], ys[1:])), LID_Y]
    return list(zip(bounds[:-1], bounds[1:]))


def lid_collision() -> list:
    return plate_colliders(HOLES, _cells(), LID_X, LID / 2, LID_Z + LID / 2, SIZES)


def walls() -> list:
    """The four walls and the floor as (full size, centre) pairs [m]: the long walls span the full width."""
    hz = LID_Z / 2
    out = [([WALL, 2 * HALF_Y, LID_Z], [s * (HALF_X - WALL / 2), 0.0, hz]) for s in (-1, 1)]
    out += [([2 * (HALF_X - WALL), WALL, LID_Z], [0.0, s * (HALF_Y - WALL / 2), hz]) for s in (-1, 1)]
    out.append(([2 * (HALF_X - WALL), 2 * (HALF_Y - WALL), FLOOR], [0.0, 0.0, FLOOR / 2]))
    return out


def collision() -> list:
    return [*lid_collision(), *(_box([s / 2 for s in size], pos) for size, pos in walls())]


WOOD = {"rgba": [0.88, 0.74, 0.52, 1], "specular": 0.3, "shininess": 0.4, "texture": "wood", "seed": 43,
        "params": {"color": [0.88, 0.74, 0.52], "dark": [0.66, 0.5, 0.3], "planks": 1, "rings": 4.0,
                   "joints": False}}  # pale beech, like most wooden toys
WALLS = {**copy.deepcopy(WOOD), "seed": 44, "params": {**WOOD["params"], "planks": 4, "seam": 0.8}}  # boarded
# walls, their own material: a painted box keeps natural wooden walls
POSTS = {"rgba": [0.55, 0.38, 0.22, 1], "specular": 0.3, "shininess": 0.4, "texture": "wood", "seed": 45,
         "params": {"color": [0.55, 0.38, 0.22], "dark": [0.38, 0.24, 0.12], "planks": 1, "rings": 3.0,
                    "joints": False}}  # darker corner posts, as a boarded box has
POST = 0.014  # corner posts' side [m]; they stand out of the walls by 2 mm (inside the lid's overhang)
INSIDE = {"rgba": [0.16, 0.12, 0.09, 1], "specular": 0.05, "shininess": 0.05}


def definition() -> dict:
    lid = [{"mesh": {"extrude": {"polygon_xy": half_polygon(s), "height": LID}}, "pos": [0.0, 0.0, LID_Z],
            "material": copy.deepcopy(WOOD)} for s in (-1, 1)]
    body = [{"mesh": {"rounded_box": {"size": [_r(s) for s in size], "radius": 0.0015, "segments": 1}},
             "pos": [_r(p) for p in pos], "material": copy.deepcopy(WALLS) if k < 4 else INSIDE}
            for k, (size, pos) in enumerate(walls())]
    posts = [{"mesh": {"rounded_box": {"size": [POST, POST, _r(LID_Z)], "radius": 0.002, "segments": 1}},
              "pos": [_r(sx * (HALF_X + 0.002 - POST / 2)), _r(sy * (HALF_Y + 0.002 - POST / 2)), _r(LID_Z / 2)],
              "material": copy.deepcopy(POSTS)} for sx in (-1, 1) for sy in (-1, 1)]
    return {
        "category": "box",
        "nouns": ["shape sorter box", "box", "shape sorter", "sorter box", "toy box"],
        "adjectives": ["wooden"],
        "base": "fixed",
        "mass": 0.8,
        "friction": [0.8, 0.005, 0.0001],
        "visual": [*lid, *body, *posts],
        "collision": collision(),
        "grasp": None,
        "container": {"floor": [0.0, _r(HOLES[0][1]), FLOOR], "half": [_r(HALF_X - WALL), _r(ROUND_R)]},
    }


HEADER = ("# shape_sorter_box: a closed wooden shape-sorter box, its lid with a round, a square and a triangular\n"
          f"# hole (round at y = {-PITCH} m, square at 0, triangle at +{PITCH}); written by generate.py beside it:\n"
          "# edit that, not this\n")


def text() -> str:
    return object_text(HEADER, definition())


if __name__ == "__main__":
    write_beside(__file__, text())
