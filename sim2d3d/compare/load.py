"""Reading the runs to compare: one sweep folder each (``episodes.jsonl`` + ``sweep.json``).

Records are read with the one validating reader (:func:`sim2d3d.results.read.read_jsonl`): a line
that is not a record (a field of the wrong type, cut short) is left out and listed in `Run.skipped`
(compare flags it), never read as something else. A key written twice (a sweep killed before it
compacted) keeps its last record, as every reader of the store does, and is counted in `Run.rewritten`.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple, Sequence

from sim2d3d.results import EpisodeResult
from sim2d3d.results.fields import printable
from sim2d3d.results.read import Skipped, last_by_key, read_jsonl
from sim2d3d.sweep.store import EPISODES, MANIFEST
from sim2d3d.sweep.table import read_records

RUNS_FILE = "compare_runs.json"
"""What a compare folder lists its runs in (written by `compare.write`, read by the report)."""

RECORD_CONFIG_DROP = ("scene", "seed", "video", "task")
"""Keys of a record's `config` that differ per episode (used when a folder has no sweep.json)."""


class LoadError(ValueError):
    """A run folder that cannot be compared (missing, no episodes, a corrupt manifest): one line."""


class Run(NamedTuple):
    """One sweep folder: its records (by key, the last line of a key wins) and its manifest."""

    name: str
    path: Path
    records: tuple[EpisodeResult, ...]
    base_config: dict  # the manifest's base config (or one built from a record: `from_manifest` False)
    swept_keys: tuple[str, ...]
    from_manifest: bool
    rewritten: int  # keys with more than one line (the last one is used)
    skipped: tuple[Skipped, ...] = ()  # lines of episodes.jsonl that are not records (left out)

    def versions(self) -> list[dict]:
        """The distinct `versions` dicts of the records (more than one: the folder mixes versions);
        records without versions (a worker lost before it reported them) are left out."""
        seen = []
        for r in self.records:
            if r.versions and r.versions not in seen:
                seen.append(r.versions)
        return seen or [{}]

    def lost(self) -> int:
        """Episodes whose worker died or hung (an `error` / `timeout` record): they count as failures."""
        from sim2d3d.sweep.attempts import lost

        return sum(1 for r in self.records if lost(r) is not None)


def _records(folder: Path) -> tuple[list[EpisodeResult], int, list[Skipped]]:
    from_table = read_records(folder)  # episodes.parquet when it is there and up to date
    if from_table is not None:
        return from_table, 0, []
    try:
        read = read_jsonl(folder / EPISODES)
    except OSError as e:
        raise LoadError(f"{printable(str(folder / EPISODES))}: cannot read ({e.strerror or e})") from None
    records, rewritten = last_by_key(read.records)
    return records, rewritten, read.skipped


def read_manifest(folder: Path) -> dict:
    """`folder`/sweep.json ({} when there is none), its `base_config` an object and its
    `swept_keys` a list of strings when present; `LoadError` names what is wrong."""
    path = folder / MANIFEST
    if not path.is_file():
        return {}
    where = printable(str(path))
    try:
        manifest = json.loads(path.read_bytes())
    except RecursionError:
        raise LoadError(f"{where}: not JSON (nested too deeply)") from None
    except ValueError as e:
        raise LoadError(f"{where}: not JSON ({printable(str(e), 120)})") from None
    except OSError as e:
        raise LoadError(f"{where}: cannot read ({e.strerror or e})") from None
    if not isinstance(manifest, dict):
        raise LoadError(f"{where}: not a sweep manifest (a JSON object), got {type(manifest).__name__}")
    keys = manifest.get("swept_keys")
    if keys is not None and not (isinstance(keys, list) and all(isinstance(k, str) for k in keys)):
        raise LoadError(f"{where}: field 'swept_keys' must be a list of strings")
    base = manifest.get("base_config")
    if base is not None and not isinstance(base, dict):
        raise LoadError(f"{where}: field 'base_config' must be an object")
    return manifest


def _record_base(record: EpisodeResult) -> dict:
    return {k: v for k, v in record.config.items() if k not in RECORD_CONFIG_DROP}


def load_run(path: str | Path, name: str | None = None, allow_empty: bool = False) -> Run:
    """Reads the sweep folder `path` (or an episodes.jsonl file); `LoadError` names what is wrong
    (a folder without a record is one, unless `allow_empty`)."""
    p = Path(path)
    if p.is_file() and p.name == EPISODES:
        p = p.parent
    shown = printable(str(path))
    if not p.is_dir():
        raise LoadError(f"{shown}: no such folder")
    if not (p / EPISODES).is_file():
        raise LoadError(f"{shown}: no {EPISODES} (not a sweep folder; make one with python -m sim2d3d.sweep)")
    records, rewritten, skipped = _records(p)
    if not records and not allow_empty:
        why = f" ({len(skipped)} line(s) that are not records, e.g. {skipped[0]})" if skipped else ""
        raise LoadError(f"{shown}: {EPISODES} holds no episodes{printable(why, 400)}")
    manifest = read_manifest(p)
    from_manifest = isinstance(manifest.get("base_config"), dict)
    base = manifest["base_config"] if from_manifest else (_record_base(records[0]) if records else {})
    swept = tuple(manifest.get("swept_keys") or sorted({k for r in records for k in r.sweep}))
    return Run(name or p.name, p, tuple(records), base, swept, from_manifest, rewritten, tuple(skipped))


def run_names(paths: Sequence[str | Path]) -> list[str]:
    """Short distinct names: the folder names, with parent folders added until they differ."""
    parts = [Path(p).resolve().parts for p in paths]
    for depth in range(1, max(len(x) for x in parts) + 1):
        names = ["/".join(x[-depth:]) for x in parts]
        if len(set(names)) == len(names):
            return names
    return [str(p) for p in paths]


def load_runs(paths: Sequence[str | Path], names: Sequence[str] | None = None) -> list[Run]:
    """Every run folder of `paths`; at least two, with distinct names."""
    if len(paths) < 2:
        raise LoadError(f"compare needs at least two run folders, got {len(paths)}")
    if names is not None and len(names) != len(paths):
        raise LoadError(f"names= gives {len(names)} names for {len(paths)} run folders")
    for p in paths:  # a folder that is none (a symlink loop included) is named before any path is resolved
        if not Path(p).is_dir() and not Path(p).is_file():
            raise LoadError(f"{printable(str(p))}: no such folder")
    resolved = [Path(p).resolve() for p in paths]
    twice = sorted({str(p) for p in paths if resolved.count(Path(p).resolve()) > 1})
    if twice:
        raise LoadError(f"run folder(s) given more than once: {', '.join(twice)}")
    names = list(names) if names is not None else run_names(paths)
    if len(set(names)) != len(names):
        raise LoadError(f"run names must differ, got {names}")
    return [load_run(p, n) for p, n in zip(paths, names)]
