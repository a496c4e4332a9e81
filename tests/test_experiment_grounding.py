"""sim2d3d.train.experiment.grounding: the scene-prior IoU and the within-scene tracking correlation,
checked on records made here against independent computations (scipy, a brute-force IoU)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from sim2d3d.train.experiment import grounding as g


def _box_iou_grid(a, b, step=1.0):
    """Brute-force IoU: the share of grid points in both boxes over those in either."""
    xs = np.arange(0, 1000, step) + step / 2
    X, Y = np.meshgrid(xs, xs)
    ina = (X >= a[0]) & (X < a[2]) & (Y >= a[1]) & (Y < a[3])
    inb = (X >= b[0]) & (X < b[2]) & (Y >= b[1]) & (Y < b[3])
    return (ina & inb).sum() / max((ina | inb).sum(), 1)


def _episodes(rng, n=30, scenes=("a", "b"), follow=True, unreadable=0):
    """Records whose true box moves per episode; the answer follows it (with noise) or stays put."""
    out = []
    for s_i, scene in enumerate(scenes):
        for k in range(n):
            cx, cy = 300 + 200 * s_i + rng.uniform(-80, 80), 400 + rng.uniform(-80, 80)
            truth = [cx - 40, cy - 30, cx + 40, cy + 30]
            if k < unreadable:
                pred = None
            elif follow:
                px, py = cx + rng.normal(0, 5), cy + rng.normal(0, 5)
                pred = [px - 40, py - 30, px + 40, py + 30]
            else:
                pred = [260 + 200 * s_i, 370, 340 + 200 * s_i, 430]
            out.append({"scene": scene, "ground_truth": {"box": truth}, "prediction": {"box": pred} if pred else None})
    return out


def test_an_answer_that_follows_the_object_tracks_and_beats_its_prior():
    rng = np.random.default_rng(1)
    recs = _episodes(rng)
    prior = g.scene_prior([{"scene": r["scene"], "gt_box": json.dumps(r["ground_truth"]["box"])} for r in recs])
    got = g.check(recs, prior, "x")
    assert got.track_x > 0.9 and got.track_y > 0.9
    assert got.iou[1] > got.prior_iou[2]  # its interval above the prior's
    # the prior: each scene's mean box; its IoU against brute force on a grid
    for scene in ("a", "b"):
        boxes = np.array([r["ground_truth"]["box"] for r in recs if r["scene"] == scene])
        assert np.allclose(prior[scene], boxes.mean(0))
    want = np.mean([_box_iou_grid(prior[r["scene"]], r["ground_truth"]["box"]) for r in recs])
    assert got.prior_iou[0] == pytest.approx(want, abs=0.01)


def test_a_constant_answer_does_not_track_and_unreadable_answers_score_zero():
    rng = np.random.default_rng(2)
    recs = _episodes(rng, follow=False, unreadable=5)
    prior = g.scene_prior([{"scene": r["scene"], "gt_box": r["ground_truth"]["box"]} for r in recs])
    got = g.check(recs, prior, "x")
    assert np.isnan(got.track_x) and np.isnan(got.track_y)  # a constant has no correlation
    readable = [r for r in recs if r["prediction"]]
    want = sum(_box_iou_grid(r["prediction"]["box"], r["ground_truth"]["box"]) for r in readable) / len(recs)
    assert got.iou[0] == pytest.approx(want, abs=0.01) and got.episodes == len(recs)


def test_pearson_and_the_bootstrap_interval_against_scipy():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=40), rng.normal(size=40)
    b = a + 0.5 * b
    assert g.pearson(a, b) == pytest.approx(stats.pearsonr(a, b)[0], abs=1e-12)
    assert np.isnan(g.pearson([1, 2], [2, 3])) and np.isnan(g.pearson([1, 1, 1], [1, 2, 3]))
    v = rng.uniform(size=200)
    mean, lo, hi = g.mean_ci(v)
    ref = stats.bootstrap((v,), np.mean, n_resamples=4000, method="percentile", random_state=0).confidence_interval
    assert mean == pytest.approx(v.mean()) and lo < mean < hi
    assert lo == pytest.approx(ref.low, abs=0.01) and hi == pytest.approx(ref.high, abs=0.01)


def test_the_cli_names_its_keys(capsys):
    assert g.main(["set=nope", "out=x"]) == 2 and g.main(["oops"]) == 2 and g.main(["set=ood"]) == 2
    assert "usage" in capsys.readouterr().err
    assert g.parse(["out=x", "set=ood"]) == (Path("x"), "ood")
