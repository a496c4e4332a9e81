"""The tolerance table of a sweep (tolerance.csv and a summary.md section), from its `EpisodeResult`s.

Per scene x error family x every other swept key (e.g. ``execution.assist``): the magnitude at which
success crosses 50 % (:mod:`sim2d3d.sweep.tolerance`), its bootstrap 95 % interval, in px and in mm
on the table (:mod:`sim2d3d.sweep.table_scale`), and the observed bracket: the two swept magnitudes
between which the observed success rate first drops below 50 %.

The magnitude is ``policy.error_px`` (the family ``policy.error``) when that key is swept, else
``policy.noise_px`` (family ``gaussian``: the same draws as ``policy.error=gaussian``). Per family
(all scenes and magnitudes pooled) the open-loop metric that best predicts success: the correlation
code of the sweep summary, the metric whose point-biserial r has the strongest sign-correct value.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

from sim2d3d.metrics.registry import METRICS
from sim2d3d.sweep.correlation import correlations
from sim2d3d.sweep.csv_file import write_csv
from sim2d3d.sweep.records import as_results, sort_key
from sim2d3d.sweep.tolerance import OK, Tolerance, counts, describe, estimate, observed_bracket

ERROR_PX, NOISE_PX, FAMILY = "policy.error_px", "policy.noise_px", "policy.error"
N_BOOT = 1000
BOOT_SEED = 0


class Axis(NamedTuple):
    """Which swept key is the magnitude, and which swept keys are further grouping columns."""

    magnitude_key: str
    extra_keys: tuple[str, ...]


class Group(NamedTuple):
    """One curve: scene, family, the extra keys' values, its episodes' (magnitude, success)."""

    scene: str
    family: str
    extra: tuple
    magnitudes: list
    success: list


def axis_of(swept_keys: Sequence[str]) -> Axis | None:
    """The magnitude key of a sweep (error_px before noise_px) and the other grouping keys; None: none swept."""
    keys = tuple(swept_keys)
    mag = ERROR_PX if ERROR_PX in keys else NOISE_PX if NOISE_PX in keys else None
    if mag is None:
        return None
    return Axis(mag, tuple(k for k in keys if k not in (mag, FAMILY)))


def family_of(record, axis: Axis) -> str:
    """The record's error family: policy.error; with noise_px as the magnitude, `gaussian` (for `none`)."""
    fam = str((record.config.get("policy") or {}).get("error") or record.sweep.get(FAMILY) or "none")
    if axis.magnitude_key == NOISE_PX:
        return "gaussian" if fam == "none" else f"{fam}+gaussian"
    return fam


def magnitude_of(record, axis: Axis) -> float | None:
    v = record.sweep.get(axis.magnitude_key)
    if v is None:
        v = (record.config.get("policy") or {}).get(axis.magnitude_key.split(".", 1)[1])
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def groups(records, axis: Axis) -> list[Group]:
    """The curves of a sweep, sorted by scene, family and extra values."""
    out: dict[tuple, Group] = {}
    for r in records:
        m = magnitude_of(r, axis)
        if m is None or not math.isfinite(m):
            continue
        key = (r.scene, family_of(r, axis), tuple(r.sweep.get(k) for k in axis.extra_keys))
        g = out.setdefault(key, Group(*key, [], []))
        g.magnitudes.append(m)
        g.success.append(bool(r.success))
    order = sorted(out, key=lambda k: (k[0], k[1], [sort_key(v) for v in k[2]]))
    return [out[k] for k in order]


def _label(g: Group, axis: Axis) -> str:
    return "|".join([g.scene, g.family, *(f"{k}={v}" for k, v in zip(axis.extra_keys, g.extra))])


def _mm(v: float | None, scale: float) -> float | None:
    if v is None or not math.isfinite(scale):
        return None
    return v * scale if math.isfinite(v) else v


def tolerance_row(g: Group, axis: Axis, scale: float, n_boot: int = N_BOOT, seed: int = BOOT_SEED) -> dict:
    """One row of the table: the estimate, its interval (px and mm), the observed bracket and rates."""
    c = counts(g.magnitudes, g.success)
    t: Tolerance = estimate(c, n_boot=n_boot, seed=seed, label=_label(g, axis))
    lo_b, hi_b = observed_bracket(c) if len(c.magnitude) else (None, None)
    return {"scene": g.scene, "family": g.family, **dict(zip(axis.extra_keys, g.extra)),
            "magnitude_key": axis.magnitude_key, "status": t.status, "episodes": t.n_episodes,
            "crossing_px": t.crossing, "ci_low_px": t.ci_low, "ci_high_px": t.ci_high,
            "mm_per_px": scale if math.isfinite(scale) else None,
            "crossing_mm": _mm(t.crossing, scale), "ci_low_mm": _mm(t.ci_low, scale),
            "ci_high_mm": _mm(t.ci_high, scale),
            "bracket_low_px": lo_b, "bracket_high_px": hi_b,
            "rates": ";".join(f"{m:g}:{int(k)}/{int(n)}" for m, k, n in zip(c.magnitude, c.successes, c.episodes)),
            "fit_a": t.fit.a if t.fit else None, "fit_b_per_px": t.fit.b if t.fit else None,
            "m_min": t.m_min, "m_max": t.m_max}


def tolerance_rows(records, swept_keys: Sequence[str], scales: dict[str, float] | None = None,
                   n_boot: int = N_BOOT, seed: int = BOOT_SEED) -> list[dict]:
    """Every curve's row; `scales` (mm/px per scene) default to :func:`table_scale.scene_mm_per_px`."""
    axis = axis_of(swept_keys)
    records = as_results(records)
    if axis is None or not records:
        return []
    if scales is None:
        from sim2d3d.sweep.table_scale import scene_mm_per_px

        scales = scene_mm_per_px(records)
    return [tolerance_row(g, axis, scales.get(g.scene, math.nan), n_boot, seed) for g in groups(records, axis)]


def best_predictors(records, swept_keys: Sequence[str]) -> list[dict]:
    """Per family: the metric whose correlation with success is strongest in the right direction."""
    axis = axis_of(swept_keys)
    records = as_results(records)
    if axis is None:
        return []
    fams: dict[str, list] = {}
    for r in records:
        fams.setdefault(family_of(r, axis), []).append(r)
    out = []
    for fam in sorted(fams):
        corr = [c for c in correlations(fams[fam], by_scene=False) if c["point_biserial_r"] is not None]
        sign = {c["metric"]: (-1.0 if METRICS[c["metric"]].better == "lower" else 1.0) for c in corr}
        corr.sort(key=lambda c: -sign[c["metric"]] * c["point_biserial_r"])
        if corr:
            out.append({"family": fam, **corr[0], "runner_up": corr[1]["metric"] if len(corr) > 1 else None})
        else:
            out.append({"family": fam, "metric": None, "n": len(fams[fam])})
    return out


def _fmt_ci(r: dict, unit: str) -> str:
    lo, hi = r[f"ci_low_{unit}"], r[f"ci_high_{unit}"]
    if lo is None:
        return ""
    scale = r["mm_per_px"] if unit == "mm" else 1.0
    m_min, m_max = (r["m_min"] * scale, r["m_max"] * scale) if scale is not None else (None, None)
    return f"[{describe(lo, m_min, m_max)}, {describe(hi, m_min, m_max)}]"


def _cell(r: dict, unit: str) -> str:
    if r["status"] == OK:
        return f"{r[f'crossing_{unit}']:.1f} {_fmt_ci(r, unit)}" if r[f"crossing_{unit}"] is not None else ""
    if r["status"] in ("> max", "< min"):
        scale = 1.0 if unit == "px" else r["mm_per_px"]
        if scale is None:
            return ""
        bound = r["m_max"] if r["status"] == "> max" else r["m_min"]
        return f"{r['status'][0]} {bound * scale:.4g}" + (f" {_fmt_ci(r, unit)}" if r["status"] == "< min" else "")
    return r["status"]


def _bracket(r: dict) -> str:
    lo, hi = r["bracket_low_px"], r["bracket_high_px"]
    if hi is None:
        return "never < 50%"
    return f"< {hi:g}" if lo is None else f"{lo:g}-{hi:g}"


def markdown_lines(rows: list[dict], best: list[dict], extra_keys: Sequence[str]) -> list[str]:
    """The summary.md section: the table, how to read it, the best predictor per family."""
    if not rows:
        return []
    mk = rows[0]["magnitude_key"]
    head = ["scene", "family", *extra_keys, "n", "50% crossing [px] (95% CI)", "[mm on the table] (95% CI)",
            "observed 50% bracket [px]", "mm/px"]
    lines = ["", "## Tolerance per scene", "",
             f"The {mk} at which success crosses 50 %: Firth-penalised logistic fit, monotone in the "
             f"magnitude; 95 % percentile-bootstrap interval ({N_BOOT} resamples of the episodes within each "
             "magnitude, seeded). `> M`: never below 50 % up to the largest swept M; `< m`: already below at "
             "the smallest. A clean step (every magnitude all successes or all failures) gives every resample "
             "the same data: its interval is widened to the observed bracket, the swept magnitudes between "
             "which the observed rate first drops below 50 % (the sweep's resolution). mm = px x the "
             "table's depth at the target / f (the fronto-parallel size of a pixel there).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        mmpp = "" if r["mm_per_px"] is None else f"{r['mm_per_px']:.2f}"
        cells = [r["scene"], r["family"], *(str(r.get(k)) for k in extra_keys), str(r["episodes"]),
                 _cell(r, "px"), _cell(r, "mm"), _bracket(r), mmpp]
        lines.append("| " + " | ".join(cells) + " |")
    if best:
        lines += ["", "### Which open-loop metric predicts success, per family", "",
                  "All scenes and magnitudes pooled, parsed answers; strongest sign-correct point-biserial r.", "",
                  "| family | best metric | n | point-biserial r (p) | Spearman rho (p) | runner-up |",
                  "|---|---|---|---|---|---|"]
        for b in best:
            if b.get("metric") is None:
                lines.append(f"| {b['family']} | n/a | {b['n']} | | | |")
                continue
            sp = "n/a" if b["spearman_rho"] is None else f"{b['spearman_rho']:+.3f} ({b['spearman_p']:.2g})"
            lines.append(f"| {b['family']} | {b['metric']} | {b['n']} | {b['point_biserial_r']:+.3f} "
                         f"({b['point_biserial_p']:.2g}) | {sp} | {b['runner_up'] or ''} |")
    return lines


class TolerancePart(NamedTuple):
    """What write_tolerance adds to a summary: its files by name and the summary.md lines."""

    paths: dict
    markdown: list


def write_tolerance(out_dir, records, swept_keys: Sequence[str], plots: bool = True) -> TolerancePart:
    """Writes tolerance.csv (and tolerance.png) for a sweep with a magnitude key; nothing otherwise."""
    from pathlib import Path

    out, records, axis = Path(out_dir), as_results(records), axis_of(swept_keys)
    if axis is None or not records:
        return TolerancePart({}, [])
    rows = tolerance_rows(records, swept_keys)
    if not rows:
        return TolerancePart({}, [])
    paths = {"tolerance_csv": out / "tolerance.csv"}
    header = list(rows[0])
    inf = {math.inf: "inf", -math.inf: "-inf"}
    table = [[inf.get(v, v) if isinstance(v, float) else v for v in (r.get(k) for k in header)] for r in rows]
    write_csv(paths["tolerance_csv"], header, table)
    md = markdown_lines(rows, best_predictors(records, swept_keys), axis.extra_keys)
    if plots:
        from sim2d3d.sweep.tolerance_plot import plot_tolerance

        try:
            paths["tolerance"] = plot_tolerance(out / "tolerance.png", groups(records, axis), rows, axis.extra_keys,
                                                axis.magnitude_key)
            md += ["", "![tolerance.png](tolerance.png)"]
        except Exception as e:  # noqa: BLE001 - a plot never costs the table
            import warnings

            warnings.warn(f"tolerance plot failed: {type(e).__name__}: {e}", RuntimeWarning, stacklevel=2)
    return TolerancePart(paths, md)
