"""Tolerance per scene (issue 12 §4): the 50 % crossing estimator, its bootstrap, px -> mm, the table."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from scipy.optimize import minimize

from sim2d3d.camera import T_world_cam_look_at, intrinsics, project
from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.table_scale import mm_per_px_at
from sim2d3d.sweep.tolerance import (ABOVE, BELOW, OK, TOO_FEW, Counts, counts, estimate, fit_logistic,
                                     observed_bracket)
from sim2d3d.sweep.tolerance_table import axis_of, tolerance_rows

C_TRUE, SCALE = 15.0, 4.0  # p(m) = 1 / (1 + exp((m - c) / s))
MAGS = np.arange(0.0, 41.0, 4.0)


def simulate(seed: int, per_level: int = 30, c: float = C_TRUE, s: float = SCALE):
    rng = np.random.default_rng(seed)
    m = np.repeat(MAGS, per_level)
    return m, rng.random(m.size) < 1.0 / (1.0 + np.exp((m - c) / s))


def firth_scipy(c: Counts) -> np.ndarray:
    """Firth-penalised logistic MLE by direct minimisation (independent of the module's Newton solver)."""
    X = np.stack([np.ones_like(c.magnitude), c.magnitude], 1)

    def nll(t):
        eta = X @ t
        p = 1.0 / (1.0 + np.exp(-eta))
        ll = np.sum(c.successes * eta - c.episodes * np.logaddexp(0.0, eta))
        info = X.T @ (X * (c.episodes * p * (1 - p))[:, None])
        return -(ll + 0.5 * np.linalg.slogdet(info)[1])

    return minimize(nll, [0.0, 0.0], method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-12, "maxiter": 4000}).x


def test_fit_is_the_firth_penalised_mle():
    c = counts(*simulate(3))
    fit = fit_logistic(c)
    a, b = firth_scipy(c)
    assert fit.a == pytest.approx(a, abs=1e-4) and fit.b == pytest.approx(b, abs=1e-5)


def test_crossing_of_a_known_logistic_and_bootstrap_coverage_over_50_replicates():
    estimates, covered = [], 0
    for rep in range(50):
        t = estimate(counts(*simulate(1000 + rep)), n_boot=400, seed=rep)
        assert t.status == OK
        estimates.append(t.crossing)
        covered += t.ci_low <= C_TRUE <= t.ci_high
        assert t.ci_low < t.crossing < t.ci_high
    err = np.array(estimates) - C_TRUE
    assert np.max(np.abs(err)) < 3.0  # the sd of the estimate here is about 0.8 px
    assert abs(np.mean(err)) < 0.5
    assert covered >= 42, f"95% interval covered the true crossing in {covered}/50 replicates"


def test_never_below_half_in_range_is_above_max():
    m, s = simulate(5, c=200.0)
    t = estimate(counts(m, s), n_boot=200)
    assert t.status == ABOVE and t.crossing is None and t.ci_high == math.inf


def test_already_below_half_at_the_smallest_magnitude_is_below_min():
    m, s = simulate(6, c=-20.0)
    t = estimate(counts(m, s), n_boot=200)
    assert t.status == BELOW and t.crossing is None and t.ci_low == -math.inf


def test_too_few_episodes_or_one_magnitude():
    m, s = simulate(7, per_level=1)  # 11 episodes: enough
    assert estimate(counts(m[:9], s[:9])).status == TOO_FEW
    assert estimate(counts(np.full(40, 5.0), np.ones(40, bool))).status == TOO_FEW
    assert estimate(counts([], [])).status == TOO_FEW


def test_increasing_success_is_flat_at_the_pooled_rate():
    m = np.repeat([0.0, 10.0, 20.0], 10)
    s = np.concatenate([np.zeros(10), np.ones(20)]).astype(bool)  # 0 %, 100 %, 100 %
    fit = fit_logistic(counts(m, s))
    assert fit.b == 0.0 and fit.p(0.0) == pytest.approx(20 / 30)
    assert estimate(counts(m, s)).status == ABOVE


def test_clean_step_crossing_lies_in_the_bracket_and_the_interval_spans_it():
    c = Counts(np.array([0.0, 5.0, 10.0, 20.0]), np.array([8.0, 8.0, 0.0, 0.0]), np.full(4, 8.0))
    t = estimate(c)
    assert observed_bracket(c) == (5.0, 10.0)
    assert t.status == OK and 5.0 < t.crossing < 10.0
    assert t.ci_low <= 5.0 and t.ci_high >= 10.0


def test_bootstrap_is_deterministic_per_seed_and_label():
    c = counts(*simulate(9))
    a, b = estimate(c, seed=1, label="x"), estimate(c, seed=1, label="x")
    assert a == b
    other = estimate(c, seed=2, label="x")
    assert (other.ci_low, other.ci_high) != (a.ci_low, a.ci_high)
    assert other.crossing == a.crossing  # the point estimate does not depend on the seed


def test_mm_per_px_matches_an_independent_pinhole_computation():
    W, H = 640, 480
    K = intrinsics(50.0, W, H)
    T = T_world_cam_look_at(np.array([1.3, 0.4, 0.9]), np.array([0.4, 0.0, 0.0]))
    pixel = np.array([350.0, 300.0])
    scale = mm_per_px_at(K, T, pixel, 0.0)
    # the table point at `pixel`, found by bisection along the ray with `project` only
    d = np.linalg.inv(K) @ np.array([*pixel, 1.0])
    lo, hi = 0.0, 10.0
    for _ in range(200):
        z = 0.5 * (lo + hi)
        p = T[:3, :3] @ (d * z) + T[:3, 3]
        lo, hi = (z, hi) if p[2] > 0.0 else (lo, z)
    assert abs(p[2]) < 1e-9
    # a 1 mm step across the line of sight (camera x axis) at that point, in pixels
    step = 1e-3 * T[:3, 0]
    uv, _ = project(np.stack([p, p + step]), K, T)
    px_per_mm = np.linalg.norm(uv[1] - uv[0])
    assert scale == pytest.approx(1.0 / px_per_mm, rel=1e-3)


def _record(scene, seed, fam, mag, success, assist=None):
    sweep = {"policy.error": fam, "policy.error_px": mag}
    if assist is not None:
        sweep["execution.assist"] = assist
    return EpisodeResult(scene=scene, seed=seed, success=success, sweep=sweep, key=f"{scene}/{seed}/{fam}/{mag}/{assist}",
                         config={"policy": {"error": fam, "error_px": mag, "noise_px": 0.0}})


def test_any_other_swept_key_is_a_grouping_column():
    recs = [_record("a", i, "offset", m, (i + m) % 3 != 0 if m < 15 else i % 5 == 0, assist)
            for assist in ("literal", "refined") for m in (0.0, 10.0, 20.0) for i in range(12)]
    keys = ("policy.error", "policy.error_px", "execution.assist")
    assert axis_of(keys).extra_keys == ("execution.assist",)
    rows = tolerance_rows(recs, keys, scales={"a": 2.0}, n_boot=100)
    assert [(r["scene"], r["family"], r["execution.assist"]) for r in rows] == [("a", "offset", "literal"),
                                                                               ("a", "offset", "refined")]
    for r in rows:
        assert r["episodes"] == 36
        if r["status"] == OK:
            assert r["crossing_mm"] == pytest.approx(2.0 * r["crossing_px"])
    alone = tolerance_rows([r for r in recs if r.sweep["execution.assist"] == "refined"], keys, {"a": 2.0}, 100)
    assert alone[0] == rows[1]  # a group's row does not depend on the other groups


def test_noise_px_sweep_is_the_gaussian_family():
    recs = [EpisodeResult(scene="a", seed=i, success=i % 4 != 0 or m == 0, sweep={"policy.noise_px": m}, key=f"{i}/{m}",
                          config={"policy": {"error": "none", "noise_px": m}}) for m in (0.0, 5.0) for i in range(8)]
    rows = tolerance_rows(recs, ("policy.noise_px",), scales={}, n_boot=50)
    assert [(r["family"], r["magnitude_key"], r["mm_per_px"]) for r in rows] == [("gaussian", "policy.noise_px", None)]
    assert axis_of(("policy.seed_offset",)) is None


def test_summarize_a_tiny_real_sweep_writes_the_table_and_the_plot(tmp_path):
    from sim2d3d.sweep.__main__ import main
    from sim2d3d.sweep.store import load_records

    out = tmp_path / "sw"
    assert main(["scenes=[press_button]", "seeds=0:4", "policy.error=[offset]", "policy.error_px=[0,20,60]",
                 "workers=1", "progress=false", f"out={out}"]) == 0
    first = (out / "tolerance.csv").read_text()
    assert main(["summarize", str(out)]) == 0
    assert (out / "tolerance.csv").read_text() == first  # seeded: the same table again
    assert (out / "tolerance.png").stat().st_size > 1000
    md = (out / "summary.md").read_text()
    assert "## Tolerance per scene" in md and "| press_button | offset |" in md and "tolerance.png" in md
    (row,) = list(csv.DictReader(first.splitlines()))
    recs = load_records(out / "episodes.jsonl").values()
    expect = ";".join(f"{m:g}:{sum(r.success for r in recs if r.sweep['policy.error_px'] == m)}/4" for m in (0.0, 20.0, 60.0))
    assert row["rates"] == expect and row["episodes"] == "12"
    assert float(row["mm_per_px"]) > 0
    if row["status"] == OK:
        assert float(row["crossing_mm"]) == pytest.approx(float(row["crossing_px"]) * float(row["mm_per_px"]), rel=1e-3)


def test_a_records_scale_is_from_the_camera_it_was_seen_from():
    """A record before schema 5 with no camera in its config was seen from front (then every scene's own);
    since, from the scene's own (near): the mm/px of each is its camera's, near's finer than front's."""
    from sim2d3d.results import EpisodeResult
    from sim2d3d.sweep.table_scale import record_camera, record_mm_per_px

    gt = {"box": [400, 400, 500, 500], "trace": [[450, 450], [600, 500], [650, 550]]}
    old = EpisodeResult("put_in_bowl", 1, ground_truth=gt, config={"camera": ""}, schema=4)
    new = old.replace(schema=5)
    named = old.replace(config={"camera": "side"})
    assert [record_camera(r) for r in (old, new, named)] == ["front", "", "side"]
    front, near = record_mm_per_px(old), record_mm_per_px(new)
    assert front == pytest.approx(record_mm_per_px(new.replace(config={"camera": "front"})))
    assert 1.3 < front / near < 2.5
