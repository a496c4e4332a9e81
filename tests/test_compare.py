"""python -m sim2d3d.compare: pairing, flags, tables, CLI errors, and an end-to-end run on real sweeps."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as sps

from sim2d3d.compare.__main__ import main
from sim2d3d.compare.load import load_runs
from sim2d3d.compare.pair import pair_runs
from sim2d3d.compare.write import run_compare
from sim2d3d.metrics.registry import METRICS, registered
from sim2d3d.results import EpisodeResult, Geometry2D
from sim2d3d.sweep.config import episode_key, stable_hash
from sim2d3d.sweep.store import EpisodeStore, iter_records

VERSIONS = {"sim2d3d": "0.1.0", "mujoco": "4.0.1", "mink": "1.3.0"}
BASE = {"policy": {"name": "oracle", "noise_px": 5.0, "preset": "default"}, "render": {"width": 640, "height": 480}}


def _record(scene, seed, success, dfd, swept=(), versions=VERSIONS, parsed=True):
    metrics = {"iou": max(0.0, 1 - dfd / 100), "dfd": dfd, "hd": dfd, "rmse": dfd / 2, "endpoint": dfd / 3}
    pred = Geometry2D([0, 0, 10, 10], [[0, 0], [5, 5]]) if parsed else None
    return EpisodeResult(scene, seed, success=success, metrics=metrics if parsed else {}, prediction=pred,
                         image_size=(640, 480), versions=dict(versions), key=episode_key(scene, seed, swept),
                         sweep=dict(swept))


def make_run(path: Path, records, base=BASE, swept_keys=()) -> Path:
    """A sweep folder written with the store's own writer (manifest included)."""
    store = EpisodeStore(path)
    try:
        store.check_manifest({"base_config": base, "base_hash": stable_hash(base), "swept_keys": list(swept_keys)})
        for r in records:
            store.append(r)
    finally:
        store.close()
    return path


def _policy(noise):
    return {**BASE, "policy": {**BASE["policy"], "noise_px": noise}}


@pytest.fixture
def three_runs(tmp_path):
    """Three runs on 2 scenes x 12 seeds: success falls and DFD rises with the noise."""
    rng = np.random.default_rng(0)
    runs = []
    for j, (noise, p) in enumerate([(0, 0.9), (10, 0.6), (40, 0.2)]):
        recs = [_record(sc, s, bool(rng.random() < p), float(10 + 30 * j + rng.normal(0, 3)))
                for sc in ("sa", "sb") for s in range(12)]
        runs.append(make_run(tmp_path / f"n{noise}", recs, _policy(noise)))
    return runs


def _csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_three_runs_tables_match_independent_computations(three_runs, tmp_path):
    w = run_compare([str(p) for p in three_runs], str(tmp_path / "out"), n_boot=500, bootstrap_seed=1)
    rows = _csv(w.files["compare_csv"])
    recs = {p.name: {(r.scene, r.seed): r for r in iter_records(p / "episodes.jsonl")} for p in three_runs}
    rate = {n: np.mean([r.success for r in v.values()]) for n, v in recs.items()}
    dfd = {n: np.mean([r.metrics["dfd"] for r in v.values()]) for n, v in recs.items()}
    got = {r["run_a"]: float(r["value"]) for r in rows if r["kind"] == "run" and r["scene"] == "ALL"
           and r["quantity"] == "success"}
    assert got == pytest.approx(rate)
    names = list(recs)
    rho = sps.spearmanr([-dfd[n] for n in names], [rate[n] for n in names]).statistic
    rank = {r["quantity"]: float(r["value"]) for r in rows if r["kind"] == "rank" and r["scene"] == "ALL"}
    assert rank["spearman_dfd"] == pytest.approx(rho)
    assert {f"spearman_{m.name}" for m in registered()} <= set(rank)  # every registered metric, none hard-coded
    pair = next(r for r in rows if r["kind"] == "pair" and r["scene"] == "ALL" and r["quantity"] == "success_diff"
                and r["run_a"] == "n0" and r["run_b"] == "n40")
    a = [recs["n0"][k].success for k in recs["n0"]]
    b = [recs["n40"][k].success for k in recs["n0"]]
    n01 = sum(x and not y for x, y in zip(a, b))
    n10 = sum(y and not x for x, y in zip(a, b))
    assert float(pair["p"]) == pytest.approx(sps.binomtest(n01, n01 + n10, 0.5).pvalue)
    assert float(pair["ci_low"]) <= float(pair["value"]) <= float(pair["ci_high"])
    assert not w.flags and not w.retest  # policies differ: not a retest, nothing flagged
    md = w.files["compare_md"].read_text()
    assert "n0 better than n40, p = " in md and "MMRV" in md and "`policy.noise_px`" in md
    again = run_compare([str(p) for p in three_runs], str(tmp_path / "again"), n_boot=500, bootstrap_seed=1)
    assert again.files["compare_csv"].read_text() == w.files["compare_csv"].read_text()  # deterministic


def test_unpaired_and_duplicate_episodes_are_listed(tmp_path):
    a = make_run(tmp_path / "a", [_record("s", k, True, 10.0) for k in range(5)])
    # b: seed 4 missing, seed 9 extra; sweeps a key a does not: two episodes of seed 0
    b_recs = [_record("s", k, k % 2 == 0, 20.0, swept=(("policy.noise_px", 5.0),)) for k in (1, 2, 3, 9)]
    b_recs += [_record("s", 0, True, 20.0, swept=(("policy.noise_px", v),)) for v in (5.0, 8.0)]
    b = make_run(tmp_path / "b", b_recs, swept_keys=("policy.noise_px",))
    pairing = pair_runs(load_runs([a, b]))
    assert [i[1] for i in pairing.matched] == [1, 2, 3]
    # a's seed 0 has no single partner in b (b holds two): unpaired in a, duplicate in b
    assert [i[1] for i in pairing.unpaired["a"]] == [0, 4] and [i[1] for i in pairing.unpaired["b"]] == [9]
    assert [i[1] for i in pairing.duplicates["b"]] == [0]
    w = run_compare([str(a), str(b)], str(tmp_path / "out"), n_boot=100, plots=False)
    kinds = {f.kind for f in w.flags}
    assert {"unpaired", "duplicates", "swept_keys"} <= kinds
    left = [(r["kind"], r["run_a"], r["episode"]) for r in _csv(w.files["compare_csv"]) if r["kind"] in
            ("unpaired", "duplicate")]
    assert ("unpaired", "a", "s/seed=4") in left and ("unpaired", "b", "s/seed=9") in left
    assert {("duplicate", "b", f"s/seed=0/policy.noise_px={v}") for v in (5.0, 8.0)} <= set(left)
    md = w.files["compare_md"].read_text()
    assert "Unpaired in a: 2" in md and "Duplicate in b: 2" in md


def test_version_and_config_mismatch_flagged(tmp_path):
    a = make_run(tmp_path / "a", [_record("s", k, True, 10.0) for k in range(4)])
    other = {**BASE, "render": {"width": 320, "height": 480}}
    b = make_run(tmp_path / "b", [_record("s", k, False, 10.0, versions={**VERSIONS, "sim2d3d": "0.2.0"})
                                  for k in range(4)], other)
    lost = _record("s", 4, False, 10.0, parsed=False, versions={}).replace(failure="error", run={"lost": "died"})
    make_run(tmp_path / "b", [lost], other)  # appended: its worker died (no versions reported)
    w = run_compare([str(a), str(b)], str(tmp_path / "out"), n_boot=100, plots=False)
    texts = [f.text for f in w.flags]
    assert any(f.kind == "lost" and "b: 1 episode" in f.text for f in w.flags)
    assert not any(f.kind == "versions" and "mixes" in f.text for f in w.flags)
    assert any(f.kind == "versions" and "0.2.0" in f.text for f in w.flags)
    assert any(f.kind == "config" and "render.width" in t and "320" in t for f, t in zip(w.flags, texts))
    assert not any("policy." in t for t in texts)  # the same policy: no policy key flagged


def test_retest_mode_on_identical_configs(tmp_path):
    base = {**BASE, "policy": {"name": "hf", "temperature": 0.7, "sample_seed": 0}}
    a = make_run(tmp_path / "a", [_record("s", k, k % 2 == 0, 10.0) for k in range(10)], base)
    b_base = {**base, "policy": {**base["policy"], "sample_seed": 1}}
    b = make_run(tmp_path / "b", [_record("s", k, k % 3 == 0, 12.0) for k in range(10)], b_base)
    w = run_compare([str(a), str(b)], str(tmp_path / "out"), n_boot=200, plots=False)
    assert not w.flags and len(w.retest) == 1
    r = w.retest[0]
    flips = sum((k % 2 == 0) != (k % 3 == 0) for k in range(10))
    d = np.array([float(k % 2 == 0) - float(k % 3 == 0) for k in range(10)])
    assert r.flips == flips and r.se_diff == pytest.approx(d.std(ddof=1) / np.sqrt(10))
    assert r.metric_abs["dfd"] == pytest.approx(2.0)
    assert "Test-retest" in w.files["compare_md"].read_text()
    forced = run_compare([str(a), str(b)], str(tmp_path / "o2"), n_boot=50, plots=False, retest="false")
    assert not forced.retest


def test_failed_answers_score_the_penalty(tmp_path):
    a = make_run(tmp_path / "a", [_record("s", k, True, 10.0) for k in range(3)])
    b = make_run(tmp_path / "b", [_record("s", k, False, 10.0, parsed=False) for k in range(3)])
    w = run_compare([str(a), str(b)], str(tmp_path / "out"), n_boot=50, plots=False)
    row = next(r for r in w.comparison.runs if r.run == "b")
    assert row.metrics == {m.name: pytest.approx(m.penalty) for m in registered()}
    assert w.comparison.pairs[0].metrics["dfd"].estimate == pytest.approx(10.0 - METRICS["dfd"].penalty)


def _one_line_error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "Traceback" not in err[0]
    return err[0]


def test_cli_bad_input_is_rc_2_with_one_line(tmp_path, capsys):
    a = make_run(tmp_path / "a", [_record("s", 0, True, 1.0)])
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "episodes.jsonl").write_text("")
    other = make_run(tmp_path / "other", [_record("t", 0, True, 1.0)])
    b = make_run(tmp_path / "b", [_record("s", 0, False, 1.0)])
    assert "no such folder" in _one_line_error(capsys, [str(a), str(tmp_path / "nope")])
    assert "no episodes" in _one_line_error(capsys, [str(a), str(tmp_path / "empty")])
    assert "at least two" in _one_line_error(capsys, [str(a)])
    assert "not a key of python -m sim2d3d.compare; did you mean bootstrap=" in _one_line_error(capsys, [str(a), str(b), "bootstraps=3"])
    assert "integer" in _one_line_error(capsys, [str(a), str(b), "bootstrap=many"])
    assert "[1, 100000]" in _one_line_error(capsys, [str(a), str(b), "bootstrap=0"])
    assert "retest" in _one_line_error(capsys, [str(a), str(b), "retest=maybe"])
    assert "every run" in _one_line_error(capsys, [str(a), str(other), f"out={tmp_path / 'o'}"])
    assert "more than once" in _one_line_error(capsys, [str(a), str(a)])
    assert main([]) == 2 and main(["--help"]) == 0


@pytest.fixture(scope="module")
def real_sweeps(tmp_path_factory):
    """Two tiny real sweeps: oracle without noise and with 40 px noise, 1 scene x 3 seeds."""
    from sim2d3d.sweep.runner import run_sweep

    root = tmp_path_factory.mktemp("real")
    for name, noise in (("clean", 0), ("noisy", 40)):
        res = run_sweep(["scenes=push_to_target", "seeds=0:3", "workers=1", "policy=oracle", f"policy.noise_px={noise}",
                         f"out={root / name}", "progress=false", "plots=false", "sample_images=0"])
        assert res.ran == 3
    return root


def test_end_to_end_cli_on_real_sweeps(real_sweeps, tmp_path):
    out = tmp_path / "cmp"
    proc = subprocess.run([sys.executable, "-m", "sim2d3d.compare", str(real_sweeps / "clean"),
                           str(real_sweeps / "noisy"), f"out={out}", "bootstrap=300", "bootstrap_seed=3"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "push_to_target:" in proc.stdout
    for f in ("compare.md", "compare.csv", "compare_success.png", "compare_diffs.png"):
        assert (out / f).stat().st_size > 0
    assert (out / "compare_success.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = _csv(out / "compare.csv")
    for name in ("clean", "noisy"):
        recs = list(iter_records(real_sweeps / name / "episodes.jsonl"))
        got = next(float(r["value"]) for r in rows if r["kind"] == "run" and r["run_a"] == name
                   and r["quantity"] == "iou")
        assert got == pytest.approx(np.mean([r.metrics["iou"] for r in recs]), abs=1e-9)
    md = (out / "compare.md").read_text()
    assert "## Verdicts" in md and "`policy.noise_px`: clean = 0.0, noisy = 40.0" in md
