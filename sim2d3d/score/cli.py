"""``python -m sim2d3d.score PREDICTIONS [gt=ANNOTATIONS] [protocol=P] [json=OUT] [key=value ...]``.

Scores a predictions file (JSONL or a JSON array; ShareRobot's annotation layout is read as
published) offline. ``protocol=default`` (the default) prints our paper-style table
(`sim2d3d.score.default`); ``flageval_sharerobot`` and ``maniplvm_r1`` reproduce those peers'
published evaluations (`sim2d3d.score.protocols`, rules in docs/protocols.md). ``json=OUT``
writes the numbers, with ``"headline"``: ``dfd``, ``hd``, ``rmse`` (trajectory rows), ``iou``,
``iou@0.5`` (affordance rows), ``n``, ``n_failed`` and ``protocol``. Options: `args` (``--key
value`` works too). Exit status: 0 scored, 2 bad arguments, an unreadable file or nothing to
score (one line on stderr).
"""

from __future__ import annotations

import json
import sys

from ..metrics import format_table
from ..results.jsonsafe import json_safe
from . import default
from .args import DEFAULT_ONLY, ArgError, parse, usage
from .files import FileError, load
from .protocols import DEFAULT, STATUSES, get_protocol


def _write_json(path: str, payload: dict) -> int:
    try:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(json_safe(payload), fh, indent=2)
    except OSError as exc:
        print(f"error: cannot write json={path}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


def _join_summary(loaded) -> dict | None:
    if loaded.join is None:
        return None
    j = loaded.join
    return {"paired": len(j.rows), "unpaired_predictions": j.predictions._asdict(),
            "unpaired_annotations": j.annotations._asdict(),
            "duplicate_annotation_ids": j.duplicate_annotations._asdict()}


def _run_default(args, loaded, skipped) -> int:
    opts = {k: getattr(args, k) for k in DEFAULT_ONLY if getattr(args, k) is not None}
    agg, unscored = default.score_rows(loaded.rows, **opts)
    skipped = sorted(skipped + unscored)
    for where, reason in skipped:
        print(f"skipped {loaded.unit} {where}: {reason}", file=sys.stderr)
    if agg["n"] == 0:
        print("error: no scorable record", file=sys.stderr)
        return 2
    n_resample = opts.get("rmse_n", 20)
    arc = opts.get("rmse_mode", "arclength") == "arclength"
    desc = f"arc-length resampled to {n_resample} points" if arc else "first min(len) points"
    print(f"{args.file}  (preset {args.preset or 'default'}, skipped {len(skipped)} {loaded.unit}s)")
    print(format_table(agg, rmse_desc=desc))
    if args.json:
        return _write_json(args.json, {"headline": default.headline(agg), "table": agg, "skipped": skipped,
                                       "join": _join_summary(loaded),
                                       "duplicate_prediction_ids": loaded.duplicates._asdict()})
    return 0


def _fmt(v) -> str:
    return "n/a" if v is None else f"{float(v):.4f}"


def _print_protocol(args, protocol, out) -> None:
    print(f"{args.file}  (protocol {protocol.name}: {protocol.title})")
    for kind, keys in protocol.metric_keys.items():
        part = out.headline.get(kind)
        if part is None:
            continue
        tally = ", ".join(f"{s} {part['n_' + s]}" for s in STATUSES if part["n_" + s])
        per_metric = ", ".join(f"{k} over {part['n_' + k]}" for k in keys if part.get("n_" + k, part["n"]) != part["n"])
        print(f"{kind:<11} n {part['n']} of {part['n_rows']} rows ({tally}){'; ' + per_metric if per_metric else ''}")
        print(" " * 12 + "  ".join(f"{k} {_fmt(part[k])}" for k in keys))
    for line in out.notes:
        print(f"note: {line}")


def _run_protocol(args, loaded, skipped) -> int:
    protocol = get_protocol(args.protocol)
    for where, reason in skipped:
        print(f"skipped {loaded.unit} {where}: {reason}", file=sys.stderr)
    out = protocol.evaluate(loaded.rows)
    if not out.rows:
        print("error: no row with a ground-truth trajectory or affordance", file=sys.stderr)
        return 2
    _print_protocol(args, protocol, out)
    if args.json:
        return _write_json(args.json, {"headline": out.headline, "notes": out.notes, "skipped": skipped,
                                       "join": _join_summary(loaded),
                                       "duplicate_prediction_ids": loaded.duplicates._asdict(),
                                       "rows": [r.to_dict() for r in out.rows]})
    return 0


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__.split("\n\n")[1].strip() + "\n\n" + usage())
        return 0
    try:
        args = parse(argv)
        loaded = load(args.file, args.gt)
    except (ArgError, FileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    for line in loaded.notes:
        print(line, file=sys.stderr)
    run = _run_default if args.protocol == DEFAULT else _run_protocol
    return run(args, loaded, list(loaded.skipped))
