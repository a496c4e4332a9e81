"""One-screen console summary of an episode (its metrics listed from the metric registry)."""

from __future__ import annotations

from sim2d3d.metrics.registry import CANONICAL, PX_SUFFIX, RATIO, registered
from sim2d3d.results import EpisodeResult


NO_ANSWER = "answer     none: policy=expert ran the task's privileged 3D plan"


def _fmt(v, unit: str = "", digits: int = 1) -> str:
    return "n/a" if v is None else f"{v:.{digits}f}{unit}"


def _mm(v_m) -> str:
    return _fmt(None if v_m is None else 1000 * v_m, " mm")


def metric_lines(metrics: dict) -> list[str]:
    """One line per ratio metric (IoU), one line for every distance in [0,1000) units and in pixels."""
    lines = [f"{m.label:<10} {_fmt(metrics.get(m.name), '', 3)}" for m in registered() if m.unit == RATIO]
    dist = [m for m in registered() if m.unit == CANONICAL]
    if dist:
        lines.append(" / ".join(m.label for m in dist) + f"  {CANONICAL}: "
                     + " / ".join(_fmt(metrics.get(m.name)) for m in dist)
                     + "   px: " + " / ".join(_fmt(metrics.get(m.name + PX_SUFFIX)) for m in dist))
    return lines


def round_lines(r: EpisodeResult) -> list[str]:
    """With more than one round played: one line per round (its failure, progress, measure, success),
    and when it was done."""
    if len(r.rounds) <= 1:
        return []
    done = f"done in round {r.success_round}" if r.success_round is not None else "not done"
    return [f"rounds     {len(r.rounds)} played, {done}"] + [
        f"  round {x.index}  failure {x.failure}   progress {x.progress:.2f}   measure {_fmt(x.measure, '', 2)}   "
        f"success {'YES' if x.success else 'no'}"
        for x in r.rounds]


def summarize(result: EpisodeResult | dict, out_dir: str) -> str:
    """Human-readable summary of a result record (a dict is read with `EpisodeResult.from_dict`)."""
    r = result if isinstance(result, EpisodeResult) else EpisodeResult.from_dict(result)
    detail = f" ({r.failure_detail})" if r.failure_detail else ""
    lines = [
        f"scene      {r.scene}  seed {r.seed}",
        f"instruction {r.instruction!r}",
        f"success    {'YES' if r.success else 'no'}   progress {r.progress:.2f} (subgoals)   "
        f"measure {_fmt(r.measure, '', 2)}   failure {r.failure}{detail}",
        *(metric_lines(r.metrics) if r.answered else [NO_ANSWER]),
        *round_lines(r),
        f"tracking   mean {_mm(r.tracking_error_mean_m)}   max {_mm(r.tracking_error_max_m)}",
        "timings    " + "  ".join(f"{k} {v * 1000:.0f} ms" for k, v in r.timings_s.items()),
        f"output     {out_dir}",
    ]
    return "\n".join(lines)
