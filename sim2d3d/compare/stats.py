"""Statistics of paired comparisons: Wilson interval, exact McNemar test, paired bootstrap interval.

- Wilson score interval (no continuity correction) of each run's success rate:
  :func:`sim2d3d.sweep.stats.wilson_interval`.
- Exact McNemar test of two runs' success on the same episodes: of the *discordant* pairs (one run
  succeeded, the other failed: b one way, c the other), b ~ Binomial(b + c, 1/2) when both runs
  succeed equally often; the two-sided p-value is ``min(1, 2 * P(X <= min(b, c)))`` (1 with no
  discordant pair), computed exactly in integers.
- Paired bootstrap of a mean difference: the episodes (pairs) are resampled with replacement
  `n_boot` times and the percentile interval of the resampled mean differences is reported; the
  generator is seeded, so the same data and seed give the same interval.
"""

from __future__ import annotations

import math
import zlib
from fractions import Fraction
from typing import NamedTuple, Sequence

import numpy as np

from sim2d3d.sweep.stats import wilson_interval

__all__ = ["wilson_interval", "mcnemar_exact", "McNemar", "paired_bootstrap", "Interval", "group_seed"]

BOOTSTRAP_CHUNK = 256  # resamples drawn at once (memory: chunk x n indices)


class McNemar(NamedTuple):
    b: int  # pairs where the first run succeeded and the second failed
    c: int  # pairs where the second run succeeded and the first failed
    p: float  # exact two-sided p-value


def mcnemar_exact(first: Sequence[bool], second: Sequence[bool]) -> McNemar:
    """Exact (binomial) McNemar test of paired binary outcomes."""
    if len(first) != len(second):
        raise ValueError(f"paired outcomes differ in length: {len(first)} != {len(second)}")
    b = sum(1 for x, y in zip(first, second) if x and not y)
    c = sum(1 for x, y in zip(first, second) if y and not x)
    n = b + c
    if n == 0:
        return McNemar(0, 0, 1.0)
    tail = sum(math.comb(n, k) for k in range(min(b, c) + 1))
    return McNemar(b, c, float(min(Fraction(1), Fraction(2 * tail, 2 ** n))))


class Interval(NamedTuple):
    estimate: float  # the mean difference on the data (nan: no pairs)
    low: float
    high: float
    n: int  # pairs


def group_seed(seed: int, label: str) -> np.random.SeedSequence:
    """The bootstrap seed of one comparison: the user's seed and the comparison's label, so adding a
    scene or a run to a comparison leaves the other intervals as they were (a label holding a lone
    surrogate, e.g. from a folder name that is not UTF-8, hashes its code units)."""
    return np.random.SeedSequence([int(seed), zlib.crc32(label.encode("utf-8", "surrogatepass"))])


def paired_bootstrap(diffs: Sequence[float], n_boot: int = 2000, seed=0, level: float = 0.95) -> Interval:
    """Percentile bootstrap interval of mean(`diffs`) (per-pair differences, resampled as pairs)."""
    d = np.asarray(diffs, float)
    n = len(d)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    if n_boot < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot}")
    rng = np.random.default_rng(seed)
    means = np.empty(n_boot)
    for start in range(0, n_boot, BOOTSTRAP_CHUNK):
        stop = min(n_boot, start + BOOTSTRAP_CHUNK)
        means[start:stop] = d[rng.integers(0, n, size=(stop - start, n))].mean(axis=1)
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(means, [tail, 100.0 - tail])
    return Interval(float(d.mean()), float(low), float(high), n)
