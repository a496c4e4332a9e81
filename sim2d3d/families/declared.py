"""A task declared as data: `scenes/<task>/task.yaml` names its family and sets fields of the family's
config, e.g.

    family: pick_place
    instruction: "Put the {item} {relation} the {reference}"
    relations: [on]
    items: [apple, apple_green]
    references: [plate_white, plate_green]

`declare` turns it into a registered task class (named after its folder): a subclass of the family's
base task whose config class is the family's with these values as its defaults (so `scene.<field>=`
overrides and `--help` work as for a hand-written scene).
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import yaml

from sim2d3d import yaml_io
from sim2d3d.families import family_base

TASK_FILE = "task.yaml"


class _Loader(yaml_io.SafeLoader):
    """YAML with YAML 1.2's booleans (true / false only): `relations: [on]` reads "on", not True."""


_Loader.yaml_implicit_resolvers = {k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
                                   for k, v in yaml_io.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))


def as_field(value):
    """YAML lists as the tuples a frozen config holds (nested for ranges)."""
    return tuple(as_field(v) for v in value) if isinstance(value, list) else value


def load(path: Path) -> tuple[str, dict]:
    """(family, {config field: value}) of a task file; ValueError on a malformed one."""
    data = yaml.load(Path(path).read_text(), Loader=_Loader)
    if not isinstance(data, dict) or "family" not in data:
        raise ValueError(f"{path}: a task file is a mapping with a `family:` key, got {data!r}")
    family = data.pop("family")
    return family, {k: as_field(v) for k, v in data.items()}


def declare(path: Path, check: bool = True) -> type:
    """The task class of the task file at `path` (its folder's name is the task's name). The file's
    form (its family, its field names) is checked here; `check`: the config's own checks too (library
    geometry: which references take which relation, which items fit), on the file's values, the error
    naming the file. The registry passes False and runs them when the task is first looked up
    (`registry.task_class`): a process that runs one scene checks only its own (~0.4 s less at every
    worker's start)."""
    path = Path(path)
    name = path.parent.name
    family, values = load(path)
    try:
        base = family_base(family)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None
    cfg_base = base.config_class
    fields = {f.name: f for f in dataclasses.fields(cfg_base)}
    unknown = sorted(set(values) - set(fields))
    if unknown:
        raise ValueError(f"{path}: {unknown} are not fields of {cfg_base.__name__}; valid: {', '.join(fields)}")
    camel = "".join(w.capitalize() for w in name.split("_"))
    body = {"__annotations__": {k: fields[k].type for k in values}, "__module__": cfg_base.__module__,
            "__doc__": f"{name}: {cfg_base.__name__} with the defaults of {path.name}.", **values}
    config = dataclasses.dataclass(frozen=True)(type(f"{camel}Config", (cfg_base,), body))
    if check:
        check_defaults(path, config)
    return type(camel, (base,), {"__module__": base.__module__, "__doc__": f"{name} ({family}, declared in {path})",
                                 "declared_in": path}, name=name, config=config)


def check_defaults(path: Path, config: type) -> None:
    """Make the config with the file's values: its own checks' error (ValueError) names the file."""
    try:
        config()
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: {e}") from None
