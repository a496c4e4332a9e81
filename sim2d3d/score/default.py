"""The ``default`` protocol: our own scoring of a predictions file (the paper-style table).

The metrics registered in ``sim2d3d.metrics.registry`` (IoU, IoU@t, DFD, HD, RMSE, Avg, endpoint)
in [0,1000) units and pixels, with parse failures counted (at the metric's penalty) and excluded,
and the failure rates.

Fields of a row (first name found wins):

- ``instruction``: the task text (informational).
- image size: ``image_size`` ``[W, H]``, or ``width``/``height``, or ``image_width``/``image_height``,
  or ShareRobot's ``meta_data.original_width``/``original_height``.
- ground-truth box: ``gt_box`` | ``affordance`` | ``box``: xyxy ``[x1, y1, x2, y2]`` or ShareRobot's
  ``{"x", "y", "width", "height"}`` (top-left + size).
- ground-truth trace: ``gt_trace`` | ``points`` | ``gt_points`` | ``trajectory``: ``[[x, y], ...]``.
- ``gt_convention``: convention of the ground truth (default ``--gt-convention``, ``pixels`` as in
  ShareRobot's raw data).
- the model's raw answer: ``answer`` | ``response`` | ``prediction`` | ``output`` (one text, holding
  whatever the ground truth asks for), or ``box_answer`` and ``trace_answer`` (two-call presets).
- ``convention``: convention of the answer (default ``--convention``, else the preset's).  With
  ``auto``, an answer whose numbers fit more than one convention is read in the preset's, and the
  output says how many were (``coords.decide_convention``).

A row with a ground-truth box is scored for the box, one with a trace for the trace.  Rows that
cannot be scored (bad JSON, no answer field, no ground truth, a pixel convention without an image
size) are skipped and listed.
"""

from __future__ import annotations

from ..metrics import aggregate, score_answer
from ..parsing import coords, combine, parse_answer
from ..parsing.coords import gt_to_canonical
from ..prompts import get_preset
from .files import ANSWER_KEYS, BOX_KEYS, TRACE_KEYS, first, image_size, load

NAME = "default"
UNSCORABLE = (ValueError, KeyError, TypeError, IndexError, ArithmeticError, RecursionError)
"""What reading a malformed row can raise: the row is skipped and listed with it."""


def score_record(rec: dict, *, preset, convention=None, gt_convention="pixels", min_points=None, max_points=None,
                 rmse_mode="arclength", rmse_n=20):
    """``AnswerScore`` of one record (raises one of `UNSCORABLE` when it cannot be scored)."""
    size = image_size(rec)
    gconv = rec.get("gt_convention") or gt_convention
    gt_box = gt_to_canonical(first(rec, BOX_KEYS), "box", gconv, size)
    gt_trace = gt_to_canonical(first(rec, TRACE_KEYS), "trace", gconv, size)
    if gt_box is None and gt_trace is None:
        raise ValueError("no ground-truth box or trace")
    opts = dict(
        convention=rec.get("convention") or convention or preset.convention,
        image_size=size,
        min_points=preset.min_points if min_points is None else min_points,
        max_points=preset.max_points if max_points is None else max_points,
        auto_fallback=preset.convention,  # what `auto` reads an ambiguous answer in (and says so)
        **preset.reading,  # the model's answer shape (y first, points only, XML)
    )
    if opts["convention"] in coords.NEEDS_IMAGE_SIZE and size is None:
        raise ValueError(f"convention {opts['convention']!r} needs the image size")
    sfx = preset.generation_suffix
    answer = first(rec, ANSWER_KEYS)
    if answer is not None:
        want = "both" if (gt_box is not None and gt_trace is not None) else ("box" if gt_box is not None else "trace")
        parsed = parse_answer(sfx + answer if isinstance(answer, str) else answer, want=want, **opts)
    elif "box_answer" in rec or "trace_answer" in rec:

        def one(key, want):
            text = rec.get(key)
            return parse_answer(sfx + text if isinstance(text, str) else text, want=want, **opts)

        parsed = combine(one("box_answer", "box"), one("trace_answer", "trace"))
    else:
        raise ValueError(f"no answer field (one of {', '.join(ANSWER_KEYS)}, or box_answer/trace_answer)")
    return score_answer(parsed, gt_box, gt_trace, size, rmse_mode=rmse_mode, n=rmse_n)


def score_rows(rows, **opts):
    """(aggregate table dict, list of ``(where, reason)`` for rows that could not be scored)."""
    preset = get_preset(opts.pop("preset", None) or "default")
    scores, skipped = [], []
    for row in rows:
        try:
            scores.append(score_record(row.record, preset=preset, **opts))
        except UNSCORABLE as exc:
            skipped.append((row.where, f"{type(exc).__name__}: {exc}"))
    return aggregate(scores), skipped


def score_file(path: str, gt: str | None = None, **opts):
    """(aggregate table dict, skipped ``(line number, reason)``) for a predictions file (JSONL or a
    JSON array), joined on ``id`` with the annotations file `gt` when given."""
    loaded = load(path, gt)
    agg, skipped = score_rows(loaded.rows, **opts)
    return agg, sorted(loaded.skipped + skipped)


def headline(agg: dict) -> dict:
    """The table's headline in [0,1000) units: failures counted at their penalty (IoU 0, the
    image diagonal for distances), `n` answers, `n_failed` failed box or trace parts."""
    out = {"protocol": NAME}
    parts = {"trace": ("dfd", "hd", "rmse"), "box": ("iou",) + tuple(k for k in agg["box"]["counted"] if "@" in k)}
    for section, keys in parts.items():
        if agg[section]["n"]:
            out.update({k: agg[section]["counted"].get(k) for k in keys})
    out["n"] = agg["n"]
    out["n_failed"] = agg["box"]["failures"] + agg["trace"]["failures"]
    return out
