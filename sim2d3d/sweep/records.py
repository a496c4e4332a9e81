"""A sweep's records as `EpisodeResult`s, and the order of its groups' swept values.

Shared by the summary tables, the plots and the tolerance table (:mod:`sim2d3d.sweep.summary`,
:mod:`~sim2d3d.sweep.plots`, :mod:`~sim2d3d.sweep.tolerance_table`), which read the same records.
"""

from __future__ import annotations

from typing import Iterable

from sim2d3d.results import EpisodeResult

ALL = "ALL"
"""The scene (or swept value) of a row over all of them."""


def as_results(records: Iterable) -> list[EpisodeResult]:
    """`EpisodeResult`s as they are; dict records (older callers, files) read once with `from_dict`."""
    return [r if isinstance(r, EpisodeResult) else EpisodeResult.from_dict(r) for r in records]


def sort_key(v):
    """Orders swept values: numbers by value first, then everything else by its text."""
    return (0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))
