"""Refined lifting (`execution.assist=refined`): snap the answer's box to the object the depth shows.

A deployed stack does not grasp a predicted box literally: it segments the object nearest the box
centre from the current depth image and grasps that. This module does the same with what a robot
observes and nothing else (the depth image of the current view, the intrinsics, the camera pose and
the answer): pixels higher than the support around the box by `min_height_m` form the candidate
mask, depth discontinuities (a jump of `edge_jump_m` between neighbouring pixels) cut it into
surfaces (`measure="height"`; a handle is cut out of its front by its protrusion alone: posts and
bar are one object), and the connected region nearest the box centre within `search_px` of it is
the object. A region much larger than the box (over `max_area_ratio` times its area, the square of
its longer side: a panel the button stands on, a cabinet) is itself taken as the support: the
search is repeated inside its bounding box (a cap standing out of the panel by more than the edge jump
is cut from the panel's region, not part of it), above its median height, and a region found there wins (again while
it is that large: a panel seen with its sides first gives its top, then the cap on it). The refined
box is that region's bounding box; the box points are that region's points only, so a neighbour
inside the rectangle does not enter the object estimate. With `measure="protrusion"` the plane of
the front around the region is measured too (`LiftResult.front_plane_world`, lift.plane). The trace
is untouched (placement endpoints stay the model's). When no region qualifies the literal lift is
returned, flagged ``refine_no_object``.
"""

from __future__ import annotations

from typing import NamedTuple

import cv2
import numpy as np

from sim2d3d.camera import unproject
from sim2d3d.lift.depth import CameraView, LiftResult, lift_answer
from sim2d3d.lift.plane import front_plane
from sim2d3d.parsing.coords import pixels_to_canonical


MEASURES = ("height", "protrusion")
MAX_SUPPORT_LEVELS = 3  # a panel seen with its sides, its top, a cap on it: searched on top of this many times


class Region(NamedTuple):
    """The object region found in depth: its bounding box (4,) xyxy [px] and pixel mask (H, W)."""

    box_px: np.ndarray
    mask: np.ndarray


def height_map(view: CameraView) -> np.ndarray:
    """World z [m] of every pixel's depth point (H, W); NaN where the depth is not finite."""
    W, H = view.size
    gx, gy = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    pts = unproject(np.stack([gx.ravel(), gy.ravel()], 1), view.depth.ravel(), view.K, view.T_world_cam)
    return pts[:, 2].reshape(H, W)


def depth_edges(depth: np.ndarray, jump_m: float) -> np.ndarray:
    """Pixels (H, W) whose depth differs from a 4-neighbour's by more than `jump_m` (or is not finite)."""
    d = np.where(np.isfinite(depth), depth, np.inf)
    edge = ~np.isfinite(d)
    for axis in (0, 1):
        with np.errstate(invalid="ignore"):
            jump = np.abs(np.diff(d, axis=axis))
        big = ~(jump <= jump_m)  # inf - inf is NaN: an edge
        lo = [slice(None)] * 2
        hi = [slice(None)] * 2
        lo[axis], hi[axis] = slice(0, -1), slice(1, None)
        edge[tuple(lo)] |= big
        edge[tuple(hi)] |= big
    return edge


def protrusion_map(view: CameraView, box_px: np.ndarray, ring_px: float) -> np.ndarray | None:
    """How far each pixel's surface point stands out of the plane of the band `ring_px` wide around
    the box, towards the camera [m] (H, W) (the plane by RANSAC, lift.plane: the band's pixels beyond
    a front's edge do not tilt it), NaN where the depth is not finite; None when the band has no plane."""
    plane = front_plane(view, box_px, ring_px)
    if plane is None:
        return None
    W, H = view.size
    gx, gy = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    ok = np.isfinite(view.depth)
    out = np.full((H, W), np.nan)
    out[ok] = unproject(np.stack([gx[ok], gy[ok]], 1), view.depth[ok], view.K, view.T_world_cam) @ plane[:3] - plane[3]
    return out


def nearest_region(mask: np.ndarray, centre_px: np.ndarray, search_px: float, min_pixels: int) -> Region | None:
    """The connected region of `mask` (>= `min_pixels` pixels) nearest `centre_px` (x, y), if within
    `search_px` of it."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=4)
    ys, xs = np.nonzero(labels)
    if xs.size == 0:
        return None
    dist = np.hypot(xs + 0.5 - centre_px[0], ys + 0.5 - centre_px[1])
    best = np.full(n, np.inf)
    np.minimum.at(best, labels[ys, xs], dist)
    best[stats[:, cv2.CC_STAT_AREA] < min_pixels] = np.inf
    best[0] = np.inf
    k = int(np.argmin(best))
    if not best[k] <= search_px:
        return None
    x, y, w, h = stats[k, :4]
    return Region(np.array([x, y, x + w, y + h], float), labels == k)


def bbox_mask(region: Region) -> np.ndarray:
    """The pixels (H, W) of `region`'s bounding box."""
    out = np.zeros_like(region.mask)
    x0, y0, x1, y1 = region.box_px.astype(int)
    out[y0:y1, x0:x1] = True
    return out


def object_region(z: np.ndarray, support: float, *, free: np.ndarray, centre: np.ndarray, box_area: float,
                  min_height_m: float, search_px: float, min_pixels: int, max_area_ratio: float
                  ) -> tuple[Region | None, float]:
    """The region of `free` pixels with `z` over `support` + `min_height_m` nearest `centre`, searched on
    top of while it is over `max_area_ratio` x `box_area` (see module), and its support."""
    region = nearest_region((z > support + min_height_m) & free, centre, search_px, min_pixels)
    for _ in range(MAX_SUPPORT_LEVELS):  # a support in its own right (a panel, its top): look on top of it
        if region is None or not region.mask.sum() > max_area_ratio * box_area:
            break
        inner_support = float(np.nanmedian(z[region.mask]))
        # within its bounding box, not its mask: a cap standing >= edge_jump_m out of a panel is cut from it
        inner = nearest_region(bbox_mask(region) & free & (z > inner_support + min_height_m), centre, search_px,
                               min_pixels)
        if inner is None:
            break
        region, support = inner, inner_support
    return region, support


def refined_lift(
    view: CameraView,
    box_c: np.ndarray | None,
    trace_c: np.ndarray | None,
    *,
    min_height_m: float = 0.006,
    edge_jump_m: float = 0.01,
    search_px: float = 25.0,
    min_pixels: int = 12,
    max_area_ratio: float = 4.0,
    measure: str = "height",
    ring_px: float = 12.0,
) -> LiftResult:
    """The lift of the answer with its box snapped to the object region nearest its centre (see module).

    measure: "height" (world z above the support around the box: objects on a table) or
    "protrusion" (out of the plane of the surface around the box, towards the camera: a handle on a
    front; `support_z` stays the literal one).
    """
    if measure not in MEASURES:
        raise ValueError(f"measure {measure!r} not one of {MEASURES}")
    literal = lift_answer(view, box_c, trace_c, ring_px=ring_px)
    if literal.box_px is None or not np.isfinite(literal.support_z):
        return literal._replace(flags=(*literal.flags, "refine_no_object"))
    x0, y0, x1, y1 = literal.box_px
    # the box's size is its longer side squared: a box squashed by noise still says how large the object is
    centre, box_area = np.array([(x0 + x1) / 2, (y0 + y1) / 2]), max(x1 - x0, y1 - y0, 1.0) ** 2
    z, support = height_map(view), literal.support_z
    if measure == "protrusion":
        z, support = protrusion_map(view, literal.box_px, ring_px), 0.0
        if z is None:
            return literal._replace(flags=(*literal.flags, "refine_no_object"))
    # a handle and its posts are one object standing out of the front: there the protrusion alone cuts it out
    free = ~depth_edges(view.depth, edge_jump_m) if measure == "height" else np.isfinite(view.depth)
    search = dict(free=free, centre=centre, box_area=box_area, min_height_m=min_height_m, search_px=search_px,
                  min_pixels=min_pixels, max_area_ratio=max_area_ratio)
    region, support = object_region(z, support, **search)
    if region is None:
        return literal._replace(flags=(*literal.flags, "refine_no_object"))
    W, H = view.size
    box = pixels_to_canonical(region.box_px.reshape(2, 2), (W, H)).ravel()
    snapped = lift_answer(view, box, trace_c)
    ys, xs = np.nonzero(region.mask)
    pts = unproject(np.stack([xs + 0.5, ys + 0.5], 1), view.depth[ys, xs], view.K, view.T_world_cam)
    if measure == "height":
        return snapped._replace(box_points_world=pts, support_z=support, flags=(*snapped.flags, "refined_box"))
    return snapped._replace(box_points_world=pts, support_z=literal.support_z, flags=(*snapped.flags, "refined_box"),
                            front_plane_world=front_plane(view, region.box_px, ring_px))
