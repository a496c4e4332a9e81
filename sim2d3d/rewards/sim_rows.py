"""SimReward's input side: TRL's columns per completion, the episode settings, the parse check.

Columns (TRL passes every dataset column as a keyword list, one value per completion; a scalar is
broadcast): ``scene``, ``seed``, ``preset`` (required); ``asks`` (which call of a two-call preset the
completion answers: "box" / "trace"; default "both", the whole answer); ``overrides`` (run config
items for that row: a list of ``key=value`` or a dict); None or NaN (a table's empty cell) in an
optional column is "not given". :class:`Settings` loads and checks the run
config of each distinct (scene, preset, overrides) once: its hash is the cache's "sim settings", its
image size and answer limit are what the parser needs to reject garbage without running physics.
Every text (the completion, scene, preset, asks, each override) goes through
:func:`~sim2d3d.rewards.text.as_text` first: a lone surrogate or bytes never reach a hash, a log or a
file. A completion of any shape is a row (no text: `no_answer`); a column that cannot be read (a
wrong length, an unknown scene or preset, a bad seed) is one ValueError naming it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
from collections.abc import Mapping
from typing import NamedTuple, Sequence

from sim2d3d.prompts import get_preset
from sim2d3d.rewards.text import as_text

REQUIRED = ("scene", "seed", "preset")
OPTIONAL = ("asks", "overrides")


class Row(NamedTuple):
    """One completion and where it runs."""

    text: str | None
    scene: str
    seed: int
    preset: str
    asks: str
    overrides: tuple  # run config items of this row (after the reward's own)


class EpisodeSettings(NamedTuple):
    """The run config of a (scene, preset, overrides): items, hash, and what the parser needs."""

    overrides: tuple  # every RunConfig item but scene and seed
    settings_hash: str
    image_size: tuple  # (W, H) [px]
    max_chars: int


def _column(kwargs: dict, name: str, n: int) -> list:
    value = kwargs[name]
    if isinstance(value, (list, tuple)) and not (name == "overrides" and _is_items(value)):
        if len(value) != n:
            raise ValueError(f"SimReward: column {name!r} has {len(value)} rows for {n} completions")
        return list(value)
    return [value] * n


def _is_items(value) -> bool:
    return all(isinstance(v, str) for v in value) and any("=" in v for v in value)


def _text(name: str, value) -> str:
    """A text column's value (str or bytes, UTF-8-safe); anything else is an error naming the column."""
    text = as_text(value)
    if text is None:
        raise ValueError(f"SimReward: column {name!r} must hold text, got {type(value).__name__} {value!r:.80}")
    return text


def _value(value) -> str:
    """An override's value as text: itself when text, else its JSON (or str when it has none)."""
    text = as_text(value)
    if text is not None:
        return text
    try:
        return json.dumps(value, default=str)
    except (TypeError, ValueError):  # keys JSON cannot hold, a circular structure
        return as_text(str(value))


def not_given(value) -> bool:
    """An optional column's "not given": None, or NaN (a table's empty cell)."""
    return value is None or (isinstance(value, float) and math.isnan(value))


def _overrides(value) -> tuple:
    if not_given(value):
        return ()
    if isinstance(value, Mapping):
        items = sorted(((_value(k), v) for k, v in value.items()), key=lambda kv: kv[0])
        return tuple(f"{k}={_value(v)}" for k, v in items)
    if isinstance(value, (list, tuple)) and all(isinstance(as_text(v), str) and "=" in as_text(v) for v in value):
        return tuple(as_text(v) for v in value)
    raise ValueError(f"SimReward: column 'overrides' must hold a list of key=value items or a dict, got {value!r:.200}")


def _seed(value) -> int:
    if isinstance(value, str) and value.strip().isascii() and value.strip().isdigit():
        return int(value)
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and value >= 0:
        return int(value)
    raise ValueError(f"SimReward: column 'seed' must hold integers >= 0, got {value!r:.80}")


def _asks(value, preset: str) -> str:
    asks = "both" if not_given(value) else _text("asks", value)
    valid = ("both",) + tuple(a for a in get_preset(preset).asks if a != "both")
    if asks not in valid:
        raise ValueError(f"SimReward: column 'asks' is {asks!r} for preset {preset!r}; valid: {', '.join(valid)}")
    return asks


def rows(completions: Sequence, kwargs: dict, text_of) -> list[Row]:
    """The completions with their columns; a missing column is an error naming it."""
    if isinstance(completions, (str, bytes, bytearray, Mapping)) or not isinstance(completions, Sequence):
        raise TypeError(f"SimReward: completions must be a list (one completion per sample), got "
                        f"{type(completions).__name__}")
    missing = [c for c in REQUIRED if c not in kwargs or kwargs[c] is None]
    if missing:
        have = sorted(k for k in kwargs if not k.startswith("_"))
        raise ValueError(f"SimReward needs the dataset column(s) {missing} (one value per completion); "
                         f"columns given: {have}")
    n = len(completions)
    cols = {c: _column(kwargs, c, n) for c in REQUIRED}
    cols.update({c: _column(kwargs, c, n) if c in kwargs else [None] * n for c in OPTIONAL})
    out = []
    for i, comp in enumerate(completions):
        preset = _text("preset", cols["preset"][i])
        get_preset(preset)  # names the valid presets
        out.append(Row(text_of(comp), _text("scene", cols["scene"][i]), _seed(cols["seed"][i]), preset,
                       _asks(cols["asks"][i], preset), _overrides(cols["overrides"][i])))
    return out


class Settings:
    """`get(scene, preset, overrides) -> EpisodeSettings`, each combination loaded (and checked) once."""

    def __init__(self, base: Sequence[str]):
        self.base = tuple(base)
        self._known: dict = {}

    def get(self, scene: str, preset: str, overrides: tuple) -> EpisodeSettings:
        key = (scene, preset, overrides)
        if key not in self._known:
            self._known[key] = self._load(scene, preset, overrides)
        return self._known[key]

    def _load(self, scene: str, preset: str, overrides: tuple) -> EpisodeSettings:
        from sim2d3d import __version__
        from sim2d3d.config import load_config, to_dict
        from sim2d3d.sweep.config import VOLATILE_RUN_KEYS, stable_hash

        # rounds=1: one completion is one round's answer (the run's default, rounds=auto, would replay it in every
        # round of a multi-step scene); an override may still ask for more
        items = ("policy=replay", f"policy.preset={preset}", "rounds=1") + self.base + overrides + (f"scene={scene}",)
        cfg = load_config(list(items) + ["seed=0"])  # a ConfigError names the bad key and the valid ones
        cfg_dict = to_dict(cfg)
        for k in ("seed",) + VOLATILE_RUN_KEYS:
            cfg_dict.pop(k, None)
        size = (int(cfg.render.width), int(cfg.render.height))
        return EpisodeSettings(items, stable_hash({"config": cfg_dict, "version": __version__}), size,
                               int(cfg.policy.max_answer_chars))


def parse_failure(text: str | None, preset_name: str, asks: str, st: EpisodeSettings) -> str | None:
    """Why the episode's parse would reject `text` (the failure category), or None when it reads.

    The same rules as the pipeline's parse + check: the preset's parser on the call(s) `asks` names.
    """
    if not isinstance(text, str):
        return "no_answer"
    preset = get_preset(preset_name)
    if asks != "both":
        i = preset.asks.index(asks)
        preset = dataclasses.replace(preset, templates=(preset.templates[i],), answer_fmt=(preset.answer_fmt[i],),
                                     asks=(asks,))
    parsed = preset.parse([text] * preset.calls, st.image_size, max_chars=st.max_chars)
    if asks in ("box", "trace"):
        value, failure = getattr(parsed, asks), str(getattr(parsed, f"{asks}_failure"))
        return None if value is not None and failure == "none" else (failure if failure != "none" else f"no_{asks}")
    if parsed.failure != "none":
        return str(parsed.failure)
    return None if parsed.box is not None and parsed.trace is not None else "missing box or trace"
