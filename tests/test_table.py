"""episodes.parquet (sim2d3d.sweep.table): round trip, stable columns, typing, readers, no pyarrow."""

import json
import os
import sys

import pytest

from sim2d3d.compare.load import load_run
from sim2d3d.results import EpisodeResult, ExecutionInfo, Geometry2D, ParseInfo
from sim2d3d.sweep import table
from sim2d3d.sweep.store import EpisodeStore, load_records
from sim2d3d.sweep.summary import write_summaries

pq = pytest.importorskip("pyarrow.parquet", reason="pyarrow not installed (pip install -e '.[table]')")

SWEEP = ["scenes=push_to_target", "seeds=0:3", "workers=1", "policy=oracle", "progress=false", "plots=false",
         "sample_images=0", "render.width=160", "render.height=120"]


@pytest.fixture(scope="module")
def real_sweeps(tmp_path_factory):
    """Two tiny real sweeps whose results differ: oracle without noise and with 40 px noise."""
    from sim2d3d.sweep.runner import run_sweep

    root = tmp_path_factory.mktemp("table")
    for name, noise in (("clean", 0), ("noisy", 40)):
        run_sweep([*SWEEP, f"policy.noise_px=[{noise}]", f"out={root / name}"])
    return root


def _odd_records():
    """Records with the awkward cases: parts that are None, empty dicts, mixed types, untrusted text."""
    a = EpisodeResult("sa", 0, success=True, progress=1, metrics={"iou": 0.5, "dfd": None},
                      parse=ParseInfo("none", (), "norm1000"), prediction=Geometry2D([1, 2, 3, 4], None),
                      execution=ExecutionInfo("ok", 1.5, 3, 7), answers=("<script>x</script>", None),
                      config={"policy": {"noise_px": 8, "opts": {}}, "mixed": 1}, outcome={"xy": [0.1, 0.2]},
                      key="sa/seed=0/k=1", sweep={"policy.noise_px": 8, "k": 1}, subgoals={"reached": True, "placed": False},
                      extra={"later_field": [{"n": 1}]})
    b = EpisodeResult("sb", 1, failure="invalid_output", failure_detail="no box", metrics={"iou": None},
                      config={"policy": {"noise_px": 8.5}, "mixed": "two"}, attributes={"color": "red"},
                      key="sb/seed=1/k=x", sweep={"policy.noise_px": 8.5, "k": "x"})
    return [a, b]


def _rows(path):
    t = pq.read_table(path)
    return t, t.to_pylist()


def _check_round_trip(records, path):
    t, rows = _rows(path)
    assert len(rows) == len(records)
    json_cols = {f.name for f in t.schema if (f.metadata or {}).get(b"sim2d3d.json") == b"1"}
    for r, row in zip(records, rows):
        leaves = table.flatten(r)
        assert {table.column_name(p) for p in leaves} | set(json.loads(row["_absent"] or "[]")) | {"_absent"} \
            == set(row)
        for p, v in leaves.items():
            cell = row[table.column_name(p)]
            assert (json.loads(cell) if table.column_name(p) in json_cols and cell is not None else cell) == v
    back = table.read_records(path.parent)
    assert back is not None and [b.to_dict() for b in back] == [r.to_dict() for r in records]
    assert back == list(records)


def test_round_trip_of_awkward_records(tmp_path):
    records = _odd_records()
    table.write_table(tmp_path, records)
    _check_round_trip(records, tmp_path / table.FILE)
    t, rows = _rows(tmp_path / table.FILE)
    types = {f.name: str(f.type) for f in t.schema}
    assert types["success"] == "bool" and types["seed"] == "int64" and types["progress"] == "double"
    assert types["config.policy.noise_px"] == "double" and types["sweep.k"] == "string"  # 1 and "x": JSON
    assert rows[1]["sweep.k"] == '"x"' and rows[0]["config.mixed"] == "1"  # mixed int/str: JSON text
    assert rows[0]["answers"] == json.dumps(["<script>x</script>", None])
    assert rows[1]["parse.failure"] is None and "parse.failure" in json.loads(rows[1]["_absent"])
    assert rows[0]["metrics.dfd"] is None and "metrics.dfd" not in json.loads(rows[0]["_absent"])
    assert rows[0]["later_field"] == json.dumps([{"n": 1}]) and rows[0]["config.policy.opts"] == "{}"
    assert rows[0]["subgoals.reached"] is True and rows[0]["subgoals.placed"] is False


def test_real_sweep_round_trip_and_columns_stable(real_sweeps):
    names, types = [], []
    for name in ("clean", "noisy"):
        folder = real_sweeps / name
        records = sorted(load_records(folder / "episodes.jsonl").values(), key=lambda r: r.key)
        _check_round_trip(records, folder / table.FILE)
        t, rows = _rows(folder / table.FILE)
        for r, row in zip(records, rows):  # the columns docs/sweeps.md names, read against the record itself
            assert (row["scene"], row["seed"], row["success"], row["failure"]) == \
                (r.scene, r.seed, r.success, r.failure.value)
            assert row["metrics.iou"] == r.metrics["iou"] and row["parse.failure"] == r.parse.failure
            assert row["config.policy.noise_px"] == r.config["policy"]["noise_px"] == row["sweep.policy.noise_px"]
        names.append(t.schema.names)
        types.append([str(x) for x in t.schema.types])
    clean, noisy = (load_records(real_sweeps / n / "episodes.jsonl") for n in ("clean", "noisy"))
    assert [r.metrics["iou"] for r in clean.values()] != [r.metrics["iou"] for r in noisy.values()]
    assert names[0] == names[1] and types[0] == types[1]
    assert names[0][:5] == ["scene", "seed", "failure", "failure_detail", "success"] and names[0][-1] == "_absent"


def test_readers_use_a_fresh_table_and_ignore_a_stale_one(tmp_path):
    records = _odd_records()
    store = EpisodeStore(tmp_path)
    for r in records:
        store.append(r)
    store.close()
    flipped = [r.replace(success=not r.success) for r in records]
    table.write_table(tmp_path, flipped)  # newer than episodes.jsonl: readers take it
    assert [r.success for r in load_run(tmp_path).records] == [r.success for r in flipped]
    st = (tmp_path / table.FILE).stat()
    os.utime(tmp_path / "episodes.jsonl", ns=(st.st_atime_ns, st.st_mtime_ns + 10 ** 9))  # the jsonl moved on
    assert table.read_records(tmp_path) is None
    assert [r.success for r in load_run(tmp_path).records] == [r.success for r in records]


def test_without_pyarrow_the_rest_is_written_and_it_says_once(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # `import pyarrow` raises ImportError
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    monkeypatch.setattr(table, "_said", False)
    records = _odd_records()
    for _ in range(2):
        paths = write_summaries(tmp_path, records, plots=False)
    assert "episodes_parquet" not in paths and not (tmp_path / table.FILE).exists()
    assert (tmp_path / "summary.csv").stat().st_size > 0 and (tmp_path / "summary.md").stat().st_size > 0
    err = capsys.readouterr().err
    assert err.count("pyarrow is not installed") == 1 and "sim2d3d[table]" in err
    assert table.read_records(tmp_path) is None


def test_the_documented_pandas_example_runs_on_a_real_sweep(real_sweeps, monkeypatch, capsys):
    """The three lines of docs/sweeps.md, as written, on a sweep folder named `noise`; the means match the records."""
    pytest.importorskip("pandas")
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "docs" / "sweeps.md").read_text()
    snippet = readme.split("import pandas as pd", 1)[1].split("```", 1)[0]
    (real_sweeps / "noise").mkdir(exist_ok=True)  # one folder with both noise levels, as the sweep in docs/sweeps.md
    recs = [r for n in ("clean", "noisy") for r in load_records(real_sweeps / n / "episodes.jsonl").values()]
    table.write_table(real_sweeps / "noise", recs)
    monkeypatch.chdir(real_sweeps)
    ns: dict = {}
    exec("import pandas as pd" + snippet, ns)
    assert "sweep.policy.noise_px" in capsys.readouterr().out
    means = ns["df"].groupby(["scene", "sweep.policy.noise_px"])["success"].mean().to_dict()
    for (scene, noise), mean in means.items():
        ok = [r.success for r in recs if r.scene == scene and r.config["policy"]["noise_px"] == noise]
        assert mean == sum(ok) / len(ok)
    assert len(means) == len({(r.scene, r.config["policy"]["noise_px"]) for r in recs}) == 2
