"""Which episodes a tool runs: `scenes=` and `seeds=`, read one way by run, sweep, export and dataset.

`scenes=`: `all`, a scene name, or a list `[a,b]` (comma-separated `a,b` too); `seeds=`: an integer
`N`, a range `a:b` (a..b-1), `a:b:step`, or a list `[s1,s2]` (`s1,s2` too). Every error is one line
naming the key and the valid forms (or the registered scenes).
"""

from __future__ import annotations

import re
from typing import Any

from omegaconf import OmegaConf

from sim2d3d.config.sections import ConfigError

SEEDS_FORMS = "N, a:b (a..b-1), a:b:step, or a list [s1,s2] of non-negative integers"
SCENES_FORMS = "all, suite:NAME (sim2d3d.families.suites), a scene name, or a non-empty list [a,b] of them"
MAX_SEEDS = 10_000_000
"""Most seeds one selection may list (a range is counted before it is made: `0:10**12` is refused, not built)."""

_INT = re.compile(r"\s*\d+\s*")
_RANGE = re.compile(r"\s*(\d+):(\d+)(?::(\d+))?\s*")


SEED_END = 2 ** 63
"""Seeds are below it: an int64 column (episodes.parquet) holds them, and a record's check requires it."""


def _plain(spec: Any) -> Any:
    return OmegaConf.to_container(spec) if OmegaConf.is_config(spec) else spec


def _items(spec: Any) -> Any:
    """A comma-separated text `a,b` as the list it names (a list, or one value, as is)."""
    if isinstance(spec, str) and "," in spec:
        return [s.strip() for s in spec.strip().strip("[]").split(",")]
    return spec


def _seed(value: Any, spec: Any, key: str) -> int:
    if isinstance(value, str) and _INT.fullmatch(value):
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(f"{key}: expected {SEEDS_FORMS}, got {spec!r}")
    return value


def _range(m: re.Match, text: str, key: str) -> range:
    start, stop, step = int(m[1]), int(m[2]), int(m[3] or 1)
    if step == 0:
        raise ConfigError(f"{key}: the step of {text!r} must be >= 1")
    seeds = range(start, stop, step)
    if not seeds:
        raise ConfigError(f"{key}: the range {text!r} is empty (a:b runs a..b-1, so b must be > a)")
    if len(seeds) > MAX_SEEDS:
        raise ConfigError(f"{key}: the range {text!r} has {len(seeds)} seeds; at most {MAX_SEEDS} in one command")
    return seeds


def parse_seeds(spec: Any, key: str = "seeds") -> list[int]:
    """`"0:50"` -> 0..49, `"0:50:5"`, an int, `"3,5"` or a list of ints; sorted and unique. An empty
    range (`5:2`, `3:3`), a step of 0, a negative seed or an empty list is an error naming `key`."""
    spec = _items(_plain(spec))
    if isinstance(spec, (list, tuple)):
        if len(spec) > MAX_SEEDS:
            raise ConfigError(f"{key}: {len(spec)} seeds; at most {MAX_SEEDS} in one command")
        seeds = [_seed(s, spec, key) for s in spec]
    elif isinstance(spec, str) and _RANGE.fullmatch(spec):
        seeds = list(_range(_RANGE.fullmatch(spec), spec.strip(), key))
    else:
        seeds = [_seed(spec, spec, key)]
    if not seeds:
        raise ConfigError(f"{key}: expected {SEEDS_FORMS}, got an empty list")
    if max(seeds) >= SEED_END:  # checked before any episode, not when its record is written
        raise ConfigError(f"{key}: a seed must be below 2**63 (what a record and episodes.parquet hold), "
                          f"got one of {max(seeds).bit_length()} bits")
    return sorted(set(seeds))


def parse_scenes(spec: Any, key: str = "scenes") -> list[str]:
    """`all` (or None) -> every registered scene; `suite:NAME` -> the scenes of that suite
    (sim2d3d.families.suites); a name, `"a,b"` or a list of names -> those, in the order given,
    duplicates dropped. An unknown name is an error naming the registered scenes."""
    from sim2d3d.tasks.registry import scene_names

    known = scene_names()
    spec = _items(_plain(spec))
    if spec is None or spec == "all":
        return list(known)
    if isinstance(spec, str) and spec.strip().startswith("suite:"):
        from sim2d3d.families.suites import suite_scenes

        try:
            return suite_scenes(spec.strip()[len("suite:"):])
        except ValueError as e:
            raise ConfigError(f"{key}: {e}") from None
    if isinstance(spec, str) and spec.strip():
        names = [spec.strip()]
    elif isinstance(spec, (list, tuple)) and spec and all(isinstance(s, str) and s.strip() for s in spec):
        names = [s.strip() for s in spec]
    else:
        raise ConfigError(f"{key}: expected {SCENES_FORMS}, got {spec!r}")
    bad = [n for n in names if n not in known]
    if bad:
        raise ConfigError(f"{key}: unknown scene(s) {', '.join(bad)}; registered: all, {', '.join(known)}")
    return list(dict.fromkeys(names))

