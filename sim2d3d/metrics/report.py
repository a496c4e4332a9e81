"""Print an ``aggregate`` table the way the paper's tables read (IoU in %, distances in units)."""

from __future__ import annotations


def _f(v, pct: bool = False) -> str:
    if v is None:
        return "n/a"
    return f"{100.0 * v:.2f}" if pct else f"{v:.2f}"


def format_table(agg: dict, *, rmse_desc: str = "arc-length resampled to 20 points") -> str:
    """Text table: counted / failures-excluded rows in [0,1000) units and pixels, failure rates beside."""
    box, trace = agg["box"], agg["trace"]
    cols = ("IoU", "IoU@0.5", "boxFail%", "DFD", "HD", "RMSE", "Avg", "End", "trFail%")
    lines = [
        f"answers: {agg['n']}  (box scored: {box['n']}, trace scored: {trace['n']})",
        f"RMSE: {rmse_desc}. Counted: a failure scores IoU 0 and trace distance {trace['penalty']:.1f} "
        "units (the image diagonal); excluded: failures left out of the means.",
        f"{'':<20}" + "".join(f"{c:>10}" for c in cols),
    ]
    bf, tf = _f(box["failure_rate"], True), _f(trace["failure_rate"], True)
    for variant in ("counted", "excluded"):
        for unit, sfx in (("[0,1000)", ""), ("px", "_px")):
            b, t = box[variant], trace[variant]
            iou = (_f(b["iou"], True), _f(b["iou@0.5"], True)) if sfx == "" else ("", "")
            row = (*iou, bf, *(_f(t[k + sfx]) for k in ("dfd", "hd", "rmse", "avg", "endpoint")), tf)
            lines.append(f"{variant + ' ' + unit:<20}" + "".join(f"{c:>10}" for c in row))
    lines.append(
        f"failure rate: box {bf}% ({box['failures']}/{box['n']}), trace {tf}% ({trace['failures']}/{trace['n']})"
    )
    if agg["failure_categories"]:
        lines.append("failures: " + ", ".join(f"{k} {v}" for k, v in agg["failure_categories"].items()))
    return "\n".join(lines)
