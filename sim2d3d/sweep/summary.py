"""Tables of a sweep (summary.csv, summary.md, correlations.csv) from its `EpisodeResult`s.

Per scene and swept value: episodes, success rate with its Wilson 95% interval, mean progress
(derived from the subgoals: 1 on success, else k / (n + 1) for k of the scene's n subgoals reached)
and mean `measure` (each task's own physical measure: wiped fraction, opening, ...), every
registered open-loop metric (:mod:`sim2d3d.metrics.registry`: IoU, DFD / HD / RMSE / endpoint in
[0,1000) units; over the records that hold an answer, blank for `policy=expert`)
aggregated by :mod:`sim2d3d.metrics.aggregate` with failures *counted* (a failed answer scores the
metric's penalty: IoU 0, the image diagonal 1414.2 for distances), failure categories (counts), IK
convergence (mean fraction of converged IK solves over the episodes that executed), plus "all
scenes" rows per swept value and an overall row.

Subgoal rates (summary.md's "where does it fail?" table, subgoals.csv): per scene and swept value,
the fraction of episodes that reached each of the scene's ordered subgoals.

A sweep that swept perturbations (`perturb=suite`, `perturb.<axis>=[...]`) also gets robustness.csv /
robustness_axes.csv / robustness.png and a summary.md section (:mod:`sim2d3d.sweep.robustness`).

With `rounds=K` (rounds.csv, summary.md's "Rounds" table; :mod:`sim2d3d.sweep.rounds_summary`):
success@1..K with Wilson intervals and the recovery rate (not done in the task's planned rounds, done later).

Correlation of each open-loop metric with success (point-biserial r and Spearman rho, with
p-values) is computed over the episodes whose answer has that metric (parsed answers): does a
better DFD mean a higher chance of success?

Dict records (older callers, `episodes.jsonl` lines) are read once with `EpisodeResult.from_dict`.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from sim2d3d.metrics.aggregate import aggregate, result_score
from sim2d3d.metrics.registry import BETTER, CANONICAL, RATIO, registered
from sim2d3d.metrics.report import penalty_summary
from sim2d3d.results import FAILURES, EpisodeResult
from sim2d3d.sweep.correlation import correlations, metric_names, metric_pairs  # noqa: F401 (importable here)
from sim2d3d.sweep.csv_file import fmt_cell, write_csv
from sim2d3d.sweep.records import ALL, as_results, sort_key
from sim2d3d.sweep.rounds_summary import write_rounds
from sim2d3d.sweep.stats import wilson_interval
from sim2d3d.sweep.table import write_table

def _sweep_values(r: EpisodeResult, swept_keys: Sequence[str]) -> tuple:
    return tuple(r.sweep.get(k) for k in swept_keys)


def group_row(records: list[EpisodeResult]) -> dict:
    """Success (Wilson 95% CI), progress and measure, metric means with failures counted, IK, timing, failures."""
    n = len(records)
    k = sum(1 for r in records if r.success)
    lo, hi = wilson_interval(k, n)
    agg = aggregate(result_score(r) for r in records if r.answered)  # the expert's records hold no answer
    ik = [r.ik_converged_fraction for r in records if r.ik_converged_fraction is not None]
    times = [r.timings_s["total"] for r in records if r.timings_s.get("total") is not None]
    row = {
        "episodes": n,
        "successes": k,
        "success_rate": k / n if n else None,
        "success_ci_low": lo,
        "success_ci_high": hi,
        "progress_mean": float(np.mean([r.progress or 0.0 for r in records])) if n else None,
        "measure_mean": float(np.mean([r.measure or 0.0 for r in records])) if n else None,
        **{m.name: agg[needs]["counted"][m.name] for needs in ("box", "trace") for m in registered(needs)},
        "answer_failure_rate": agg["trace"]["failure_rate"],
        "ik_converged_rate": float(np.mean(ik)) if ik else None,
        "executed": len(ik),
        "episode_s_mean": float(np.mean(times)) if times else None,
    }
    row["failures"] = dict(Counter(r.failure.value for r in records))
    return row


def summary_rows(records: Iterable, swept_keys: Sequence[str] = ()) -> list[dict]:
    """Rows per (scene, swept values), per swept values over all scenes (when >1 scene), overall."""
    records = as_results(records)
    swept_keys = tuple(swept_keys)
    groups: dict[tuple, list] = {}
    for r in records:
        groups.setdefault((r.scene,) + _sweep_values(r, swept_keys), []).append(r)
    scenes = sorted({g[0] for g in groups})
    combos = sorted({g[1:] for g in groups}, key=lambda c: [sort_key(v) for v in c])
    rows = []
    for combo in combos:
        for scene in scenes:
            if (scene,) + combo in groups:
                rows.append({"scene": scene, **dict(zip(swept_keys, combo)), **group_row(groups[(scene,) + combo])})
    if swept_keys and len(scenes) > 1:
        for combo in combos:
            rs = [r for r in records if _sweep_values(r, swept_keys) == combo]
            rows.append({"scene": ALL, **dict(zip(swept_keys, combo)), **group_row(rs)})
    if records:
        rows.append({"scene": ALL, **{k: ALL for k in swept_keys}, **group_row(records)})
    return rows


def failure_columns(rows: list[dict]) -> list[str]:
    seen = {c for r in rows for c in r["failures"]}
    return [c for c in FAILURES if c in seen] + sorted(seen - set(FAILURES))


def subgoal_rows(records: Iterable, swept_keys: Sequence[str] = ()) -> list[dict]:
    """Per (scene, swept values): episodes and, per subgoal in the scene's order, the fraction that reached it.

    Every record of the group counts (one without subgoals, e.g. a crashed worker's, reached none);
    groups where no record has subgoals (records older than them) are left out.
    """
    groups: dict[tuple, list] = {}
    for r in as_results(records):
        groups.setdefault((r.scene,) + _sweep_values(r, swept_keys), []).append(r)
    rows = []
    for key in sorted(groups, key=lambda k: [sort_key(v) for v in k]):
        rs = groups[key]
        names = list(dict.fromkeys(n for r in rs for n in r.subgoals))
        if names:
            rates = {n: sum(1 for r in rs if r.subgoals.get(n)) / len(rs) for n in names}
            rows.append({"scene": key[0], **dict(zip(swept_keys, key[1:])), "episodes": len(rs), "subgoals": rates})
    return rows


def _md_subgoals(rows: list[dict], swept_keys: Sequence[str]) -> list[str]:
    head = ["scene", *swept_keys, "n", "subgoals reached (in order)"]
    lines = ["", "## Where does it fail? Subgoals reached", "",
             "Each scene's stages in order; a stage counts once it held after the one before it.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        chain = " → ".join(f"{n} {100 * v:.0f}%" for n, v in r["subgoals"].items())
        lines.append("| " + " | ".join([r["scene"], *[fmt_cell(r.get(k)) for k in swept_keys], str(r["episodes"]), chain])
                     + " |")
    return lines


def _subgoal_table(rows: list[dict], swept_keys: Sequence[str]) -> tuple[list[str], list[list]]:
    """subgoals.csv: one line per (scene, swept values, subgoal)."""
    header = ["scene", *swept_keys, "subgoal", "order", "episodes", "reached", "rate"]
    table = [[r["scene"], *[r.get(k) for k in swept_keys], n, i, r["episodes"], round(v * r["episodes"]), v]
             for r in rows for i, (n, v) in enumerate(r["subgoals"].items())]
    return header, table


def _flat(rows: list[dict], swept_keys: Sequence[str]) -> tuple[list[str], list[list]]:
    fcols = failure_columns(rows)
    base = ["scene", *swept_keys, "episodes", "successes", "success_rate", "success_ci_low", "success_ci_high",
            "progress_mean", "measure_mean", *metric_names(), "answer_failure_rate", "ik_converged_rate", "executed",
            "episode_s_mean"]
    header = base + [f"fail_{c}" for c in fcols]
    table = [[r.get(c) for c in base] + [r["failures"].get(c, 0) for c in fcols] for r in rows]
    return header, table


def _md_metrics() -> list[tuple[str, str, int]]:
    """(row key, column header, decimals) of the metric columns of summary.md."""
    return [(m.name, m.label, 3 if m.unit == RATIO else 1) for needs in ("box", "trace") for m in registered(needs)]


def _md_rows(rows: list[dict], swept_keys: Sequence[str]) -> list[str]:
    fcols = failure_columns(rows)
    mcols = _md_metrics()
    head = ["scene", *swept_keys, "n", "success [95% CI]", "progress", "measure", *(h for _, h, _ in mcols), "IK conv.",
            "failures"]
    lines = ["# Sweep summary", "",
             "Success rate with its Wilson 95% interval; progress is the mean of 1 (success) or k / (n + 1) "
             "(k of the scene's n subgoals reached), measure the mean of the task's own physical measure; "
             f"the open-loop metrics ({CANONICAL} units for distances) "
             f"are means with failures counted: a failure scores {penalty_summary()}; IK conv. is the mean "
             "fraction of converged IK solves over executed episodes.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        ci = (f"{100 * r['success_rate']:.1f}% [{100 * r['success_ci_low']:.1f}, {100 * r['success_ci_high']:.1f}]"
              if r["episodes"] else "")
        fails = ", ".join(f"{c} {r['failures'][c]}" for c in fcols if c != "none" and r["failures"].get(c))
        cells = [f"**{r['scene']}**" if r["scene"] == ALL else r["scene"], *[fmt_cell(r.get(k)) for k in swept_keys],
                 str(r["episodes"]), ci, fmt_cell(r["progress_mean"], 3), fmt_cell(r["measure_mean"], 3),
                 *(fmt_cell(r[k], d) for k, _, d in mcols),
                 "" if r["ik_converged_rate"] is None else f"{100 * r['ik_converged_rate']:.1f}%", fails or "-"]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _md_correlations(corr: list[dict]) -> list[str]:
    def rp(r, p):
        return "n/a" if r is None else f"{r:+.3f} ({p:.2g})"

    signs = "; ".join(f"{'negative' if b == 'lower' else 'positive'} for "
                      + "/".join(m.label for m in registered() if m.better == b)
                      for b in BETTER if any(m.better == b for m in registered()))
    lines = ["", "## Does the open-loop metric predict success?", "",
             "Over episodes whose answer has the metric (parsed answers). Point-biserial r (Pearson of "
             "success 0/1 with the metric) and Spearman rho; a better metric should mean success, i.e. "
             f"{signs}.", "",
             "| scope | metric | n | success | point-biserial r (p) | Spearman rho (p) |", "|---|---|---|---|---|---|"]
    for c in corr:
        sr = "" if c["success_rate"] is None else f"{100 * c['success_rate']:.1f}%"
        lines.append(f"| {c['scope']} | {c['metric']} | {c['n']} | {sr} | "
                     f"{rp(c['point_biserial_r'], c['point_biserial_p'])} | {rp(c['spearman_rho'], c['spearman_p'])} |")
    return lines


def markdown(rows: list[dict], corr: list[dict], swept_keys: Sequence[str], plots: Sequence[str],
             samples: Sequence[str], subgoals: Sequence[dict] = ()) -> str:
    lines = _md_rows(rows, swept_keys)
    if subgoals:
        lines += _md_subgoals(list(subgoals), swept_keys)
    if corr:
        lines += _md_correlations(corr)
    if plots:
        lines += ["", "## Plots", ""] + [f"![{p}]({p})" for p in plots]
    if samples:
        lines += ["", "## Sample episodes", ""] + [f"- [{s}](episodes/{s}/overlay.png)" for s in samples]
    return "\n".join(lines) + "\n"


def _write_plots(out: Path, records: list[EpisodeResult], rows: list[dict], swept_keys: Sequence[str]) -> list[Path]:
    from sim2d3d.sweep.plots import write_plots

    try:
        return write_plots(out, records, rows, swept_keys)
    except Exception as e:  # noqa: BLE001 - a plot never costs the tables
        import warnings

        warnings.warn(f"sweep plots failed: {type(e).__name__}: {e}", RuntimeWarning, stacklevel=3)
        return []


def write_summaries(out_dir, records: Iterable, swept_keys: Sequence[str] = (), plots: bool = True) -> dict:
    """Writes summary.csv, summary.md, correlations.csv (and the plots) of `EpisodeResult`s; returns their paths."""
    out = Path(out_dir)
    records = sorted(as_results(records), key=lambda r: r.key if r.key is not None else str(r.episode_id))
    rows = summary_rows(records, swept_keys)
    corr = correlations(records)
    header, table = _flat(rows, swept_keys)
    paths = {"summary_csv": out / "summary.csv", "summary_md": out / "summary.md", "correlations": out / "correlations.csv"}
    write_csv(paths["summary_csv"], header, table)
    ch = ["scope", "metric", "n", "success_rate", "point_biserial_r", "point_biserial_p", "spearman_rho", "spearman_p"]
    write_csv(paths["correlations"], ch, [[c[k] for k in ch] for c in corr])
    stages = subgoal_rows(records, swept_keys)
    if stages:
        paths["subgoals"] = out / "subgoals.csv"
        write_csv(paths["subgoals"], *_subgoal_table(stages, swept_keys))
    round_paths, round_md = write_rounds(out, records, lambda r: (r.scene,) + _sweep_values(r, swept_keys),
                                         swept_keys, write_csv)
    paths.update(round_paths)
    plot_files = _write_plots(out, records, rows, swept_keys) if plots and records else []
    paths.update({p.stem: p for p in plot_files})
    paths.update(write_table(out, records))  # episodes.parquet (sim2d3d.sweep.table), when pyarrow is there
    samples = sorted(p.parent.name for p in (out / "episodes").glob("*/overlay.png"))
    md = markdown(rows, corr, swept_keys, [p.name for p in plot_files], samples, stages)
    md += "\n".join(round_md) + "\n" if round_md else ""
    md += _tolerance(out, records, swept_keys, plots, paths)
    md += _robustness(out, records, swept_keys, plots, paths)
    tmp = paths["summary_md"].with_name("summary.md.tmp")
    tmp.write_text(md)
    tmp.replace(paths["summary_md"])
    return paths


def _tolerance(out: Path, records: list, swept_keys: Sequence[str], plots: bool, paths: dict) -> str:
    """The tolerance table (sweep.tolerance_table) of a sweep that swept an error magnitude: its files join `paths`."""
    from sim2d3d.sweep.tolerance_table import write_tolerance

    part = write_tolerance(out, records, swept_keys, plots=plots)
    paths.update(part.paths)
    return "\n".join(part.markdown) + "\n" if part.markdown else ""


def _robustness(out: Path, records: list, swept_keys: Sequence[str], plots: bool, paths: dict) -> str:
    """The robustness table (sweep.robustness_table) of a sweep that swept perturbations: its files join `paths`."""
    from sim2d3d.sweep.robustness_table import write_robustness

    part = write_robustness(out, records, swept_keys, plots=plots)
    paths.update(part.paths)
    return "\n".join(part.markdown) + "\n" if part.markdown else ""


def load_swept_keys(out_dir) -> tuple:
    """The swept keys `out_dir`/sweep.json names (() without one); ValueError, one line, when it is not a manifest."""
    p = Path(out_dir) / "sweep.json"
    if not p.exists():
        return ()
    try:
        manifest = json.loads(p.read_bytes())
    except RecursionError:
        raise ValueError(f"{p}: not JSON (nested too deeply)") from None
    except ValueError as e:  # not UTF-8, not JSON
        raise ValueError(f"{p}: not JSON ({str(e)[:120]})") from None
    keys = manifest.get("swept_keys", ()) if isinstance(manifest, dict) else None
    if not isinstance(keys, (list, tuple)) or not all(isinstance(k, str) for k in keys):
        raise ValueError(f"{p}: not a sweep manifest (a JSON object whose 'swept_keys' is a list of strings)")
    return tuple(keys)
