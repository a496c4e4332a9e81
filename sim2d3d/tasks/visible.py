"""Which scene objects a segmentation image shows: each one's visible box and pixel count.

One pass over the image for all objects together (a lookup from geom id to a compact label, then
the rows and columns each label occupies), so an object list costs about as much as one box; objects
may share geoms (a cabinet and its drawer). The box is the one `groundtruth.box_from_segmentation`
gives for the object's geoms, in pixels and canonical [0,1000) like the ground truth.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from sim2d3d.parsing.coords import pixels_to_canonical


class VisibleObject(NamedTuple):
    """A scene object in view: name, category, role, box (4,) xyxy canonical [0,1000) and in pixels
    (continuous coordinates: [x0, y0, x1 + 1, y1 + 1] of the extreme pixels), its visible pixel count."""

    name: str
    category: str
    role: str
    box: np.ndarray
    box_px: np.ndarray
    pixels: int


def objects_in_view(seg: np.ndarray, objects: Sequence, image_size: tuple[int, int]) -> tuple[VisibleObject, ...]:
    """The `objects` (`scene_objects.SceneObject`) with at least one pixel in `seg` (H, W geom ids,
    -1 background), in their order; an object fully out of view (or hidden) is left out."""
    if not objects:
        return ()
    seg = np.asarray(seg)
    ids = np.array(sorted({int(g) for o in objects for g in o.geom_ids}), dtype=np.int64)
    top = max(int(seg.max(initial=-1)), int(ids[-1])) + 2
    lut = np.zeros(top, np.int64)
    lut[ids + 1] = np.arange(1, len(ids) + 1)
    label = lut[seg.astype(np.int64) + 1]  # (H, W): 0 for pixels of no listed geom
    (h, w), n = seg.shape, len(ids) + 1
    counts = np.bincount(label.ravel(), minlength=n)
    rows = np.bincount((label * h + np.arange(h)[:, None]).ravel(), minlength=n * h).reshape(n, h) > 0
    cols = np.bincount((label * w + np.arange(w)[None, :]).ravel(), minlength=n * w).reshape(n, w) > 0
    out = []
    for o in objects:
        k = np.searchsorted(ids, np.unique(np.asarray(o.geom_ids, np.int64))) + 1
        pixels = int(counts[k].sum())
        if pixels == 0:
            continue
        r, c = np.flatnonzero(rows[k].any(axis=0)), np.flatnonzero(cols[k].any(axis=0))
        box_px = np.array([c[0], r[0], c[-1] + 1, r[-1] + 1], dtype=float)
        box = pixels_to_canonical(box_px.reshape(2, 2), image_size).ravel()
        out.append(VisibleObject(o.name, o.category, o.role, box, box_px, pixels))
    return tuple(out)
