"""PNG plots of a sweep (matplotlib, object API: no pyplot global state, no display needed).

- ``success_by_scene.png``: success rate per scene (bars per swept value) with Wilson 95% intervals.
- ``success_vs_<key>.png``: for every numeric swept key, e.g. ``policy.noise_px`` (the robustness
  curve): success rate against the value, one line per scene and the pooled one, with intervals.
- ``success_vs_metrics.png``: success rate in quantile bins of each registered open-loop
  metric (parsed answers), with intervals, titled with the point-biserial r and Spearman rho.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from matplotlib.figure import Figure

from sim2d3d.sweep.figure import save_figure
from sim2d3d.metrics.registry import METRICS
from sim2d3d.sweep.stats import point_biserial, spearman, wilson_interval
from sim2d3d.sweep.correlation import metric_names, metric_pairs
from sim2d3d.sweep.records import ALL, as_results


def _rate_ci(records) -> tuple[float, float, float]:
    n = len(records)
    k = sum(1 for r in records if r.success)
    lo, hi = wilson_interval(k, n)
    return (k / n if n else np.nan), lo, hi


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def plot_success_by_scene(path: Path, rows: list[dict], swept_keys: Sequence[str]) -> Path:
    rows = [r for r in rows if r["scene"] != ALL]
    scenes = sorted({r["scene"] for r in rows})
    combos = []
    for r in rows:
        c = tuple(r.get(k) for k in swept_keys)
        if c not in combos:
            combos.append(c)
    if len(combos) > 8:  # too many bars: pool over swept values
        combos = [()]
    fig = Figure(figsize=(max(5.0, 1.2 * len(scenes) * max(1, len(combos)) ** 0.5 + 2), 4.0))
    ax = fig.add_subplot()
    width = 0.8 / len(combos)
    for j, combo in enumerate(combos):
        ys, lo, hi = [], [], []
        for s in scenes:
            if combo == ():
                sel = [r for r in rows if r["scene"] == s]
                n = sum(r["episodes"] for r in sel)
                k = sum(r["successes"] for r in sel)
                l, h = wilson_interval(k, n)
                y = k / n if n else np.nan
            else:
                sel = [r for r in rows if r["scene"] == s and tuple(r.get(k) for k in swept_keys) == combo]
                y, l, h = (sel[0]["success_rate"], sel[0]["success_ci_low"], sel[0]["success_ci_high"]) if sel else (np.nan,) * 3
            ys.append(y)
            lo.append(max(0.0, y - l) if np.isfinite(y) else 0.0)
            hi.append(max(0.0, h - y) if np.isfinite(y) else 0.0)
        x = np.arange(len(scenes)) + (j - (len(combos) - 1) / 2) * width
        label = ", ".join(f"{k}={v}" for k, v in zip(swept_keys, combo)) or None
        ax.bar(x, ys, width * 0.95, yerr=[lo, hi], capsize=3, label=label)
    ax.set_xticks(np.arange(len(scenes)), scenes, rotation=20, ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95% CI)")
    ax.set_title("Success rate per scene")
    if combos != [()] and len(combos) > 1:
        ax.legend(fontsize=7)
    return save_figure(fig, path)


def plot_success_vs_value(path: Path, records: list, key: str) -> Path:
    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot()
    scenes = sorted({r.scene for r in records})
    series = [(s, [r for r in records if r.scene == s]) for s in scenes]
    if len(scenes) > 1:
        series.append(("all scenes", records))
    for name, rs in series:
        xs = sorted({r.sweep.get(key) for r in rs})
        xs = [x for x in xs if _is_number(x)]
        stats = [_rate_ci([r for r in rs if r.sweep.get(key) == x]) for x in xs]
        y = np.array([s[0] for s in stats])
        lw = 2.5 if name == "all scenes" else 1.5
        ax.plot(xs, y, "o-", lw=lw, label=name)
        ax.fill_between(xs, [s[1] for s in stats], [s[2] for s in stats], alpha=0.15)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel(key + (" (injected 2D noise, px)" if key.endswith("noise_px") else ""))
    ax.set_ylabel("success rate (Wilson 95% CI)")
    ax.set_title("Robustness: success vs " + key)
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def _bins(values: np.ndarray, n_bins: int) -> np.ndarray:
    edges = np.unique(np.quantile(values, np.linspace(0, 1, n_bins + 1)))
    if len(edges) < 2:
        edges = np.array([values.min(), values.max() + 1e-9])
    return edges


def _binned_rates(v: np.ndarray, s: np.ndarray) -> tuple[list, list, list, list]:
    """(bin mean value, success rate, lower and upper error bar) per non-empty quantile bin of `v`."""
    edges = _bins(v, int(np.clip(len(v) // 10, 1, 8)))
    idx = np.clip(np.searchsorted(edges, v, side="right") - 1, 0, len(edges) - 2)
    xs, ys, lo, hi = [], [], [], []
    for b in range(len(edges) - 1):
        sel = idx == b
        if not sel.any():
            continue
        k, n = int(s[sel].sum()), int(sel.sum())
        l, h = wilson_interval(k, n)
        xs.append(float(v[sel].mean()))
        ys.append(k / n)
        lo.append(max(0.0, k / n - l))
        hi.append(max(0.0, h - k / n))
    return xs, ys, lo, hi


def _metric_panel(ax, records: list, name: str) -> None:
    label = METRICS[name].axis_label
    pairs = metric_pairs(records, name)
    if not pairs:
        ax.set_title(f"{label}: no data", fontsize=8)
        return
    s = np.array([p[0] for p in pairs])
    v = np.array([p[1] for p in pairs])
    xs, ys, lo, hi = _binned_rates(v, s)
    ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o-", capsize=3)
    ax.scatter(v, s.astype(float) + np.random.default_rng(0).uniform(-0.03, 0.03, len(v)), s=4, alpha=0.25, c="gray")
    pb, sp = point_biserial(s, v), spearman(v, s)
    fmt = lambda c: "n/a" if c.r is None else f"{c.r:+.2f}"  # noqa: E731
    ax.set_title(f"{label}\nr_pb {fmt(pb)}  rho {fmt(sp)}  (n={len(v)})", fontsize=8)
    ax.set_ylim(-0.08, 1.08)
    ax.set_xlabel(label, fontsize=8)


def success_vs_metrics_figure(records: list) -> Figure:
    """One panel per registered metric: binned success rate against the metric (parsed answers)."""
    names = metric_names()
    fig = Figure(figsize=(3.2 * len(names), 3.4))
    for i, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), i + 1)
        _metric_panel(ax, records, name)
        if i == 0:
            ax.set_ylabel("success rate (binned, 95% CI)")
    fig.suptitle("Does the open-loop metric predict success? (parsed answers)", fontsize=9, y=1.06)
    return fig


def plot_success_vs_metrics(path: Path, records: list) -> Path:
    return save_figure(success_vs_metrics_figure(as_results(records)), path)


def write_plots(out: Path, records: list, rows: list[dict], swept_keys: Sequence[str]) -> list[Path]:
    """Every plot of the module docstring for `EpisodeResult`s (dicts read with `from_dict`) and summary rows."""
    out = Path(out)
    records = as_results(records)
    paths = [plot_success_by_scene(out / "success_by_scene.png", rows, swept_keys)]
    for k in swept_keys:
        vals = {r.sweep.get(k) for r in records}
        if len(vals) > 1 and all(_is_number(v) for v in vals):
            paths.append(plot_success_vs_value(out / f"success_vs_{k}.png", records, k))
    paths.append(plot_success_vs_metrics(out / "success_vs_metrics.png", records))
    return paths
