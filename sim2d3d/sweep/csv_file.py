"""The sweep's CSV files: cells formatted one way (also in summary.md), each file written whole."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path


def fmt_cell(v, digits=4) -> str:
    """A table cell: blank for None / nan / inf, floats rounded to `digits` (significant ones from 1e4 up)."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        return "" if not math.isfinite(v) else f"{v:.{digits}g}" if abs(v) >= 1e4 else f"{round(v, digits)}"
    return str(v)


def write_csv(path: Path, header: list[str], table: list[list]) -> None:
    """Writes `header` and `table` (cells by `fmt_cell`) to `path` through a temporary file (never half written)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in table:
        w.writerow([fmt_cell(v) for v in row])
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(buf.getvalue())
    tmp.replace(path)
