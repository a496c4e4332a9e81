"""Does the open-loop metric predict success? Its correlation with success over a sweep's records.

Point-biserial r and Spearman rho (with p-values) of each registered metric with success, over the
episodes whose answer has that metric (parsed answers); overall and, with several scenes, per scene.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

from sim2d3d.metrics.registry import registered
from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.records import ALL, as_results
from sim2d3d.sweep.stats import point_biserial, spearman


def metric_names() -> list[str]:
    """The registered open-loop metrics, box ones first (the summary's metric columns)."""
    return [m.name for needs in ("box", "trace") for m in registered(needs)]


def metric_pairs(records: Sequence[EpisodeResult], name: str) -> list[tuple[bool, float]]:
    """(success, value) of the episodes whose record has a finite value of metric `name`."""
    pairs = []
    for r in records:
        v = r.metrics.get(name)
        if v is not None and math.isfinite(float(v)):
            pairs.append((bool(r.success), float(v)))
    return pairs


def correlations(records: Iterable, by_scene: bool = True) -> list[dict]:
    """Point-biserial and Spearman correlation of each metric with success (parsed answers only)."""
    records = as_results(records)
    scopes = [(ALL, records)]
    if by_scene:
        scenes = sorted({r.scene for r in records})
        if len(scenes) > 1:
            scopes += [(s, [r for r in records if r.scene == s]) for s in scenes]
    out = []
    for scope, rs in scopes:
        for m in metric_names():
            pairs = metric_pairs(rs, m)
            succ = [p[0] for p in pairs]
            vals = [p[1] for p in pairs]
            pb = point_biserial(succ, vals)
            sp = spearman(vals, succ)
            out.append({"scope": scope, "metric": m, "n": len(pairs), "success_rate": (sum(succ) / len(succ)) if succ else None,
                        "point_biserial_r": pb.r, "point_biserial_p": pb.p, "spearman_rho": sp.r, "spearman_p": sp.p})
    return out
