"""Spatial relations between a carried item and a reference, as documented bands (docs/tasks.md).

Pure geometry on the table plane (world x, y [m]), so the tests can check each relation against an
independent computation:

- `in` / `on`: the item's footprint centre inside the reference's `Region` (a container's inside, a
  plate's well, a flat support's top), seen from above;
- `next_to`: the edge gap from the reference's footprint disc (`reach_radius`) to the item's footprint
  rectangle within `gap_band_m`, as place_next_to;
- `left_of` / `right_of` / `in_front_of` / `behind`: as a person reads the scene camera's picture (left
  = image left of the reference, in front = nearer the viewer): the direction from the reference's axis
  to the item's footprint centre within `side_angle_deg` of that view axis on the table, and the centre
  distance beyond the reference's disc (`reach_radius`) within `side_band_m`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sim2d3d.camera.views import camera_view

RELATIONS = ("in", "on", "next_to", "left_of", "right_of", "in_front_of", "behind")
"""Every relation of the pick_place family."""
SIDE_RELATIONS = ("left_of", "right_of", "in_front_of", "behind")
"""The relations read in the camera's view."""
WORDS = {"in": "in", "on": "on", "next_to": "next to", "left_of": "to the left of", "right_of": "to the right of",
         "in_front_of": "in front of", "behind": "behind"}
"""How a person writes each relation in an instruction."""


@dataclass(frozen=True)
class Bands:
    """The relation thresholds: edge-gap band of `next_to` [m]; the side relations' angle [deg] about
    the view axis and centre-distance band beyond the reference's disc [m]."""

    gap_band_m: tuple[float, float] = (0.01, 0.10)
    side_angle_deg: float = 35.0
    side_band_m: tuple[float, float] = (0.02, 0.20)

    def __post_init__(self):
        for name in ("gap_band_m", "side_band_m"):
            lo, hi = getattr(self, name)
            if not 0 <= lo < hi:
                raise ValueError(f"{name} must be (lo, hi) with 0 <= lo < hi [m], got {getattr(self, name)}")
        if not 0 < self.side_angle_deg < 90:
            raise ValueError(f"side_angle_deg must be in (0, 90), got {self.side_angle_deg}")


class Region(NamedTuple):
    """Where `in` / `on` counts, in the reference's own frame (its bottom at z = 0): a disc (`radius`
    > 0) or a rectangle (`half` (x, y)) about `centre` (x, y) [m]; `floor_m`: the height the item rests
    on; `top_m`: the rim (or top) height [m]."""

    centre: np.ndarray
    half: np.ndarray
    radius: float
    floor_m: float
    top_m: float


def rot(yaw: float) -> np.ndarray:
    """The 2D rotation by `yaw` [rad]."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def view_axis(camera: str, relation: str) -> np.ndarray:
    """The unit table-plane direction (x, y) that `relation` (a side relation) points along in the named
    camera's picture: image right is the camera's x axis on the table, "in front" points at the camera."""
    if relation not in SIDE_RELATIONS:
        raise ValueError(f"view_axis: relation {relation!r} not one of {SIDE_RELATIONS}")
    view = camera_view(camera)
    right = np.asarray(view.xyaxes()[:3], float)[:2]
    towards = np.subtract(view.pos, view.lookat)[:2]
    axis = {"right_of": right, "left_of": -right, "in_front_of": towards, "behind": -towards}[relation]
    return axis / np.linalg.norm(axis)


def rect_distance(p_xy, centre_xy, yaw: float, half) -> float:
    """Distance [m] from a point to an oriented rectangle (0 inside)."""
    local = rot(yaw).T @ (np.asarray(p_xy, float) - np.asarray(centre_xy, float))
    return float(np.linalg.norm(np.maximum(np.abs(local) - np.asarray(half), 0.0)))


def in_region(p_xy, region: Region, ref_xy, ref_yaw: float) -> bool:
    """The point (x, y) [m] inside the region of a reference standing at `ref_xy`, turned by `ref_yaw`."""
    local = rot(ref_yaw).T @ (np.asarray(p_xy, float) - np.asarray(ref_xy, float)) - region.centre
    if region.radius > 0:
        return bool(np.hypot(*local) <= region.radius)
    return bool(np.all(np.abs(local) <= region.half))


def edge_gap(item_xy, item_yaw: float, item_half, ref_xy, ref_radius: float) -> float:
    """The gap [m] from the reference's footprint disc to the item's footprint rectangle (centre
    `item_xy`, turned by `item_yaw`, half extents `item_half`); < 0 when they overlap."""
    return rect_distance(ref_xy, item_xy, item_yaw, item_half) - ref_radius


class Side(NamedTuple):
    """Where the item is about the view axis: angle from it [deg], centre distance beyond the disc [m]."""

    angle_deg: float
    beyond_m: float


def side_of(item_xy, ref_xy, ref_radius: float, axis) -> Side:
    """The item's footprint centre seen from the reference's axis, against the unit `axis`."""
    v = np.asarray(item_xy, float) - np.asarray(ref_xy, float)
    d = float(np.hypot(*v))
    cos = float(np.dot(v, axis)) / d if d > 0 else -1.0
    return Side(float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))), d - ref_radius)


def side_holds(side: Side, bands: Bands) -> bool:
    """A side relation's band: within `side_angle_deg` of the axis, `side_band_m` beyond the disc."""
    lo, hi = bands.side_band_m
    return bool(side.angle_deg <= bands.side_angle_deg and lo <= side.beyond_m <= hi)


def foot_at(foot_centre, xy, yaw: float) -> np.ndarray:
    """The world centre (x, y) [m] of a footprint whose centre is `foot_centre` in the body's frame,
    with the body at `xy`, turned by `yaw` [rad] (a mug's handle puts it off the body origin)."""
    return np.asarray(xy, float) + rot(yaw) @ np.asarray(foot_centre, float)


def holds(s, foot_xy, yaw: float, ref_xy, ref_yaw: float, bands: Bands) -> bool:
    """Whether relation `s.relation` holds for an item footprint centred at `foot_xy`, turned by `yaw`,
    about the reference at `ref_xy`, `ref_yaw`: `in` / `on` inside `s.region`, `next_to` an edge gap in
    the band, a side within its angle and band. `s`: a family's state (relation, region, foot_half,
    reference_radius, axis)."""
    if s.relation in ("in", "on"):
        return in_region(foot_xy, s.region, ref_xy, ref_yaw)
    if s.relation == "next_to":
        lo, hi = bands.gap_band_m
        return lo <= edge_gap(foot_xy, yaw, s.foot_half, ref_xy, s.reference_radius) <= hi
    return side_holds(side_of(foot_xy, ref_xy, s.reference_radius, s.axis), bands)
