"""``python -m sim2d3d.score PREDICTIONS [--gt ANNOTATIONS] [--protocol P] [--json OUT]``.

Scores a predictions file (JSONL or a JSON array; ShareRobot's annotation layout is read as
published) offline. ``--protocol default`` (the default) prints our paper-style table
(`sim2d3d.score.default`); ``flageval_sharerobot`` and ``maniplvm_r1`` reproduce those peers'
published evaluations (`sim2d3d.score.protocols`, rules in docs/protocols.md). ``--json OUT``
writes the numbers, with ``"headline"``: ``dfd``, ``hd``, ``rmse`` (trajectory rows), ``iou``,
``iou@0.5`` (affordance rows), ``n``, ``n_failed`` and ``protocol``.
"""

from __future__ import annotations

import argparse
import json
import sys

from ..metrics import format_table
from ..parsing import coords
from ..prompts import PRESETS
from ..results.jsonsafe import json_safe
from . import default
from .files import load
from .protocols import CHOICES, DEFAULT, STATUSES, get_protocol

DEFAULT_ONLY = ("preset", "convention", "gt_convention", "rmse_mode", "rmse_n", "min_points", "max_points")
"""Options of our own scoring; a peer protocol fixes all of them itself."""


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m sim2d3d.score", description=__doc__.split("\n\n")[1])
    ap.add_argument("file", help="predictions: JSONL or a JSON array (fields: see sim2d3d/score/default.py)")
    ap.add_argument("--gt", help="annotations (JSONL or JSON array, e.g. ShareRobot's); rows join on id")
    ap.add_argument("--protocol", default=DEFAULT, choices=CHOICES, help="whose evaluation rules (default: ours)")
    ap.add_argument("--preset", choices=sorted(PRESETS), help="convention, point limits, suffix (default: default)")
    ap.add_argument("--convention", choices=coords.ALL_CONVENTIONS, help="answer convention (default: the preset's)")
    ap.add_argument("--gt-convention", choices=coords.CONVENTIONS, help="ground truth (default pixels)")
    ap.add_argument("--rmse-mode", choices=("arclength", "truncate"), help="default arclength")
    ap.add_argument("--rmse-n", type=int, help="arc-length resampling count (default 20)")
    ap.add_argument("--min-points", type=int, help="trace minimum (default: the preset's)")
    ap.add_argument("--max-points", type=int, help="trace maximum (default: the preset's)")
    ap.add_argument("--json", dest="json_out", help="also write the numbers as JSON here")
    return ap


def _write_json(path: str, payload: dict) -> None:
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(json_safe(payload), fh, indent=2)


def _join_summary(loaded) -> dict | None:
    if loaded.join is None:
        return None
    j = loaded.join
    return {"paired": len(j.rows), "unpaired_predictions": j.predictions._asdict(),
            "unpaired_annotations": j.annotations._asdict(), "duplicate_annotation_ids": j.duplicate_annotation_ids}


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
    if args.json_out:
        _write_json(args.json_out, {"headline": default.headline(agg), "table": agg, "skipped": skipped,
                                    "join": _join_summary(loaded)})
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
    if args.json_out:
        _write_json(args.json_out, {"headline": out.headline, "notes": out.notes, "skipped": skipped,
                                    "join": _join_summary(loaded), "rows": [r.to_dict() for r in out.rows]})
    return 0


def parse(argv):
    """The command line's options, checked, nothing read (what `main` runs); a bad one exits 2 (argparse)."""
    return _parser().parse_args(argv)


def main(argv=None) -> int:
    args = parse(argv)
    if args.protocol != DEFAULT:
        given = [f"--{k.replace('_', '-')}" for k in DEFAULT_ONLY if getattr(args, k) is not None]
        if given:
            print(f"error: {', '.join(given)} apply to --protocol default only; {args.protocol} fixes its own rules",
                  file=sys.stderr)
            return 2
    try:
        loaded = load(args.file, args.gt)
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for line in loaded.notes:
        print(line, file=sys.stderr)
    run = _run_default if args.protocol == DEFAULT else _run_protocol
    return run(args, loaded, list(loaded.skipped))
