"""Small statistics for sweep tables: Wilson score interval, point-biserial and Spearman correlation.

Implemented with numpy (checked against scipy.stats in tests/test_sweep_stats.py); p-values use
the t distribution with n - 2 degrees of freedom, as scipy does.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

Z95 = 1.959963984540054  # scipy.stats.norm.ppf(0.975)


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval (no continuity correction) of a binomial proportion; (nan, nan) for n=0."""
    if n <= 0:
        return (math.nan, math.nan)
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in [0, {n}], got {successes}")
    p = successes / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


class Correlation(NamedTuple):
    r: float | None  # None: undefined (fewer than 3 points, or a constant variable)
    p: float | None
    n: int


def _t_pvalue(r: float, n: int) -> float:
    from scipy.stats import t as student_t

    if abs(r) >= 1.0:
        return 0.0
    tval = r * math.sqrt((n - 2) / (1.0 - r * r))
    return float(2.0 * student_t.sf(abs(tval), n - 2))


def pearson(x: Sequence[float], y: Sequence[float]) -> Correlation:
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(x)
    if n != len(y):
        raise ValueError("x and y differ in length")
    if n < 3:
        return Correlation(None, None, n)
    dx, dy = x - x.mean(), y - y.mean()
    sxx, syy = float(dx @ dx), float(dy @ dy)
    if sxx <= 0 or syy <= 0:
        return Correlation(None, None, n)
    r = float(np.clip((dx @ dy) / math.sqrt(sxx * syy), -1.0, 1.0))
    return Correlation(r, _t_pvalue(r, n), n)


def point_biserial(binary: Sequence[bool], values: Sequence[float]) -> Correlation:
    """Point-biserial correlation of a 0/1 outcome with a continuous value (Pearson's r)."""
    return pearson(np.asarray(binary, float), values)


def rank_average(x: Sequence[float]) -> np.ndarray:
    """1-based ranks, ties given their average rank."""
    x = np.asarray(x, float)
    order = np.argsort(x, kind="mergesort")
    ranks = np.empty(len(x), float)
    xs = x[order]
    i = 0
    while i < len(x):
        j = i
        while j + 1 < len(x) and xs[j + 1] == xs[i]:
            j += 1
        ranks[order[i : j + 1]] = 0.5 * (i + j) + 1.0
        i = j + 1
    return ranks


def spearman(x: Sequence[float], y: Sequence[float]) -> Correlation:
    """Spearman's rho (Pearson on average ranks)."""
    return pearson(rank_average(x), rank_average(y))
