"""episodes.parquet: a sweep's records as one table (one row per episode) for pandas / polars / DuckDB.

Columns are the record's fields (`EpisodeResult.to_dict`) flattened with dotted names: ``scene``,
``seed``, ``success``, ``failure``, ``metrics.iou``, ``parse.failure``, ``config.policy.noise_px``,
``sweep.<swept key>`` (a swept key keeps its dots: ``sweep.policy.noise_px``). Lists, empty dicts
and columns whose values mix types are JSON text. Order: the record's field order, dict keys
sorted within a field, so two sweeps of the same scenes name and order their columns alike.
Types: bool / int64 / float64 / string, null for ``None``; ``_absent`` (JSON text, null when
empty) lists the columns a row's record does not have, so reading the file back
(:func:`read_records`) gives the records that were written, field for field.

Each column's field carries its record path (``sim2d3d.path``) and whether it is JSON text
(``sim2d3d.json``). pyarrow is optional (``pip install 'sim2d3d[table]'``): without it the file is
not written and :func:`write_table` says so once.
"""

from __future__ import annotations

import dataclasses
import json
import os
import sys
from pathlib import Path
from typing import Iterable

from sim2d3d.results import EpisodeResult, ExecutionInfo, Geometry2D, ParseInfo
from sim2d3d.results.jsonsafe import utf8_text

FILE = "episodes.parquet"
ABSENT = "_absent"
NO_PYARROW = ("episodes.parquet not written: pyarrow is not installed "
              "(pip install 'sim2d3d[table]', or pip install pyarrow)")
UNSPLIT = ("sweep",)  # dict fields whose keys are dotted names already: one column per key
FLOAT_PREFIXES = ("metrics.", "timings_s.")  # all-null columns of these are float64, not string
INT_COLUMNS = ("success_round",)  # an all-null column of these is int64, not string
NESTED = {"parse": ParseInfo, "ground_truth": Geometry2D, "prediction": Geometry2D, "execution": ExecutionInfo}
_said = False


def _leaves(value, path: tuple, out: dict) -> None:
    if isinstance(value, dict) and value and not (len(path) == 1 and path[0] in UNSPLIT):
        for k in sorted(value, key=str):
            _leaves(value[k], path + (str(k),), out)
    elif isinstance(value, dict) and value and path[0] in UNSPLIT:
        for k in sorted(value, key=str):
            out[path + (str(k),)] = value[k]
    else:
        out[path] = value


def flatten(record: EpisodeResult) -> dict[tuple, object]:
    """The record's leaves by path (tuples of keys); lists and empty dicts are leaves, and a nested
    record part that is None (`parse`, `execution`, ...) has none (its columns are absent)."""
    out: dict = {}
    for name, value in record.to_dict().items():
        if not (name in NESTED and value is None):
            _leaves(value, (name,), out)
    return out


def _base_paths() -> list[tuple]:
    """The columns every table has, in record order: scalar fields and the nested parts' fields."""
    paths = []
    for f in dataclasses.fields(EpisodeResult):
        if f.name in NESTED:
            paths += [(f.name, sub) for sub in NESTED[f.name]._fields]
        elif f.name != "extra" and f.default_factory is not dict:  # dict fields: their keys' columns
            paths.append((f.name,))
    return paths


def _kind(values: list) -> str:
    """bool | int | float | string | json: the narrowest type holding every non-null value."""
    present = [v for v in values if v is not None]
    if any(isinstance(v, (list, tuple, dict)) for v in present):
        return "json"
    if present and all(isinstance(v, bool) for v in present):
        return "bool"
    if present and all(isinstance(v, int) and not isinstance(v, bool) and abs(v) < 2 ** 63 for v in present):
        return "int"
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return "float"
    if all(isinstance(v, str) for v in present):
        return "string"
    return "json"


def _column_paths(flat: list[dict]) -> list[tuple]:
    """The base columns and every path of any row: grouped by top-level field (record order, then
    unknown fields as they appear), sorted within a field."""
    tops: dict[str, set] = {f.name: set() for f in dataclasses.fields(EpisodeResult) if f.name != "extra"}
    for path in _base_paths():
        tops.setdefault(path[0], set()).add(path)
    for row in flat:
        for path in row:
            tops.setdefault(path[0], set()).add(path)
    return [p for t in tops for p in sorted(tops[t])]


def column_name(path: tuple) -> str:
    return ".".join(path)


def build_table(records: Iterable[EpisodeResult]):
    """The pyarrow Table of `records` (one row each, in the given order)."""
    import pyarrow as pa

    flat = [flatten(r) for r in records]
    paths = _column_paths(flat)
    fields, arrays = [], []
    for path in paths:
        values = [row.get(path) for row in flat]
        kind = _kind(values)
        if kind == "string" and all(v is None for v in values) and column_name(path).startswith(FLOAT_PREFIXES):
            kind = "float"
        if kind == "string" and all(v is None for v in values) and column_name(path) in INT_COLUMNS:
            kind = "int"
        meta = {"sim2d3d.path": json.dumps(list(path)), "sim2d3d.json": "1" if kind == "json" else "0"}
        if kind == "json":
            values = [None if v is None else json.dumps(v, sort_keys=True) for v in values]
        elif kind == "string":  # a lone surrogate (a cut escape in an answer) is no UTF-8
            values = [None if v is None else utf8_text(v) for v in values]
        pa_type = {"bool": pa.bool_(), "int": pa.int64(), "float": pa.float64()}.get(kind, pa.string())
        fields.append(pa.field(utf8_text(column_name(path)), pa_type, metadata=meta))
        arrays.append(pa.array([float(v) if kind == "float" and v is not None else v for v in values], pa_type))
    absent = [[f.name for f, p in zip(fields, paths) if p not in row] for row in flat]
    fields.append(pa.field(ABSENT, pa.string(), metadata={"sim2d3d.path": "[]", "sim2d3d.json": "1"}))
    arrays.append(pa.array([json.dumps(a) if a else None for a in absent], pa.string()))
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata={"sim2d3d.table": "episodes"}))


def write_table(out_dir, records: Iterable[EpisodeResult]) -> dict:
    """Writes out_dir/episodes.parquet (atomically); returns {"episodes_parquet": path}, or {} without pyarrow."""
    global _said
    try:
        import pyarrow.parquet as pq
    except ImportError:
        if not _said:
            print(NO_PYARROW, file=sys.stderr)
            _said = True
        return {}
    path = Path(out_dir) / FILE
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(build_table(records), tmp)
    os.replace(tmp, path)
    return {"episodes_parquet": path}


def _set(d: dict, path: list, value) -> None:
    for k in path[:-1]:
        d = d.setdefault(k, {})
    d[path[-1]] = value


def rows_to_dicts(table) -> list[dict]:
    """Record dicts (as `EpisodeResult.to_dict` made them) of a table written by :func:`build_table`."""
    cols = []
    for f in table.schema:
        meta = {k.decode(): v.decode() for k, v in (f.metadata or {}).items()}
        if f.name != ABSENT:
            cols.append((f.name, json.loads(meta["sim2d3d.path"]), meta.get("sim2d3d.json") == "1"))
    out = []
    for row in table.to_pylist():
        absent = set(json.loads(row[ABSENT])) if row.get(ABSENT) else set()
        d: dict = {}
        for name, path, is_json in cols:
            if name not in absent:
                v = row[name]
                _set(d, path, json.loads(v) if is_json and v is not None else v)
        out.append(d)
    return out


def fresh_table(folder) -> Path | None:
    """folder/episodes.parquet when it exists, pyarrow imports, and it is not older than episodes.jsonl."""
    from sim2d3d.sweep.store import EPISODES

    p, jsonl = Path(folder) / FILE, Path(folder) / EPISODES
    if not p.is_file() or (jsonl.is_file() and jsonl.stat().st_mtime_ns > p.stat().st_mtime_ns):
        return None
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return None
    return p


def read_records(folder) -> list[EpisodeResult] | None:
    """The records of folder/episodes.parquet (see :func:`fresh_table`), or None to read episodes.jsonl."""
    p = fresh_table(folder)
    if p is None:
        return None
    import pyarrow.parquet as pq

    try:
        return [EpisodeResult.from_dict(d) for d in rows_to_dicts(pq.read_table(p))]
    except (OSError, ValueError, KeyError, TypeError):  # unreadable or not ours: the jsonl is the truth
        return None
