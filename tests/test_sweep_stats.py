"""Sweep statistics against scipy.stats: Wilson interval, point-biserial r, Spearman rho."""

import math

import numpy as np
import pytest
from scipy import stats

from sim2d3d.sweep.stats import point_biserial, rank_average, spearman, wilson_interval


@pytest.mark.parametrize("k,n", [(0, 1), (1, 1), (0, 10), (3, 10), (10, 10), (17, 50), (49, 50), (500, 1000)])
def test_wilson_matches_scipy(k, n):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(ci.low, abs=1e-12)
    assert hi == pytest.approx(ci.high, abs=1e-12)


def test_wilson_by_hand_and_edges():
    # statsmodels' formula written out: centre (k + z^2/2) / (n + z^2), half z sqrt(n p q + z^2/4) / (n + z^2)
    k, n, z = 7, 20, stats.norm.ppf(0.975)
    p = k / n
    centre = (k + z * z / 2) / (n + z * z)
    half = z * math.sqrt(n * p * (1 - p) + z * z / 4) / (n + z * z)
    assert wilson_interval(k, n) == pytest.approx((centre - half, centre + half), abs=1e-12)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_correlations_match_scipy():
    rng = np.random.default_rng(0)
    x = rng.normal(size=80)
    y = (x + rng.normal(size=80) > 0.2)
    xr = np.round(x, 1)  # ties
    pb = point_biserial(y, xr)
    ref = stats.pointbiserialr(y, xr)
    assert pb.r == pytest.approx(ref.statistic, abs=1e-12) and pb.p == pytest.approx(ref.pvalue, rel=1e-9)
    sp = spearman(xr, y)
    ref = stats.spearmanr(xr, y)
    assert sp.r == pytest.approx(ref.statistic, abs=1e-12) and sp.p == pytest.approx(ref.pvalue, rel=1e-9)
    assert np.array_equal(rank_average(xr), stats.rankdata(xr))
    assert sp.n == pb.n == 80


def test_correlation_undefined():
    assert point_biserial([True] * 5, [1, 2, 3, 4, 5]).r is None  # constant outcome
    assert spearman([1, 2], [0, 1]).r is None  # too few points
    assert point_biserial([], []).n == 0
