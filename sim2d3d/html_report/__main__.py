"""`python -m sim2d3d.report DIR [out=DIR/report] [per_page=50]` (also `python -m sim2d3d.html_report`)

Writes a static, self-contained HTML report (report.html, with its pictures next to it) of a sweep
folder (python -m sim2d3d.sweep) or a compare folder (python -m sim2d3d.compare): tables, plots and
a filterable, paged gallery of the episodes. Open it from disk in any browser; filters are in the
URL hash, e.g. report.html#scene=wipe_table&success=false.

  out=DIR       where report.html and its pictures go (default DIR/report; a folder, made when missing)
  per_page=N    cards per page (default 50)

What the report leaves out (lines of episodes.jsonl that are not records, run folders that are gone,
links to outside a run folder, which are never copied) is listed on the page and printed, one line each.

Exit status: 0 written, 2 bad arguments, an unusable out= or a folder that is neither, 1 a file that
could not be written (one line on stderr).
"""

from __future__ import annotations

import os
import sys

KEYS = ("out", "per_page")


def parse(argv: list[str]) -> tuple[str, str | None, int]:
    """(folder, out, per_page) of a command line, checked, nothing read or written; ReportError says what is wrong."""
    from sim2d3d.config.keys import nearest
    from sim2d3d.html_report import ReportError
    from sim2d3d.results.fields import printable

    argv = [a for a in argv if a not in ("-h", "--help")]
    is_dir = [("=" not in a or os.path.isdir(a)) for a in argv]  # a folder may have "=" in its name
    dirs = [a for a, d in zip(argv, is_dir) if d]
    pairs = [a.split("=", 1) for a, d in zip(argv, is_dir) if not d]
    opts = dict(pairs)
    bad = sorted(set(opts) - set(KEYS))
    if bad:
        guess = nearest(bad[0], KEYS)
        mean = f"; did you mean {' or '.join(g + '=' for g in guess)}?" if guess else ""
        raise ReportError(f"{printable(bad[0])}: not a key of python -m sim2d3d.report{mean} (keys: {', '.join(KEYS)})")
    if len(pairs) != len(opts):
        twice = next(k for k, _ in pairs if [p[0] for p in pairs].count(k) > 1)
        raise ReportError(f"{twice}: given twice to python -m sim2d3d.report; give each key once")
    if len(dirs) != 1:
        raise ReportError(f"give one sweep or compare folder, got {len(dirs)}")
    try:
        per_page = int(opts.get("per_page", 50))
    except ValueError:
        raise ReportError(f"per_page= expects an integer, got {printable(opts['per_page'])!r}") from None
    return dirs[0], opts.get("out"), per_page


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0 if argv else 2
    from sim2d3d.html_report import ReportError, write_report
    from sim2d3d.report.files import OutError
    from sim2d3d.results.fields import printable

    try:
        folder, out, per_page = parse(argv)
        path = write_report(folder, out, per_page, log=lambda line: print(printable(line, 2000)))
    except (ReportError, OutError) as e:
        print(f"error: {printable(str(e), 2000)}", file=sys.stderr)
        return 2
    except OSError as e:
        where = printable(str(e.filename)) if e.filename else "the report"
        print(f"error: cannot write {where}: {e.strerror or e}", file=sys.stderr)
        return 1
    shown = printable(str(path.resolve()))
    print(f"wrote {printable(str(path))} (open it in a browser: file://{shown})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
