"""Runs a comparison end to end: load the run folders, pair, compare, check, write the files.

Besides compare.md / compare.csv / the plots, ``compare_runs.json`` lists the runs for the tools that
read a compare folder back (`sim2d3d.report`): each run's name as given and its folder relative to the
compare folder (the file that stores it), and absolute; compare.md's Runs table writes it relative too.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import NamedTuple, Sequence

from sim2d3d.compare import check, retest as retest_mod, table
from sim2d3d.compare.analysis import Comparison, compare
from sim2d3d.compare.load import RUNS_FILE, LoadError, Run, load_runs
from sim2d3d.compare.markdown import markdown
from sim2d3d.compare.pair import pair_runs
from sim2d3d.report.files import check_out, make_out, write_text

RETEST = ("auto", "true", "false")
MAX_BOOT = 100_000  # resamples per interval: time grows with resamples x episodes


class Written(NamedTuple):
    comparison: Comparison
    runs: tuple
    flags: tuple
    retest: tuple  # RetestRow (empty when not a test-retest)
    files: dict  # name -> Path


def folder_text(run: Run, out_dir: Path) -> str:
    """`run`'s folder relative to `out_dir` (where the file naming it lives)."""
    return os.path.relpath(run.path.resolve(), out_dir.resolve())


def runs_json(runs: Sequence[Run], out_dir: Path) -> str:
    """compare_runs.json: every run's name and folder (relative to `out_dir`, and absolute), in order."""
    return json.dumps({"runs": [{"name": r.name, "folder": folder_text(r, out_dir), "absolute": str(r.path.resolve())}
                                for r in runs]}, indent=2) + "\n"  # ASCII: lone surrogates kept as escapes


def _no_match(runs: Sequence[Run]) -> str:
    sizes = ", ".join(f"{r.name}: {len(r.records)}" for r in runs)
    return f"no episode (scene, seed, swept setting) is in every run ({sizes} episodes)"


def is_retest(runs: Sequence[Run], retest: str) -> bool:
    if retest not in RETEST:
        raise LoadError(f"retest must be one of {RETEST}, got {retest!r}")
    return check.same_config(runs) if retest == "auto" else retest == "true"


def run_compare(paths: Sequence[str], out: str, n_boot: int = 2000, bootstrap_seed: int = 0, names=None,
                retest: str = "auto", plots: bool = True) -> Written:
    """Compares the sweep folders `paths`; writes compare.md, compare.csv, compare_runs.json (and plots)
    to `out`. `LoadError` / `OutError` (ValueErrors) say in one line what is wrong."""
    check_out(out)
    if not 1 <= n_boot <= MAX_BOOT:
        raise LoadError(f"bootstrap must be in [1, {MAX_BOOT}], got {n_boot}")
    if not 0 <= bootstrap_seed < 2 ** 63:
        raise LoadError(f"bootstrap_seed must be a non-negative integer (below 2**63), got {bootstrap_seed}")
    runs = load_runs(paths, names)
    pairing = pair_runs(runs)
    if not pairing.matched:
        raise LoadError(_no_match(runs))
    repeat = is_retest(runs, retest)
    cmp = compare(pairing, n_boot, bootstrap_seed)
    flags = check.all_flags(runs, pairing, repeat)
    rrows = retest_mod.retest(cmp) if repeat else []
    out_dir = make_out(out)
    files = {}
    if plots:
        from sim2d3d.compare.plots import write_plots

        files.update({p.stem: p for p in write_plots(out_dir, cmp)})
    files["compare_csv"] = write_text(out_dir / "compare.csv", table.to_csv(table.rows(cmp, rrows)))
    files["compare_runs"] = write_text(out_dir / RUNS_FILE, runs_json(runs, out_dir))
    pictures = [p.name for k, p in files.items() if k not in ("compare_csv", "compare_runs")]
    md = markdown(runs, cmp, flags, rrows, pictures, [folder_text(r, out_dir) for r in runs])
    files["compare_md"] = write_text(out_dir / "compare.md", md)
    return Written(cmp, tuple(runs), tuple(flags), tuple(rrows), files)
