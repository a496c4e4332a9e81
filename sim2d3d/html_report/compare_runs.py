"""Which run folders a compare folder compares: ``compare_runs.json`` (what `sim2d3d.compare` writes),
else the Runs table of an older compare.md.

A relative folder is resolved against the compare folder (the file that names it lives there); an
older compare.md wrote the folders as given on compare's command line, so those are tried against
the working directory too. A run whose folder is gone is a problem line, never silently left out.
Markdown cells are split on unescaped ``|`` only (a run named ``a|b`` stays one cell) and unescaped.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

from sim2d3d.compare.load import RUNS_FILE
from sim2d3d.results.fields import list_of, nullable, printable, record, text

MARKDOWN = "compare.md"
RUNS_JSON = record({"runs": list_of(record({"name": text, "folder": text, "absolute": nullable(text)},
                                           required=("name", "folder")))}, required=("runs",))


class NamedRun(NamedTuple):
    name: str
    folder: Path | None  # None: none of the places it was looked for is a folder
    written: str  # the folder as the file writes it


def md_cells(line: str) -> list[str]:
    """The cells of a markdown table row, split on unescaped `|`, backslash escapes undone."""
    cells, cur, i = [], [], 0
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    while i < len(body):
        c = body[i]
        if c == "\\" and i + 1 < len(body):
            cur.append(body[i + 1])
            i += 2
            continue
        if c == "|":
            cells.append("".join(cur).strip())
            cur = []
        else:
            cur.append(c)
        i += 1
    if "".join(cur).strip():
        cells.append("".join(cur).strip())
    return cells


def _folder(written: str, places: list[Path]) -> Path | None:
    try:
        p = Path(written).expanduser()
    except RuntimeError:  # ~user of no known user
        p = Path(written)
    candidates = [p] if p.is_absolute() else [base / p for base in places]
    return next((c for c in candidates if c.is_dir()), None)


def _from_json(folder: Path) -> list[NamedRun]:
    path = folder / RUNS_FILE
    try:
        data = RUNS_JSON(json.loads(path.read_bytes()), "$")
    except (ValueError, RecursionError) as e:  # not JSON, or not the runs list
        raise ValueError(f"{printable(str(path))}: not a compare runs list ({printable(str(e), 200)})") from None
    out = []
    for r in data["runs"]:
        found = _folder(r["folder"], [folder])
        if found is None and r.get("absolute"):
            found = _folder(r["absolute"], [])
        out.append(NamedRun(r["name"], found, r["folder"]))
    return out


def _from_markdown(folder: Path) -> list[NamedRun]:
    out, in_runs = [], False
    for line in (folder / MARKDOWN).read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith("## "):
            in_runs = line.strip() == "## Runs"
            continue
        cells = md_cells(line) if in_runs and line.startswith("|") else []
        if len(cells) < 2 or cells[0] == "run" or set(cells[0]) <= set("-: "):
            continue
        written = cells[1][1:-1] if len(cells[1]) > 1 and cells[1][0] == cells[1][-1] == "`" else cells[1]
        out.append(NamedRun(cells[0], _folder(written, [folder, Path.cwd()]), written))
    return out


def named_runs(folder: Path) -> list[NamedRun]:
    """The runs the compare folder `folder` names, in order (ValueError: a corrupt compare_runs.json)."""
    return _from_json(folder) if (folder / RUNS_FILE).is_file() else _from_markdown(folder)

