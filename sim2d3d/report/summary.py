"""One-screen console summary of an episode."""

from __future__ import annotations


def _fmt(v, unit: str = "", digits: int = 1) -> str:
    return "n/a" if v is None else f"{v:.{digits}f}{unit}"


def summarize(result, out_dir: str) -> str:
    """Human-readable summary of a result record (EpisodeResult or its dict)."""
    result = result.to_dict() if hasattr(result, "to_dict") else result
    m = result["metrics"]
    t = result["timings_s"]
    lines = [
        f"scene      {result['scene']}  seed {result['seed']}",
        f"instruction {result['instruction']!r}",
        f"success    {'YES' if result['success'] else 'no'}   progress {result['progress']:.2f}   "
        f"failure {result['failure']}{(' (' + result['failure_detail'] + ')') if result['failure_detail'] else ''}",
        f"IoU        {_fmt(m.get('iou'), '', 3)}",
        f"DFD / HD / RMSE  [0,1000): {_fmt(m.get('dfd'))} / {_fmt(m.get('hd'))} / {_fmt(m.get('rmse'))}"
        f"   px: {_fmt(m.get('dfd_px'))} / {_fmt(m.get('hd_px'))} / {_fmt(m.get('rmse_px'))}",
        f"endpoint   {_fmt(m.get('endpoint'))} [0,1000)  {_fmt(m.get('endpoint_px'))} px",
        f"tracking   mean {_fmt(None if result['tracking_error_mean_m'] is None else 1000 * result['tracking_error_mean_m'], ' mm')}"
        f"   max {_fmt(None if result['tracking_error_max_m'] is None else 1000 * result['tracking_error_max_m'], ' mm')}",
        "timings    " + "  ".join(f"{k} {v * 1000:.0f} ms" for k, v in t.items()),
        f"output     {out_dir}",
    ]
    return "\n".join(lines)
