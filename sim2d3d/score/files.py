"""Reading prediction / annotation files (JSON arrays or JSONL) and joining them on ``id``.

ShareRobot publishes its annotations as JSON arrays of rows ``{"id", "image_path", "meta_data":
{"original_dataset", "original_width", "original_height"}, "instruction", "trajectory": [[x, y],
...]}`` (or ``"points"``), affordance rows carrying ``"affordance": {"x", "y", "width", "height"}``
(top-left + size, pixels). Both layouts are read the same way: a file whose first non-blank
character is ``[`` is one JSON array, anything else is JSONL (one object per line, split at
``\n`` only). Files are UTF-8 (a BOM is allowed). A file that cannot be read as either (not
UTF-8, an array that is not valid JSON or nested too deeply, one JSON object spread over several
lines) raises `FileError`, one line naming the file (and the line where it applies); a JSONL line
that does not read (bad JSON, nested too deeply, not an object) and an array item that is not an
object are skipped and listed.

Predictions may live in their own file (``PREDICTIONS --gt ANNOTATIONS``): each prediction row is
joined to the annotation row with the same ``id`` (``question_id`` as FlagEvalMM names it); a
prediction or an annotation without a partner is reported (count and first ids), never dropped
silently. The merged row keeps the annotation's fields and the prediction's answer fields. Ids
given twice are reported (count and first ids) on either side, and the first row of each id is
the one used: a later prediction with the same id is listed as skipped, not scored again.
"""

from __future__ import annotations

import json
import math
from typing import NamedTuple

ANSWER_KEYS = ("answer", "response", "prediction", "output")
TWO_CALL_KEYS = ("box_answer", "trace_answer")
BOX_KEYS = ("gt_box", "affordance", "box")
TRACE_KEYS = ("gt_trace", "points", "gt_points", "trajectory")
ID_KEYS = ("id", "question_id")
FIRST_IDS = 5
"""How many unpaired ids a report names."""


class Row(NamedTuple):
    """One object of a file: its place (line number in JSONL, 1-based item in an array) and fields."""

    where: int
    record: dict


class ReadResult(NamedTuple):
    """The rows of a file, the entries that could not be read as ``(where, reason)``, and what a
    place counts ("line" for JSONL, "item" for a JSON array)."""

    rows: list
    skipped: list
    unit: str


class IdTally(NamedTuple):
    """Rows of one kind (without a partner, or repeating an id): their count and the first ids
    (or places)."""

    count: int
    first: list


class JoinResult(NamedTuple):
    """Merged rows (prediction order), what did not pair up, and the ids given twice."""

    rows: list
    predictions: IdTally
    annotations: IdTally
    duplicate_annotations: IdTally
    duplicate_predictions: IdTally


class FileError(ValueError):
    """A file that cannot be read as a JSON array or JSONL (the message names the file)."""


def _parse(text: str):
    """``json.loads`` with nesting too deep for it raised as ValueError, as other bad JSON is."""
    try:
        return json.loads(text)
    except RecursionError:
        raise ValueError("JSON nested too deeply to read") from None


def _entries(text: str):
    """Yields ``(where, parsed object or exception)`` of JSONL text (blank lines skipped)."""
    for i, line in enumerate(text.split("\n"), 1):
        if line.strip():
            try:
                yield i, _parse(line)
            except ValueError as exc:
                yield i, exc


def _text(path: str) -> str:
    with open(path, "rb") as fh:
        data = fh.read()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise FileError(f"{path}: not UTF-8 text (line {line}: byte 0x{data[exc.start]:02x})") from None


def _array(path: str, text: str) -> list:
    try:
        return _parse(text)
    except json.JSONDecodeError as exc:
        raise FileError(f"{path}: not a valid JSON array (line {exc.lineno} column {exc.colno}: {exc.msg})") from None
    except ValueError as exc:
        raise FileError(f"{path}: not a valid JSON array ({exc})") from None


def _jsonl(path: str, text: str) -> list:
    entries = list(_entries(text))
    if entries and isinstance(entries[0][1], Exception) and text.lstrip().startswith("{"):
        try:
            whole = _parse(text)
        except ValueError:
            whole = None
        if isinstance(whole, dict):
            raise FileError(f"{path}: one JSON object over several lines; give a JSON array of rows or JSONL "
                            "(one object per line)")
    return entries


def read_rows(path: str) -> ReadResult:
    """Every JSON object of `path` as a `Row`; JSONL lines that do not read and items that are not
    objects go to ``skipped``; `FileError` when the file is neither a JSON array nor JSONL."""
    text = _text(path)
    if text.lstrip().startswith("["):
        unit, entries = "item", list(enumerate(_array(path, text), 1))
    else:
        unit, entries = "line", _jsonl(path, text)
    rows, skipped = [], []
    for where, obj in entries:
        if isinstance(obj, Exception):
            skipped.append((where, f"{type(obj).__name__}: {obj}"))
        elif not isinstance(obj, dict):
            skipped.append((where, "ValueError: not a JSON object"))
        else:
            rows.append(Row(where, obj))
    return ReadResult(rows, skipped, unit)


def row_id(record: dict) -> str | None:
    """The row's id as text (ids may be numbers in one file and strings in the other)."""
    for key in ID_KEYS:
        if record.get(key) is not None:
            return str(record[key])
    return None


def _tally(names: list) -> IdTally:
    return IdTally(len(names), names[:FIRST_IDS])


def first_of_each_id(rows: list) -> tuple[list, list]:
    """The rows whose id was not seen before (every row without an id), and the later rows of an
    id as ``(row, the first row of its id)``, both in file order."""
    seen, kept, repeats = {}, [], []
    for row in rows:
        key = row_id(row.record)
        if key is not None and key in seen:
            repeats.append((row, seen[key]))
            continue
        if key is not None:
            seen[key] = row
        kept.append(row)
    return kept, repeats


def _ids(repeats: list) -> IdTally:
    return _tally([row_id(row.record) for row, _ in repeats])


def _merge(prediction: dict, annotation: dict) -> dict:
    answers = {k: prediction[k] for k in ANSWER_KEYS + TWO_CALL_KEYS + ("convention",) if k in prediction}
    return {**prediction, **annotation, **answers}


def join(predictions: list, annotations: list) -> JoinResult:
    """Pairs prediction rows with annotation rows on `row_id` (the first row of an id wins, on
    either side)."""
    annotations, repeated_annotations = first_of_each_id(annotations)
    predictions, repeated_predictions = first_of_each_id(predictions)
    by_id = {row_id(r.record): r for r in annotations if row_id(r.record) is not None}
    merged, lonely, used = [], [], set()
    for row in predictions:
        key = row_id(row.record)
        if key is None or key not in by_id:
            lonely.append(key if key is not None else f"(#{row.where}: no id)")
            continue
        used.add(key)
        merged.append(Row(row.where, _merge(row.record, by_id[key].record)))
    orphans = [row_id(r.record) or f"(#{r.where}: no id)" for r in annotations if row_id(r.record) not in used]
    return JoinResult(merged, _tally(lonely), _tally(orphans), _ids(repeated_annotations), _ids(repeated_predictions))


def first(record: dict, keys):
    """The value of the first of `keys` present (not None) in `record`."""
    for k in keys:
        if record.get(k) is not None:
            return record[k]
    return None


def _side(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < math.inf:
        raise ValueError(f"image {name} must be a positive finite number, got {value!r:.40}")
    return float(value)


def image_size(record: dict):
    """``(W, H)`` from ``image_size``, ``width/height``, ``image_width/image_height`` or ShareRobot's
    ``meta_data.original_width/original_height``; None when the row has none; ValueError when it
    is not two positive finite numbers."""
    if record.get("image_size") is not None:
        value = record["image_size"]
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise ValueError(f"image_size must be [W, H], got {value!r:.40}")
        return _side(value[0], "width"), _side(value[1], "height")
    meta = record.get("meta_data") if isinstance(record.get("meta_data"), dict) else {}
    for src, kw, kh in ((record, "width", "height"), (record, "image_width", "image_height"),
                        (meta, "original_width", "original_height")):
        if src.get(kw) is not None and src.get(kh) is not None:
            return _side(src[kw], "width"), _side(src[kh], "height")
    return None


def xywh_to_xyxy(value):
    """ShareRobot's ``{x, y, width, height}`` -> ``[x1, y1, x2, y2]`` (numbers kept as given:
    integer pixels stay integers; ValueError when one is not a number); anything else is
    returned unchanged."""
    if isinstance(value, dict) and all(k in value for k in ("x", "y", "width", "height")):
        x, y, w, h = (value[k] for k in ("x", "y", "width", "height"))
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (x, y, w, h)):
            raise ValueError(f"affordance x, y, width, height must be numbers, got {value!r:.80}")
        return [x, y, x + w, y + h]
    return value


class Loaded(NamedTuple):
    """What `load` gives: rows to score, the predictions' unusable places ``(where, reason)``
    (unpaired and repeated ids included), what a place counts, report lines (join, annotation
    file, repeated ids), the join, and the predictions that repeat an id."""

    rows: list
    skipped: list
    unit: str
    notes: list
    join: JoinResult | None
    duplicates: IdTally


def load(path: str, gt_path: str | None = None) -> Loaded:
    """The rows of `path` (the first row of each id), joined on ``id`` with the annotations of
    `gt_path` when given."""
    preds = read_rows(path)
    rows, repeats = first_of_each_id(preds.rows)
    skipped = list(preds.skipped) + [(row.where, f"duplicate id {row_id(row.record)!r} (its first row, {preds.unit} "
                                                 f"{kept.where}, is the one scored)") for row, kept in repeats]
    duplicates = _ids(repeats)
    notes = [duplicate_line("prediction", duplicates, "scored")] if duplicates.count else []
    if gt_path is None:
        return Loaded(rows, sorted(skipped), preds.unit, notes, None, duplicates)
    gts = read_rows(gt_path)
    joined = join(rows, gts.rows)
    paired = {r.where for r in joined.rows}
    for row in rows:
        if row.where not in paired:
            key = row_id(row.record)
            why = "no id field" if key is None else f"no annotation with id {key!r}"
            skipped.append((row.where, f"unpaired: {why}"))
    notes += [f"annotations {gts.unit} {where}: skipped ({why})" for where, why in gts.skipped]
    notes += unpaired_lines(joined)
    return Loaded(joined.rows, sorted(skipped), preds.unit, notes, joined, duplicates)


def duplicate_line(side: str, tally: IdTally, used: str) -> str:
    """The report line of the rows of `side` that repeat an id."""
    return (f"duplicate {side} ids: {tally.count} rows repeat an earlier id, the first row of each id is {used} "
            f"(first: {', '.join(tally.first)})")


def unpaired_lines(joined: JoinResult) -> list[str]:
    """Human-readable lines about annotation rows that repeat an id and rows that did not pair up
    (empty when all did)."""
    out = []
    for side, other, u in (("predictions", "annotation", joined.predictions),
                           ("annotations", "prediction", joined.annotations)):
        if u.count:
            out.append(f"unpaired: {u.count} {side} without a matching {other} (first: {', '.join(u.first)})")
    if joined.duplicate_annotations.count:
        out.append(duplicate_line("annotation", joined.duplicate_annotations, "used"))
    return out
