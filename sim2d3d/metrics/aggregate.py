"""Per-answer scores and their aggregation into the paper's open-loop table.

Units: every distance is reported in canonical [0, 1000) units and in pixels of the original
image (``*_px``: the points are converted to pixels and the metric recomputed, so anisotropic
images are handled exactly, not by scaling a number).

Parse failures are aggregated two ways, always beside the failure rate:

- ``counted`` (default): a failed box scores IoU 0; a failed trace scores the penalty distance
  for DFD, HD, RMSE and endpoint: the image diagonal, ``1000 * sqrt(2)`` ~ 1414.2 units (or
  ``sqrt(W^2 + H^2)`` pixels): the largest distance any in-image prediction can reach, so a
  failure never scores better than the worst valid answer.
- ``excluded``: means over parsed answers only (what the seed's trajectory evaluation did).

An answer fails for a metric when its box / trace failure is not "none" (any category, value
failures such as ``out_of_range`` or ``too_many_points`` included).
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from ..parsing import failures as F
from ..parsing.coords import canonical_to_pixels
from .box import iou
from .trajectory import DEFAULT_RESAMPLE_N, dfd, endpoint_error, hausdorff, rmse

PENALTY_CANONICAL = 1000.0 * math.sqrt(2.0)
TRACE_KEYS = ("dfd", "hd", "rmse", "endpoint")
IOU_THRESHOLDS = (0.5, 0.75, 0.9)


def trace_metrics(
    pred,
    gt,
    image_size: Sequence[float] | None = None,
    *,
    rmse_mode: str = "arclength",
    n: int = DEFAULT_RESAMPLE_N,
) -> dict:
    """DFD, HD, RMSE, endpoint of canonical traces; ``*_px`` too when ``image_size`` (W, H) is given."""

    def compute(p, q, suffix):
        return {
            f"dfd{suffix}": dfd(p, q),
            f"hd{suffix}": hausdorff(p, q),
            f"rmse{suffix}": rmse(p, q, rmse_mode, n),
            f"endpoint{suffix}": endpoint_error(p, q),
        }

    pred = np.asarray(pred, dtype=float).reshape(-1, 2)
    gt = np.asarray(gt, dtype=float).reshape(-1, 2)
    out = compute(pred, gt, "")
    if image_size is not None:
        out.update(compute(canonical_to_pixels(pred, image_size), canonical_to_pixels(gt, image_size), "_px"))
    return out


@dataclass(frozen=True)
class AnswerScore:
    """One answer's open-loop scores against its ground truth (``None``: not applicable)."""

    iou: float | None = None  # None: no GT box, or the box failed
    box_failure: str | None = None  # None: no GT box
    trace: dict | None = None  # trace_metrics(...) or None
    trace_failure: str | None = None  # None: no GT trace
    image_size: tuple | None = None
    failures: tuple = field(default=())


def score_answer(parsed, gt_box=None, gt_trace=None, image_size=None, *, rmse_mode="arclength", n=DEFAULT_RESAMPLE_N):
    """Score a ``ParsedAnswer`` against canonical ``gt_box`` (4,) and/or ``gt_trace`` (M, 2)."""
    size = None if image_size is None else (float(image_size[0]), float(image_size[1]))
    box_iou = box_failure = trace = trace_failure = None
    if gt_box is not None:
        box_failure = parsed.box_failure
        if box_failure == F.NONE and parsed.box is None:
            box_failure = F.NO_NUMBERS
        if box_failure == F.NONE:
            box_iou = iou(parsed.box, gt_box)
    if gt_trace is not None:
        trace_failure = parsed.trace_failure
        if trace_failure == F.NONE and parsed.trace is None:
            trace_failure = F.NO_NUMBERS
        if trace_failure == F.NONE:
            trace = trace_metrics(parsed.trace, gt_trace, size, rmse_mode=rmse_mode, n=n)
    return AnswerScore(box_iou, box_failure, trace, trace_failure, size, tuple(parsed.failures))


def _mean(values) -> float | None:
    values = list(values)
    return float(np.mean(values)) if values else None


def _box_table(scores: list) -> dict:
    rows = [s for s in scores if s.box_failure is not None]
    ok = [s.iou for s in rows if s.box_failure == F.NONE]
    counted = ok + [0.0] * (len(rows) - len(ok))
    out = {"n": len(rows), "failures": len(rows) - len(ok)}
    out["failure_rate"] = (out["failures"] / len(rows)) if rows else None
    for name, vals in (("counted", counted), ("excluded", ok)):
        t = {"iou": _mean(vals)}
        for th in IOU_THRESHOLDS:  # accuracy as in ManipLVM-R1: IoU strictly above the threshold
            t[f"iou@{th:g}"] = _mean(v > th for v in vals)
        out[name] = t
    return out


def _trace_table(scores: list, penalty: float) -> dict:
    rows = [s for s in scores if s.trace_failure is not None]
    ok = [s for s in rows if s.trace_failure == F.NONE]
    out = {"n": len(rows), "failures": len(rows) - len(ok), "penalty": penalty}
    out["failure_rate"] = (out["failures"] / len(rows)) if rows else None
    for name, subset in (("counted", rows), ("excluded", ok)):
        t = {}
        for suffix in ("", "_px"):
            for k in TRACE_KEYS:
                vals = []
                for s in subset:
                    if s.trace is not None:
                        vals.append(s.trace.get(k + suffix))
                    elif suffix == "":
                        vals.append(penalty)
                    elif s.image_size is not None:  # the same penalty in pixels (scaled by the diagonals)
                        vals.append(penalty / math.sqrt(2.0) / 1000.0 * math.hypot(*s.image_size))
                    else:
                        vals.append(None)
                t[k + suffix] = None if (not vals or any(v is None for v in vals)) else _mean(vals)
            parts = [t[k + suffix] for k in ("dfd", "hd", "rmse")]
            t["avg" + suffix] = None if any(v is None for v in parts) else float(np.mean(parts))
        out[name] = t
    return out


def aggregate(scores: Iterable[AnswerScore], *, penalty: float = PENALTY_CANONICAL) -> dict:
    """Table dict: ``box`` and ``trace`` sections, each with ``counted`` / ``excluded`` means."""
    scores = list(scores)
    cats = Counter()
    for s in scores:
        for f in (s.box_failure, s.trace_failure):
            if f not in (None, F.NONE):
                cats[f] += 1
    return {
        "n": len(scores),
        "box": _box_table(scores),
        "trace": _trace_table(scores, penalty),
        "failure_categories": dict(sorted(cats.items())),
    }
