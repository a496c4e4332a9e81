"""The hole row of a shape sorter (round, square, triangle), shared by the library's generators that make
one (assets/objects/peg_board, assets/objects/shape_sorter_box): the plate's outline split along x = 0
through the holes' centres, so each half is a simple polygon with notches, and collider boxes tiling the
plate around the holes (`plate_colliders`).

Plate frame: the holes in a row along y, centred on x = 0; the triangle's apex towards +y. Coordinates
are rounded to the micrometre (`r6`) so the written yaml is stable.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

from sim2d3d.library.generated import r6


class HoleSizes(NamedTuple):
    """The holes [m]: the round one's radius, the square one's half side, the triangle's inradius; and the
    round hole's segments around the full circle."""

    round_r: float
    square_half: float
    triangle_in_r: float
    round_segments: int


def notch(shape: str, yc: float, sizes: HoleSizes) -> list:
    """Hole `shape`'s boundary on the x <= 0 side, from its low-y point on x = 0 to its high-y point."""
    if shape == "round":
        n, r = sizes.round_segments // 2, sizes.round_r
        return [(-r * math.sin(math.pi * k / n), yc - r * math.cos(math.pi * k / n)) for k in range(n + 1)]
    if shape == "square":
        a = sizes.square_half
        return [(0.0, yc - a), (-a, yc - a), (-a, yc + a), (0.0, yc + a)]
    if shape != "triangle":
        raise ValueError(f"hole shape {shape!r} not one of round, square, triangle")
    r = sizes.triangle_in_r
    return [(0.0, yc - r), (-math.sqrt(3) * r, yc - r), (0.0, yc + 2 * r)]


def half_polygon(side: int, holes: Sequence[tuple[str, float]], half_x: float, half_y: float,
                 sizes: HoleSizes) -> list:
    """The half plate (half extents `half_x`, `half_y`) on the side `side` (-1: x <= 0, +1: x >= 0) with the
    notches of `holes` ((shape, y centre), ...), as a polygon [[x, y], ...] [m]."""
    pts = [(0.0, -half_y)]
    for shape, yc in holes:
        pts += notch(shape, yc, sizes)
    pts += [(0.0, half_y), (-half_x, half_y), (-half_x, -half_y)]
    return [[r6(-x if side > 0 else x), r6(y)] for x, y in pts]


def collider_box(size, pos, yaw_deg: float = 0.0) -> dict:
    """A box collider entry of object.yaml: half sizes and position [m], yaw about z [deg] when not 0."""
    out = {"type": "box", "size": [r6(s) for s in size], "pos": [r6(p) for p in pos]}
    if yaw_deg:
        out["euler"] = [0, 0, r6(yaw_deg)]
    return out


def _cell_frame(cell, half_x: float, h: float, z: float, ax: float, y_lo: float, y_hi: float) -> list:
    """Four boxes filling a plate's cell (y from cell[0] to cell[1], |x| < half_x, half thickness h, centre
    height z) around an opening |x| < ax, y_lo < y < y_hi."""
    c_lo, c_hi = cell
    yc, c = (c_lo + c_hi) / 2, (c_hi - c_lo) / 2
    out = [collider_box([(half_x - ax) / 2, c, h], [s * (ax + half_x) / 2, yc, z]) for s in (-1, 1)]
    out.append(collider_box([ax, (y_lo - c_lo) / 2, h], [0.0, (c_lo + y_lo) / 2, z]))
    out.append(collider_box([ax, (c_hi - y_hi) / 2, h], [0.0, (c_hi + y_hi) / 2, z]))
    return out


def plate_colliders(holes: Sequence[tuple[str, float]], cells, half_x: float, h: float, z: float,
                    sizes: HoleSizes) -> list:
    """Box colliders tiling a plate (|x| < half_x, half thickness h, centre height z [m]) around each of
    `holes` ((shape, y centre), ...) in its cell ((y lo, y hi), ...): MuJoCo collides convex pieces, so
    the round hole is an octagon of apothem `sizes.round_r` (a square opening, its corners filled on the
    diagonals), the square one `sizes.square_half`, the triangle's bounding box has a box on each slanted
    side filling the corner beside it."""
    out = []
    for (shape, yc), cell in zip(holes, cells):
        if shape == "round":
            a = sizes.round_r
            out += _cell_frame(cell, half_x, h, z, a, yc - a, yc + a)
            w = 0.5 * a  # corner fillers on the diagonals: the square opening becomes an octagon
            for k in range(4):
                ang = math.pi / 4 + k * math.pi / 2
                at = [(a + w / 2) * math.cos(ang), yc + (a + w / 2) * math.sin(ang), z]
                out.append(collider_box([w / 2, 0.45 * a, h], at, math.degrees(ang)))
        elif shape == "square":
            out += _cell_frame(cell, half_x, h, z, sizes.square_half, yc - sizes.square_half, yc + sizes.square_half)
        else:
            r = sizes.triangle_in_r
            ax = math.sqrt(3) * r
            out += _cell_frame(cell, half_x, h, z, ax, yc - r, yc + 2 * r)
            side = 2 * ax  # equilateral: a box on each slanted side fills the bounding box's corner beside it
            w = ax * 3 * r / side  # the corner's distance from the side
            for s in (-1, 1):
                mid = (s * ax / 2, yc + r / 2)
                normal = (s * math.sqrt(3) / 2, 0.5)  # away from the triangle
                ang = math.degrees(math.atan2(3 * r, -s * ax))
                out.append(collider_box([side / 2, w / 2, h], [mid[0] + normal[0] * w / 2, mid[1] + normal[1] * w / 2, z],
                                        ang))
    return out


SHAPES = ("round", "square", "triangle")
"""The holes' shapes, in the order both generators lay them along +y (`HOLES` there)."""


class Hole(NamedTuple):
    """A hole read back from a half polygon: its shape, its centre's y on x = 0 and its inradius [m] (the
    round one's radius, the square one's half side, the triangle's inradius; its apex towards +y)."""

    shape: str
    y: float
    in_r: float


def read_holes(polygon_xy, shapes: Sequence[str] = SHAPES, tol: float = 1e-7) -> tuple[Hole, ...]:
    """The holes of a half polygon `half_polygon` wrote (either side), each notch's ends on x = 0 read in
    order along y (the first and last points on x = 0 are the plate's own ends): the inverse of
    `notch` for the shapes in that order. ValueError when the notches are not as many as `shapes`."""
    ys = [float(y) for x, y in polygon_xy if abs(float(x)) <= tol][1:-1]
    if len(ys) != 2 * len(shapes):
        raise ValueError(f"read_holes: {len(ys) // 2} notches on x = 0 for the shapes {tuple(shapes)}")
    out = []
    for shape, lo, hi in zip(shapes, ys[0::2], ys[1::2]):
        if shape == "triangle":  # from yc - r up to the apex at yc + 2r
            r = (hi - lo) / 3
            out.append(Hole(shape, lo + r, r))
        elif shape in ("round", "square"):
            out.append(Hole(shape, (lo + hi) / 2, (hi - lo) / 2))
        else:
            raise ValueError(f"hole shape {shape!r} not one of {SHAPES}")
    return tuple(out)
