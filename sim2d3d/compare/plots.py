"""PNG plots of a comparison (matplotlib object API with the Agg canvas: no display, no pyplot state).

- ``compare_success.png``: success rate per group (scene / setting / ALL), one bar per run, with
  Wilson 95% intervals.
- ``compare_diffs.png``: paired success differences (run_a - run_b) per group with their
  paired-bootstrap 95% intervals; a filled marker where McNemar's p < 0.05.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from sim2d3d.compare.analysis import Comparison
from sim2d3d.report.files import safe_text
from sim2d3d.sweep.figure import save_figure

LABEL_CHARS = 60


def label(text: str) -> str:
    """`text` as matplotlib shows it verbatim: `$` not read as mathtext, a leading `_` not read as
    "no legend entry", lone surrogates replaced, cut to `LABEL_CHARS`."""
    t = safe_text(text)
    t = t if len(t) <= LABEL_CHARS else t[:LABEL_CHARS - 1] + "…"
    t = t.replace("$", r"\$")  # every `$` escaped: matplotlib shows the text as it is
    return " " + t if t.startswith("_") else t


def plot_success(path: Path, cmp: Comparison) -> Path:
    groups = [g.label for g in cmp.groups]
    runs = cmp.pairing.runs
    fig = Figure(figsize=(max(5.0, 0.9 * len(groups) * len(runs) ** 0.5 + 2.5), 4.0))
    ax = fig.add_subplot()
    width = 0.8 / len(runs)
    x = np.arange(len(groups))
    for j, run in enumerate(runs):
        rows = {r.group.label: r for r in cmp.runs if r.run == run}
        ys = np.array([rows[g].rate for g in groups])
        err = np.clip([[rows[g].rate - rows[g].low for g in groups],
                       [rows[g].high - rows[g].rate for g in groups]], 0.0, None)  # rounding at 0 / 1
        ax.bar(x + (j - (len(runs) - 1) / 2) * width, ys, width, yerr=err, capsize=3, label=label(run))
    ax.set_xticks(x, [label(g) for g in groups], rotation=30, ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95% CI)")
    ax.set_title("success per scene and run (matched episodes)")
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def plot_diffs(path: Path, cmp: Comparison) -> Path:
    rows = list(cmp.pairs)
    fig = Figure(figsize=(6.5, max(2.5, 0.32 * len(rows) + 1.2)))
    ax = fig.add_subplot()
    y = np.arange(len(rows))[::-1]
    for yi, r in zip(y, rows):
        d = r.diff
        ax.plot([d.low, d.high], [yi, yi], color="tab:blue", lw=2)
        ax.plot([d.estimate], [yi], "o", color="tab:blue", mfc="tab:blue" if r.significant else "white")
    ax.axvline(0.0, color="grey", lw=1, ls="--")
    ax.set_yticks(y, [label(f"{r.group.label}: {r.a} - {r.b}") for r in rows], fontsize=8)
    ax.set_xlim(-1.05, 1.05)
    ax.set_xlabel("success difference (paired bootstrap 95% CI; filled: McNemar p < 0.05)")
    ax.set_title("paired differences")
    return save_figure(fig, path)


def write_plots(out: Path, cmp: Comparison) -> list[Path]:
    return [plot_success(out / "compare_success.png", cmp), plot_diffs(out / "compare_diffs.png", cmp)]
