"""Hostile inputs across tools (the classes of issue 22 beyond its examples): a record, answer or
command line of any content is a classified result or one error line, never a traceback."""

import json

import pytest

from sim2d3d.results import EpisodeResult
from sim2d3d.results.read import read_jsonl


def _jsonl(path, rows) -> str:
    path.write_text("".join(r if isinstance(r, str) else json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_the_parquet_table_takes_lone_surrogates_in_values_and_keys(tmp_path):
    """A record's string (a sweep key, an instruction typed as a non-UTF-8 byte, a dict key) may hold
    a lone surrogate; episodes.parquet stores it as U+FFFD instead of failing the summaries."""
    pq = pytest.importorskip("pyarrow.parquet")
    from sim2d3d.sweep.table import write_table

    rec = EpisodeResult("s", 1, success=True, key="s/\ud800", instruction="press \udcff",
                        attributes={"col\udc80": "x"}).to_dict()
    got = read_jsonl(_jsonl(tmp_path / "e.jsonl", [json.dumps(rec) + "\n"]))
    assert not got.skipped
    path = write_table(tmp_path, got.records)["episodes_parquet"]
    table = pq.read_table(path).to_pylist()[0]
    assert table["key"] == "s/\ufffd" and table["instruction"] == "press \ufffd"
    assert "attributes.col\ufffd" in table
