"""FlagEvalMM's ShareRobot evaluation (its ``trajectory`` and ``affordance`` tasks), rule for rule.

Trajectory (units [0, 1]): the answer's points are read by, in order, a Python-literal read of
the whole text, the first ``[[..], ..]`` anywhere in the text (``<think>`` included), the first
``[x, y]`` of each line; a point with x > 1 or y > 1 is divided by (W, H) (in the line fallback
each coordinate on its own); no points -> the single point (0, 0), averaged in. DFD (discrete
Fréchet), symmetric Hausdorff, RMSE over the first min(len) points; plain means over the rows.

Affordance (units as given, no conversion): a Python-literal read of the raw answer text, corners
taken as they come (not sorted), IoU on continuous areas; rows whose answer does not read are
skipped; accuracy at IoU >= 0.5 / 0.75 / 0.9. A row where the peer's code would stop (an
uncaught exception: a zero union, ...) is reported as crashed and left out.

Sources and every edge rule: docs/protocols.md. Answer text is never executed: where the peer
calls ``eval`` we evaluate literal arithmetic only, within bounds (`arith.evaluate`); an answer
past them (longer than `LIMITS.chars`, or whose arithmetic would grow past a bound) is a failed
answer, noted: no points for a trajectory, skipped for an affordance.
"""

from __future__ import annotations

import ast
import json
import re

import numpy as np

from ...metrics.trajectory import dfd, hausdorff, rmse
from ..files import BOX_KEYS, TRACE_KEYS, first, image_size, xywh_to_xyxy
from .arith import LIMITS, OverLimit, evaluate
from .base import AFFORDANCE, CRASHED, EXCLUDED, FAILED, OK, SKIPPED, TRAJECTORY, Protocol, answer_for, counts, result
from .scan import first_list

THRESHOLDS = (0.5, 0.75, 0.9)
DASHES = str.maketrans({"\u2013": "-", "\u2212": "-"})  # en dash and minus sign, before the regex reads
_NUMBER = r"[-+]?(?:\d+(?:\.\d+)?|\.\d+)"  # the peer's [-+]?\d*\.?\d+, without its quadratic backtracking
LINE_POINT = re.compile(rf"\[({_NUMBER})\s*,\s*({_NUMBER})\]")
PEER_CAUGHT = (ValueError, KeyError, SyntaxError, TypeError)
"""What the peer's affordance loop catches (and skips the row for); anything else stops it."""
RECURSION_POINTS = 950
"""len(P) + len(Q) from which the peer's recursive DFD nears Python's default recursion limit."""
MAX_PAIRS = 250_000
"""len(P) * len(Q) above which a row is skipped, not scored (the DFD is O(len(P) len(Q))): such
rows have len(P) + len(Q) >= 2 sqrt(MAX_PAIRS) = 1000 points, so the peer's DFD fails on them
with a RecursionError and the peer skips them too."""


def _over_limit(text) -> None:
    """OverLimit when `text` is text longer than the evaluator reads."""
    if isinstance(text, str) and len(text) > LIMITS.chars:
        raise OverLimit(f"text of more than {LIMITS.chars} characters")


def _scaled(items, width: float, height: float) -> list:
    """The per-point rule: a point with x > 1 or y > 1 is divided by (W, H), both coordinates."""
    out = []
    for item in items:
        x, y = item[0], item[1]
        out.append((x / width, y / height) if (x > 1 or y > 1) else (x, y))
    return out


def _line_points(text: str, width: float, height: float) -> list:
    """The first ``[x, y]`` of each line ('#' comments cut), each coordinate > 1 divided on its own."""
    points = []
    for line in text.split("\n"):
        found = LINE_POINT.search(line.partition("#")[0])
        if found:
            x, y = float(found[1]), float(found[2])
            points.append((x / width if x > 1 else x, y / height if y > 1 else y))
    return points


def extract_points(text, width: float, height: float) -> list:
    """The peer's point reading of `text` (raises, as the peer does, when `text` is not text;
    `OverLimit` when it is past the evaluator's bounds, where the peer's ``eval`` might not end)."""
    _over_limit(text)
    try:
        return _scaled(ast.literal_eval(text), width, height)
    except Exception:
        pass
    text = text.translate(DASHES)
    found = first_list(text)
    if found:
        try:
            return _scaled(evaluate(found), width, height)
        except OverLimit:
            raise
        except Exception:
            pass
    return _line_points(text, width, height)


def _as_text(value):
    """Ground truth as the peer sees it: text (our files hold lists: their JSON text)."""
    return value if isinstance(value, str) else json.dumps(value)


def peer_iou(pred, gt) -> float:
    """IoU of two ``[x1, y1, x2, y2]`` (text is read as a Python literal), corners as given."""
    _over_limit(pred)
    _over_limit(gt)
    a = ast.literal_eval(pred) if isinstance(pred, str) else pred
    b = ast.literal_eval(gt) if isinstance(gt, str) else gt
    if len(a) != 4 or len(b) != 4:
        raise ValueError("boxes must be [x1, y1, x2, y2]")
    ax1, ay1, ax2, ay2 = a
    bx1, by1, bx2, by2 = b
    left, top, right, bottom = max(ax1, bx1), max(ay1, by1), min(ax2, bx2), min(ay2, by2)
    if right < left or bottom < top:
        return 0.0
    inter = (right - left) * (bottom - top)
    union = (ax2 - ax1) * (ay2 - ay1) + (bx2 - bx1) * (by2 - by1) - inter
    return inter / union


class FlagEvalShareRobot(Protocol):
    """FlagEvalMM ``tasks/trajectory`` and ``tasks/affordance`` on ShareRobot."""

    name = "flageval_sharerobot"
    title = "FlagEvalMM ShareRobot (trajectory: units [0,1]; affordance: IoU, units as given)"
    metric_keys = {TRAJECTORY: ("dfd", "hd", "rmse"), AFFORDANCE: ("iou",) + tuple(f"iou@{t:g}" for t in THRESHOLDS)}

    def score_row(self, where, record, kind):
        return (self._trajectory if kind == TRAJECTORY else self._affordance)(where, record)

    def _trajectory(self, where, record):
        try:
            size = image_size(record)
        except ValueError as exc:
            return result(where, record, TRAJECTORY, CRASHED, note=f"the image size does not read ({exc}): the peer "
                                                                   "would stop")
        if size is None:
            return result(where, record, TRAJECTORY, CRASHED, note="no width/height: the peer stops (KeyError)")
        over = ""
        try:
            try:
                pred = extract_points(answer_for(record, TRAJECTORY), *size)
            except OverLimit as exc:
                pred, over = [], f"answer past the evaluator's bounds ({exc}): "
            gt = np.array(extract_points(_as_text(first(record, TRACE_KEYS)), *size), dtype=float)
            p = np.array(pred or [(0, 0)], dtype=float)
            if gt.ndim != 2 or len(gt) == 0:
                raise ValueError("no ground-truth points")
            if len(p) * len(gt) > MAX_PAIRS:
                raise RecursionError(f"{len(p)} x {len(gt)} points: past the recursion limit of the peer's DFD")
            values = {"dfd": dfd(p, gt), "hd": hausdorff(p, gt), "rmse": rmse(p, gt, "truncate")}
        except OverLimit as exc:  # the answer's own OverLimit is caught above: this is the ground truth's
            return result(where, record, TRAJECTORY, SKIPPED, note=f"ground truth past the evaluator's bounds ({exc})")
        except Exception as exc:
            return result(where, record, TRAJECTORY, SKIPPED, note=f"the peer skips it: {type(exc).__name__}: {exc}")
        note = over + "no points: scored as the point (0, 0)" if not pred else ""
        if len(p) + len(gt) >= RECURSION_POINTS:
            note = (note + "; " if note else "") + "long traces: the peer's recursive DFD may hit the recursion limit"
        return result(where, record, TRAJECTORY, OK if pred else FAILED, values, note)

    def _affordance(self, where, record):
        try:
            gt = xywh_to_xyxy(first(record, BOX_KEYS))
        except ValueError as exc:
            return result(where, record, AFFORDANCE, EXCLUDED, note=f"ground truth is not a box: {exc}")
        try:
            iou = peer_iou(answer_for(record, AFFORDANCE), gt)
        except OverLimit as exc:
            return result(where, record, AFFORDANCE, SKIPPED, note=f"past the evaluator's bounds ({exc}): skipped "
                                                                   "as an answer that does not read")
        except PEER_CAUGHT as exc:
            return result(where, record, AFFORDANCE, SKIPPED, note=f"the peer skips it: {type(exc).__name__}: {exc}")
        except Exception as exc:
            note = f"the peer would stop here: {type(exc).__name__}: {exc}"
            return result(where, record, AFFORDANCE, CRASHED, note=note)
        values = {"iou": iou, **{f"iou@{t:g}": iou >= t for t in THRESHOLDS}}
        return result(where, record, AFFORDANCE, OK, values)

    def summarize(self, kind, results):
        c = counts(results)
        scored = [r for r in results if r.status in (OK, FAILED)]
        out = {}
        for key in self.metric_keys[kind]:
            vals = [float(r.values[key]) for r in scored]
            if kind == TRAJECTORY:  # numpy's mean, as the peer's
                out[key] = float(np.mean(vals)) if vals else 0.0
            else:  # the peer's running sum, divided once
                out[key] = sum(vals) / len(vals) if vals else 0.0
        out.update(n=len(scored), n_failed=c["n_unparsed"] + c["n_skipped"] + c["n_crashed"], **c)
        return out

    def notes(self, results):
        out = []
        for kind in (TRAJECTORY, AFFORDANCE):
            mine = [r for r in results if r.kind == kind]
            if mine and not any(r.status in (OK, FAILED) for r in mine):
                out.append(f"{kind}: no row scored; the peer prints 0.0 for every metric")
        crashed = [r for r in results if r.status == CRASHED]
        if crashed:
            out.append(f"{len(crashed)} rows where the peer's code would stop (left out, first #{crashed[0].where}: "
                       f"{crashed[0].note})")
        return out
