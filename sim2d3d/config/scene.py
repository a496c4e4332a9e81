"""Scene fields on the command line: `scene.<field>=value` is a field of the chosen scene's
`TaskConfig`, typed and checked by it; the config holds the overrides in its `task` section."""

from __future__ import annotations

import math

import dataclasses
import functools
import json
from typing import Any, NamedTuple

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sim2d3d.config.sections import SCENE_PREFIX, TASK_SECTION, ConfigError


def config_key(key: str) -> str:
    """The config path of a command-line key: `scene.<field>` lives in the `task` section."""
    return TASK_SECTION + key[len(SCENE_PREFIX) - 1:] if key.startswith(SCENE_PREFIX) else key


def cli_key(key: str) -> str:
    """The command-line spelling of a config path (the inverse of `config_key`)."""
    head = TASK_SECTION + "."
    return SCENE_PREFIX + key[len(head):] if key.startswith(head) else key


def _scene_config_class(scene: Any) -> type:
    from sim2d3d.tasks.registry import task_class

    try:
        return task_class(str(scene)).config_class
    except ValueError as e:
        raise ConfigError(str(e)) from None


@functools.lru_cache(maxsize=None)
def _template(cls: type) -> Any:
    """The (read-only) structured node of a scene config class; it types and checks override values."""
    return OmegaConf.structured(cls)


def scene_overrides(scene: str, cli: Any) -> dict:
    """The `scene.<field>` overrides in `cli`, typed by `scene`'s config; an error names the key (and,
    for an unknown one, the valid fields) in one line."""
    cls = _scene_config_class(scene)
    given = cli.get(TASK_SECTION) or {}
    tmpl = _template(cls)
    for k in given:
        if k not in tmpl:
            valid = ", ".join(SCENE_PREFIX + f for f in tmpl)
            raise ConfigError(f"{SCENE_PREFIX}{k} is not a field of {scene}'s {cls.__name__}; valid: {valid}")
    if not given:
        return {}
    try:
        typed = OmegaConf.to_container(OmegaConf.merge(tmpl, given))
    except (OmegaConfBaseException, TypeError):  # TypeError: a {mapping} for a list field
        for k in given:  # one key at a time, so that the error names it
            try:
                OmegaConf.merge(tmpl, {k: given[k]})
            except (OmegaConfBaseException, TypeError) as e:
                raise ConfigError(f"{SCENE_PREFIX}{k}={given[k]}: {str(e).splitlines()[0]}") from None
        raise
    for k in given:
        if not _all_finite(typed[k]):  # no scene field means anything at inf / nan (ranges, budgets, sizes)
            raise ConfigError(f"{SCENE_PREFIX}{k}={given[k]}: expected finite numbers")
    return {k: typed[k] for k in given}


def _all_finite(v: Any) -> bool:
    if isinstance(v, (list, tuple)):
        return all(_all_finite(x) for x in v)
    return not isinstance(v, float) or math.isfinite(v)


def _tuples(v: Any) -> Any:
    return tuple(_tuples(x) for x in v) if isinstance(v, (list, tuple)) else v


def task_config(cfg: Any) -> Any:
    """The scene config (a `TaskConfig` subclass instance) of a RunConfig: the scene's defaults with
    the `task` section's fields (the `scene.<field>` overrides, typed by load_config) replaced."""
    cls = _scene_config_class(cfg.scene)
    section = cfg.get(TASK_SECTION) or {}
    values = OmegaConf.to_container(section) if OmegaConf.is_config(section) else dict(section)
    try:
        return cls(**{k: _tuples(v) for k, v in values.items()})
    except (TypeError, ValueError) as e:  # the config's own checks (__post_init__)
        msg = str(e)
        if msg.split(" ", 1)[0] in {f.name for f in dataclasses.fields(cls)}:  # "horizon_s must be > 0"
            msg = SCENE_PREFIX + msg  # the key as typed: scene.horizon_s
        raise ConfigError(f"{cfg.scene} scene config: {msg}") from None


class SceneField(NamedTuple):
    """One field of a scene config: its command-line key, default (as typed on the command line) and type."""

    key: str
    default: str
    type: str


def scene_field_keys(scene: str) -> list[str]:
    """Every field's command-line key of `scene`'s config (its class only: nothing is made or checked)."""
    from sim2d3d.tasks.registry import task_class

    return [SCENE_PREFIX + f.name for f in dataclasses.fields(task_class(str(scene), check=False).config_class)]


def scene_fields(scene: str) -> list[SceneField]:
    """Every field of `scene`'s config, in order (what `--help` lists)."""
    cls = _scene_config_class(scene)
    defaults = cls()
    return [SceneField(SCENE_PREFIX + f.name, _cli_value(getattr(defaults, f.name)), str(f.type))
            for f in dataclasses.fields(cls)]


def _cli_value(v: Any) -> str:
    """`v` as written in a `key=value` override (`true`, `[0.1,0.2]`, text as is)."""
    return v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))
