"""Pairing episodes across runs by their identity: (scene, seed, swept setting).

The swept setting is the values of the swept keys every run shares (a key swept in one run only is
not part of the identity, so that run holds several episodes per identity: those are *duplicates*,
left out and listed). An identity is *matched* when every run has exactly one episode of it; every
comparison, pairwise or ranking, uses the matched episodes only, and every other episode is
listed as unpaired (missing in some run) or duplicate. Nothing is dropped silently.
"""

from __future__ import annotations

import json
from collections import defaultdict
from typing import NamedTuple, Sequence

from sim2d3d.compare.load import Run
from sim2d3d.results import EpisodeResult

ALL = "ALL"


def _sort_value(v):
    return (0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))


def identity_sort_key(ident: tuple):
    scene, seed, setting = ident
    return (scene, int(seed), [(k, _sort_value(v)) for k, v in setting])


def setting_text(setting: tuple) -> str:
    """`policy.noise_px=5.0,render.width=320` ("" for no swept keys)."""
    return ",".join(f"{k}={v}" for k, v in setting)


def identity_text(ident: tuple) -> str:
    scene, seed, setting = ident
    return "/".join([scene, f"seed={seed}"] + [f"{k}={v}" for k, v in setting])


class Pairing(NamedTuple):
    runs: tuple[str, ...]  # run names, in the order given
    keys: tuple[str, ...]  # swept keys in the identity (shared by every run)
    matched: tuple[tuple, ...]  # identities every run has once, sorted
    records: dict  # run name -> {identity: EpisodeResult} (matched identities only)
    unpaired: dict  # run name -> identities of that run missing in some other run
    duplicates: dict  # run name -> identities with more than one episode in that run
    duplicate_keys: dict  # run name -> the sweep keys of those episodes (what tells them apart)

    def outcomes(self, run: str, idents: Sequence[tuple]) -> list[EpisodeResult]:
        return [self.records[run][i] for i in idents]


def _hashable(v):
    """A swept value as an identity part: a list or object value as its JSON text."""
    return json.dumps(v, sort_keys=True) if isinstance(v, (list, dict)) else v


def identity(record: EpisodeResult, keys: Sequence[str]) -> tuple:
    return (record.scene, int(record.seed), tuple((k, _hashable(record.sweep.get(k))) for k in keys))


def shared_swept_keys(runs: Sequence[Run]) -> tuple[str, ...]:
    shared = set(runs[0].swept_keys).intersection(*[set(r.swept_keys) for r in runs[1:]])
    return tuple(sorted(shared))


def pair_runs(runs: Sequence[Run]) -> Pairing:
    """Matches the episodes of `runs` (at least two) by identity; lists what does not match."""
    keys = shared_swept_keys(runs)
    by_run, dups, dup_keys = {}, {}, {}
    for run in runs:
        groups = defaultdict(list)
        for r in run.records:
            groups[identity(r, keys)].append(r)
        by_run[run.name] = {i: rs[0] for i, rs in groups.items() if len(rs) == 1}
        dups[run.name] = tuple(sorted((i for i, rs in groups.items() if len(rs) > 1), key=identity_sort_key))
        dup_keys[run.name] = tuple(str(r.key) for i in dups[run.name] for r in groups[i])
    common = set.intersection(*[set(v) for v in by_run.values()])
    matched = tuple(sorted(common, key=identity_sort_key))
    unpaired = {n: tuple(sorted(set(v) - common, key=identity_sort_key)) for n, v in by_run.items()}
    records = {n: {i: v[i] for i in matched} for n, v in by_run.items()}
    return Pairing(tuple(r.name for r in runs), keys, matched, records, unpaired, dups, dup_keys)


class Group(NamedTuple):
    """A set of matched identities summarised together: a scene (or ALL) at a setting (or all)."""

    scene: str
    setting: tuple  # ((key, value), ...); () with no swept keys or pooled over settings
    idents: tuple

    @property
    def label(self) -> str:
        s = setting_text(self.setting)
        return f"{self.scene} [{s}]" if s else self.scene


def groups(pairing: Pairing) -> list[Group]:
    """Per (scene, setting); per setting over all scenes (several scenes and settings); overall."""
    matched = pairing.matched
    scenes = sorted({i[0] for i in matched})
    settings = sorted({i[2] for i in matched}, key=lambda s: [(k, _sort_value(v)) for k, v in s])
    out = [Group(sc, st, tuple(i for i in matched if i[0] == sc and i[2] == st))
           for st in settings for sc in scenes]
    out = [g for g in out if g.idents]
    if len(settings) > 1 and len(scenes) > 1:
        out += [Group(ALL, st, tuple(i for i in matched if i[2] == st)) for st in settings]
    if len(out) > 1 or not out:
        out.append(Group(ALL, (), matched))
    return out
