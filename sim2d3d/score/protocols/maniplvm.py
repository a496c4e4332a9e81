"""ManipLVM-R1's own evaluation scripts (``src/eval/test_tra_r1.py``, ``test_aff_baseline.py``), rule for rule.

Trajectory (raw units, pixels for ShareRobot): only the first ``<answer>...</answer>`` block is
read; every ``[x, y]`` of plain numbers in it (tuples are not read); 3-10 points, otherwise the
answer failed and the row is excluded; a ground truth that is not (N >= 3, 2) is excluded too.
DFD on the raw points, symmetric Hausdorff, RMSE after resampling both to 20 points by arc length
(linear interpolation); each metric is averaged over the rows where it is finite, so an RMSE that
is undefined (a trace whose first two points are equal) is left out of the RMSE mean only.

Affordance (raw units): inside ``<answer>...</answer>`` (tags required) a ``{ ... [int, int, int,
int] ... }`` (braces required, non-negative integers); otherwise the box [0, 0, 0, 0], counted.
Its IoU scores 0 when the overlap is <= 1 unit on either axis, else the plain continuous IoU;
accuracy is IoU > 0.5 (strict); both are averaged over every row.

Sources and every edge rule: docs/protocols.md.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ...metrics.trajectory import dfd, hausdorff
from ..files import BOX_KEYS, TRACE_KEYS, first, xywh_to_xyxy
from .base import AFFORDANCE, CRASHED, EXCLUDED, FAILED, OK, TRAJECTORY, Protocol, answer_for, counts, result
from .scan import answer_block

_NUMBER = r"-?(?:\d+(?:\.\d+)?|\.\d+)(?:e[-+]?\d+)?"  # the peer's -?\d*\.?\d+(e..)?, in linear time
POINT = re.compile(rf"\[\s*({_NUMBER})\s*,\s*({_NUMBER})\s*\]")
QUAD = re.compile(r"\[(\d+),\s*(\d+),\s*(\d+),\s*(\d+)\]")
MIN_POINTS, MAX_POINTS = 3, 10
RESAMPLE_N = 20
ZERO_LENGTH = 1e-6
"""A trace at most this long resamples to copies of its first point."""
FAILURE_BOX = (0, 0, 0, 0)
METRICS = ("dfd", "hd", "rmse")


def extract_trace(text: str):
    """The (N, 2) points of the first answer block, None unless there are 3-10 of them."""
    block = answer_block(text)
    if block is None:
        return None
    pairs = POINT.findall(block)
    if not MIN_POINTS <= len(pairs) <= MAX_POINTS:
        return None
    return np.array([[float(x), float(y)] for x, y in pairs])


def extract_box(text: str):
    """The box of the first answer block: after its first '{', the last ``[a, b, c, d]`` of
    integers that a '}' still follows; None when there is none (or no block)."""
    block = answer_block(text)
    if block is None:
        return None
    content = block.strip()
    opening, closing = content.find("{"), content.rfind("}")
    quads = [q for q in QUAD.finditer(content) if q.start() > opening >= 0 and q.end() <= closing]
    return [int(v) for v in quads[-1].groups()] if quads else None


def resample_by_arc_length(points: np.ndarray, n: int = RESAMPLE_N) -> np.ndarray:
    """`n` points at equal arc-length steps, each on the segment a left-sided search of the
    arc-length table picks (the first segment for the start): a zero-length first segment gives
    NaN there (0 / 0), as the peer's linear interpolation does."""
    lengths = np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1))
    arc = np.concatenate(([0.0], np.cumsum(lengths)))
    if arc[-1] <= ZERO_LENGTH:
        return np.tile(points[0], (n, 1))
    s = np.linspace(0.0, arc[-1], n)
    hi = np.clip(np.searchsorted(arc, s), 1, len(arc) - 1)
    lo = hi - 1
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = (points[hi] - points[lo]) / (arc[hi] - arc[lo])[:, None]
        return slope * (s - arc[lo])[:, None] + points[lo]


def resampled_rmse(pred: np.ndarray, gt: np.ndarray) -> float:
    """RMSE of the two traces resampled to `RESAMPLE_N` points (NaN when undefined)."""
    with np.errstate(invalid="ignore"):
        d2 = ((resample_by_arc_length(pred) - resample_by_arc_length(gt)) ** 2).sum(axis=1)
        return float(np.sqrt(d2.mean()))


def box_iou(a, b) -> float:
    """The peer's IoU of xyxy boxes: an overlap of at most 1 unit on either axis counts as none."""
    left, top = max(a[0], b[0]), max(a[1], b[1])
    right, bottom = min(a[2] - 1, b[2] - 1), min(a[3] - 1, b[3] - 1)
    inter = (right - left + 1) * (bottom - top + 1) if (left < right and top < bottom) else 0
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return float(inter) / union


def _ground_truth_trace(value):
    """The ground truth as an (N, 2) float array, None when it is not one."""
    try:
        gt = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        return None
    return gt if gt.ndim == 2 and gt.shape[1] == 2 else None


def _finite(value: float):
    return value if math.isfinite(value) else None


class ManipLVMR1(Protocol):
    """ManipLVM-R1's ``test_tra_r1.py`` (trajectory) and ``test_aff_baseline.py`` (affordance)."""

    name = "maniplvm_r1"
    title = "ManipLVM-R1 eval scripts (raw units; trajectory failures excluded, affordance failures IoU 0)"
    metric_keys = {TRAJECTORY: METRICS, AFFORDANCE: ("iou", "iou@0.5")}

    def score_row(self, where, record, kind):
        text = answer_for(record, kind)
        if not isinstance(text, str):
            return result(where, record, kind, CRASHED, note="not text: the peer's regex stops (TypeError)")
        return (self._trajectory if kind == TRAJECTORY else self._affordance)(where, record, text)

    def _trajectory(self, where, record, text):
        pred = extract_trace(text)
        if pred is None:
            return result(where, record, TRAJECTORY, FAILED, note="no answer block with 3-10 [x, y] points: excluded")
        gt = _ground_truth_trace(first(record, TRACE_KEYS))
        if gt is None or len(gt) < MIN_POINTS:
            return result(where, record, TRAJECTORY, EXCLUDED, note="ground truth is not 3 or more [x, y] points")
        values = {"dfd": _finite(dfd(pred, gt)), "hd": _finite(hausdorff(pred, gt)),
                  "rmse": _finite(resampled_rmse(pred, gt))}
        note = "" if values["rmse"] is not None else "RMSE undefined (first segment of length 0): not in its mean"
        return result(where, record, TRAJECTORY, OK, values, note)

    def _affordance(self, where, record, text):
        box = extract_box(text)
        try:
            gt = xywh_to_xyxy(first(record, BOX_KEYS))
        except ValueError as exc:
            return result(where, record, AFFORDANCE, EXCLUDED, note=f"ground truth is not a box: {exc}")
        try:
            iou = box_iou(box if box is not None else FAILURE_BOX, gt)
        except Exception as exc:
            note = f"the peer would stop here: {type(exc).__name__}: {exc}"
            return result(where, record, AFFORDANCE, CRASHED, note=note)
        failed = (FAILED, "no {[int, int, int, int]} in an answer block: the box [0, 0, 0, 0]")
        status, note = (OK, "") if box is not None else failed
        return result(where, record, AFFORDANCE, status, {"iou": iou, "iou@0.5": iou > 0.5}, note)

    def summarize(self, kind, results):
        c = counts(results)
        out = {}
        if kind == TRAJECTORY:
            for key in METRICS:
                vals = [r.values[key] for r in results if r.status == OK and r.values[key] is not None]
                out[key] = sum(vals) / len(vals) if vals else None
                out[f"n_{key}"] = len(vals)
            n = c["n_ok"]
        else:
            counted = [r for r in results if r.status in (OK, FAILED)]
            for key in self.metric_keys[AFFORDANCE]:
                out[key] = sum(float(r.values[key]) for r in counted) / len(counted) if counted else None
            n = len(counted)
        out.update(n=n, n_failed=c["n_unparsed"] + c["n_crashed"], **c)
        return out

    def notes(self, results):
        out = []
        undefined = [r for r in results if r.kind == TRAJECTORY and r.status == OK and r.values["rmse"] is None]
        if undefined:
            out.append(f"trajectory: {len(undefined)} rows with an undefined RMSE, left out of the RMSE mean only")
        crashed = [r for r in results if r.status == CRASHED]
        if crashed:
            out.append(f"{len(crashed)} rows where the peer's script would stop (left out, first #{crashed[0].where}: "
                       f"{crashed[0].note})")
        return out
