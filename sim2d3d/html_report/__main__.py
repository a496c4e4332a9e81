"""`python -m sim2d3d.report DIR [out=DIR/report] [per_page=50]` (also `python -m sim2d3d.html_report`)

Writes a static, self-contained HTML report (report.html, with its pictures next to it) of a sweep
folder (python -m sim2d3d.sweep) or a compare folder (python -m sim2d3d.compare): tables, plots and
a filterable, paged gallery of the episodes. Open it from disk in any browser; filters are in the
URL hash, e.g. report.html#scene=wipe_table&success=false.

Exit status: 0 written, 2 bad arguments or a folder that is neither (one line on stderr).
"""

from __future__ import annotations

import os
import sys

KEYS = ("out", "per_page")


def parse(argv: list[str]) -> tuple[str, str | None, int]:
    """(folder, out, per_page) of a command line, checked, nothing read or written; ReportError says what is wrong."""
    from sim2d3d.html_report import ReportError

    argv = [a for a in argv if a not in ("-h", "--help")]
    is_dir = [("=" not in a or os.path.isdir(a)) for a in argv]  # a folder may have "=" in its name
    dirs = [a for a, d in zip(argv, is_dir) if d]
    opts = dict(a.split("=", 1) for a, d in zip(argv, is_dir) if not d)
    bad = sorted(set(opts) - set(KEYS))
    if bad or len(dirs) != 1:
        raise ReportError(f"unknown key(s) {bad}; keys: {', '.join(KEYS)}" if bad
                          else f"give one sweep or compare folder, got {len(dirs)}")
    try:
        per_page = int(opts.get("per_page", 50))
    except ValueError:
        raise ReportError(f"per_page= expects an integer, got {opts['per_page']!r}") from None
    return dirs[0], opts.get("out"), per_page


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0 if argv else 2
    from sim2d3d.html_report import ReportError, write_report

    try:
        path = write_report(*parse(argv))
    except ReportError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {path} (open it in a browser: file://{path.resolve()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
