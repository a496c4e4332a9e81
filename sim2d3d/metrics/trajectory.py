"""Trajectory distances on (N, 2) point sequences (any consistent units).

- ``dfd``: discrete Fréchet distance (Eiter & Mannila 1994 dynamic programme), raw points.
- ``hausdorff``: symmetric Hausdorff distance (max of both directed distances), raw points.
- ``rmse``: ``"arclength"`` (default, ManipLVM-R1's evaluation): both curves resampled by arc
  length to ``n`` = 20 points, then sqrt(mean squared point distance); ``"truncate"``
  (FlagEvalMM): the first min(len) points of each, no resampling.
- ``endpoint_error``: distance between the last points.
"""

from __future__ import annotations

import numpy as np

RMSE_MODES = ("arclength", "truncate")
DEFAULT_RESAMPLE_N = 20


def _pts(p) -> np.ndarray:
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] != 2 or len(a) == 0:
        raise ValueError(f"expected a non-empty (N, 2) point array, got shape {a.shape}")
    return a


def _cdist(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return np.sqrt(((p[:, None, :] - q[None, :, :]) ** 2).sum(-1))


def dfd(p, q) -> float:
    """Discrete Fréchet distance between point sequences ``p`` (N, 2) and ``q`` (M, 2)."""
    p, q = _pts(p), _pts(q)
    if len(q) > len(p):  # symmetric: keep the Python inner loop over the shorter sequence
        p, q = q, p
    d = _cdist(p, q)
    n, m = d.shape
    ca = np.empty_like(d)
    ca[0] = np.maximum.accumulate(d[0])
    for i in range(1, n):
        row, prev = ca[i], ca[i - 1]
        row[0] = max(prev[0], d[i, 0])
        # ca[i, j] = max(d[i, j], min(ca[i-1, j], ca[i-1, j-1], ca[i, j-1]))
        best_up = np.minimum(prev[1:], prev[:-1])
        for j in range(1, m):
            row[j] = max(d[i, j], min(best_up[j - 1], row[j - 1]))
    return float(ca[-1, -1])


def directed_hausdorff(p, q) -> float:
    """max over points of ``p`` of the distance to the nearest point of ``q``."""
    return float(_cdist(_pts(p), _pts(q)).min(axis=1).max())


def hausdorff(p, q) -> float:
    """Symmetric Hausdorff distance: max of the two directed distances."""
    d = _cdist(_pts(p), _pts(q))
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def resample_arclength(p, n: int = DEFAULT_RESAMPLE_N) -> np.ndarray:
    """``n`` points equally spaced along the polyline ``p`` by arc length (ends kept).

    A single point, or a curve of zero length, gives ``n`` copies of its first point.
    """
    p = _pts(p)
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    seg = np.sqrt((np.diff(p, axis=0) ** 2).sum(-1))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if len(p) == 1 or s[-1] <= 0.0:
        return np.repeat(p[:1], n, axis=0)
    t = np.linspace(0.0, s[-1], n)
    keep = np.concatenate([[True], seg > 0])  # np.interp needs increasing abscissae
    return np.stack([np.interp(t, s[keep], p[keep, 0]), np.interp(t, s[keep], p[keep, 1])], axis=1)


def rmse(p, q, mode: str = "arclength", n: int = DEFAULT_RESAMPLE_N) -> float:
    """Root mean square point distance; ``mode`` "arclength" (resample both to ``n``) or "truncate"."""
    p, q = _pts(p), _pts(q)
    if mode == "arclength":
        p, q = resample_arclength(p, n), resample_arclength(q, n)
    elif mode == "truncate":
        k = min(len(p), len(q))
        p, q = p[:k], q[:k]
    else:
        raise ValueError(f"rmse mode must be one of {RMSE_MODES}, got {mode!r}")
    return float(np.sqrt(((p - q) ** 2).sum(-1).mean()))


def endpoint_error(p, q) -> float:
    """Euclidean distance between the last point of ``p`` and the last point of ``q``."""
    p, q = _pts(p), _pts(q)
    return float(np.sqrt(((p[-1] - q[-1]) ** 2).sum()))
