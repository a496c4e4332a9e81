"""The object inside a lifted box, from its depth points alone: where it stands, how tall, how wide.

Every skill needs the same few facts about the object its box points at (the support it stands on,
its top height, the centre and footprint of its top face); `estimate_object_in_box` is the one
place that computes them. Skills differ only in the explicit keyword parameters: how far above the
support a point must be to count as the object, which percentile is the top, and what counts as
the top face (a fraction of the height for blocks, a thin band under the top for a button cap).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sim2d3d.lift.depth import LiftResult


REFINED_TOP_FRACTION = 0.9  # refined grasps and pushes: the top face is the snapped region above 90 % of its
# height (the literal 75 % takes in the upper side wall facing the camera, and with it the centre towards the camera)


class ObjectInBox(NamedTuple):
    """What the depth inside the box says about the object (world frame, [m]).

    When nothing is found (`found` False, flag ``no_object_in_box``) the geometry fields are NaN /
    empty; `support_z` is still the support the estimate used.
    """

    found: bool
    centre_xy: np.ndarray  # (2,) mean of `footprint_xy`
    top_z: float  # the object points' `top_percentile` height
    height: float  # top_z - support_z
    support_z: float  # the lift's support around the box, else the fallback (NaN without one)
    footprint_xy: np.ndarray  # (K, 2) top-face points, or all object points when the top face is thin
    from_top_face: bool  # whether `footprint_xy` is the top face
    covariance_xy: np.ndarray  # (2, 2) of footprint_xy [m^2] (zeros below 3 points)
    axes_var: np.ndarray  # (2,) covariance eigenvalues, ascending [m^2]
    axes_xy: np.ndarray  # (2, 2) unit principal axes as columns (minor, major)
    n_points: int  # depth points counted as the object
    flags: tuple[str, ...]  # "support_unknown" (the lift saw no support), "no_object_in_box"


def _not_found(support_z: float, n_points: int, flags: list[str]) -> ObjectInBox:
    nan2, nan22 = np.full(2, np.nan), np.full((2, 2), np.nan)
    return ObjectInBox(False, nan2, np.nan, np.nan, support_z, np.zeros((0, 2)), False, nan22, nan2, nan22,
                       n_points, (*flags, "no_object_in_box"))


def estimate_object_in_box(
    lift: LiftResult,
    *,
    fallback_support_z: float = np.nan,
    min_height_m: float | None = 0.005,
    top_percentile: float = 95,
    top_fraction: float = 0.75,
    top_band_m: float | None = None,
    min_points: int = 5,
    min_top_points: int = 5,
    min_top_height_m: float | None = None,
    top_cluster_m: float | None = None,
    object_cluster_m: float | None = None,
) -> ObjectInBox:
    """Support, top height, top-face centre and footprint of the object seen inside the box.

    - support: `lift.support_z`, else `fallback_support_z` (flag ``support_unknown``);
    - object points: box points higher than ``support + min_height_m`` (all box points when None,
      for objects whose surroundings are not the support, e.g. a handle on a cabinet front);
      fewer than `min_points` of them is no object;
    - top_z: their `top_percentile` height (a high percentile, robust to a few stray points);
      with `min_top_height_m` set, a top lower than ``support + min_top_height_m`` is no object;
    - top face: object points above ``support + top_fraction * height``, or, with `top_band_m`
      set, within `top_band_m` of top_z (a thin cap over a panel, where a fraction of the height
      above the table would take in the panel);
    - with `object_cluster_m` set, the object is the largest patch of those points linking in xy at
      that spacing: a taller thing standing in front of it, whose top reaches into the box's edge
      (a soda can before an apple), is a patch of its own and leaves (its top, the box's highest
      points, took the grasp 16 cm off);
    - with `top_cluster_m` set, the top face is its largest patch whose points link in xy at that
      spacing (`largest_patch`): stray points of whatever stands behind the object, in the box's
      corners at its top's height, leave it (from a low view a few such points 10-20 cm away moved a
      grasp centre 4-6 cm);
    - footprint: the top face when it has at least `min_top_points` points, else all object
      points; its mean is the centre, its covariance the footprint's spread and orientation.
    """
    flags: list[str] = []
    support = float(lift.support_z)
    if not np.isfinite(support):
        flags.append("support_unknown")
        support = float(fallback_support_z)
    pts = lift.box_points_world
    obj = pts if min_height_m is None else pts[pts[:, 2] > support + min_height_m]
    if object_cluster_m is not None and len(obj) >= min_points:
        obj = obj[largest_patch(obj[:, :2], object_cluster_m)]
    if len(obj) < min_points:
        return _not_found(support, len(obj), flags)
    top_z = float(np.percentile(obj[:, 2], top_percentile))
    if min_top_height_m is not None and top_z < support + min_top_height_m:
        return _not_found(support, len(obj), flags)
    height = top_z - support
    if top_band_m is None:
        top = obj[obj[:, 2] > support + top_fraction * height]
    else:
        top = obj[obj[:, 2] > top_z - top_band_m]
    if top_cluster_m is not None and len(top) >= min_top_points:
        top = top[largest_patch(top[:, :2], top_cluster_m)]
    from_top = len(top) >= min_top_points
    xy = top[:, :2] if from_top else obj[:, :2]
    centre = xy.mean(axis=0)
    cov = np.cov((xy - centre).T) if len(xy) > 2 else np.zeros((2, 2))
    evals, evecs = np.linalg.eigh(cov)
    return ObjectInBox(True, centre, top_z, height, support, xy, from_top, cov, evals, evecs, len(obj), tuple(flags))


def largest_patch(xy: np.ndarray, link_m: float) -> np.ndarray:
    """Mask of the largest set of points (N, 2) [m] joined by links shorter than `link_m` (single
    linkage; the first such set on a tie)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    xy = np.asarray(xy, np.float64).reshape(-1, 2)
    if len(xy) < 2:
        return np.ones(len(xy), bool)
    pairs = cKDTree(xy).query_pairs(float(link_m), output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(xy), len(xy)))
    _, label = connected_components(graph, directed=False)
    return label == np.bincount(label).argmax()
