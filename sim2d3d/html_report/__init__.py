"""A static HTML report of a sweep or a comparison: `python -m sim2d3d.report DIR [out=DIR/report]`.

One self-contained ``report.html`` (inline CSS and JS, no network: it works from file://) with the
folder's tables (summary, correlations, tolerance, compare: as the sweep / compare wrote them,
sortable), its plots, and a gallery of every episode (prompt image, overlay, video when sampled, raw
answers, parse / lift / skill flags, metrics, failure, subgoals) filterable by run, scene, failure,
success and swept value through the URL hash (``report.html#failure=invalid_output&page=2``),
50 cards a page. Pictures are copied next to the page and downscaled into thumbnails.

What it leaves out is listed at the top of the page and given to `log`, one line each: lines of
episodes.jsonl that are not records (`file:line: field 'success' must be a bool ...`), run folders a
compare folder names that are gone, files that are links to outside their folder (never copied).
Every file is written whole or not at all; any text (lone surrogates included) can be written.

Modules: :mod:`.data` (what the folder holds), :mod:`.episodes` (gallery entries, thumbnails),
:mod:`.page` (the HTML; templates ``template.html``, ``report.css``, ``report.js`` ship as package data).
"""

from __future__ import annotations

from pathlib import Path

from sim2d3d.html_report.data import ReportError, load_source
from sim2d3d.html_report.page import PER_PAGE, render
from sim2d3d.report.files import check_out, make_out, write_text

REPORT = "report.html"

__all__ = ["REPORT", "ReportError", "sweep_report", "write_report"]


def write_report(folder, out=None, per_page: int = PER_PAGE, log=None) -> Path:
    """Writes out/report.html (default out: folder/report) for a sweep or compare folder; returns its
    path. What it left out goes to `log` (one line each). `ReportError` / `OutError`: one line."""
    if int(per_page) < 1:
        raise ReportError(f"per_page= must be >= 1, got {per_page}")
    out = Path(folder) / "report" if out is None else out
    check_out(out)
    src = load_source(folder)
    out_dir = make_out(out)
    page = render(src, out_dir, per_page)
    path = write_text(out_dir / REPORT, page.html)
    for line in page.problems if log is not None else ():
        log(f"left out: {line}")
    return path


def sweep_report(folder, log) -> Path | None:
    """The report at the end of a sweep (``report=true``): a failure is one `log` line, never the sweep's."""
    try:
        path = write_report(folder, log=log)
    except Exception as e:  # noqa: BLE001 - the records and summaries are written already
        log(f"report: not written ({type(e).__name__}: {e})")
        return None
    log(f"report: {path}")
    return path
