"""Registry of scenes: every `scenes/<name>/task.py` that defines `TASK` (a Task subclass)."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from functools import lru_cache

from sim2d3d.paths import scenes_dir
from sim2d3d.tasks.base import Task, TaskConfig


@lru_cache(maxsize=None)
def _task_classes() -> dict[str, type[Task]]:
    found: dict[str, type[Task]] = {}
    for path in sorted(scenes_dir().glob("*/task.py")):
        mod_name = f"sim2d3d_scene_{path.parent.name}"
        spec = importlib.util.spec_from_file_location(mod_name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[mod_name] = module
        spec.loader.exec_module(module)
        cls = getattr(module, "TASK", None)
        if cls is None or not (isinstance(cls, type) and issubclass(cls, Task)):
            raise TypeError(f"{path} must define TASK = <Task subclass>")
        if cls.name != path.parent.name:
            raise ValueError(f"{path}: TASK.name {cls.name!r} must match its folder name")
        found[cls.name] = cls
    return found


def scene_names() -> tuple[str, ...]:
    """Names of all registered scenes, sorted."""
    return tuple(_task_classes())


def task_class(name: str) -> type[Task]:
    """The Task subclass of scene `name`; the error names the valid scenes."""
    classes = _task_classes()
    if name not in classes:
        raise ValueError(f"scene {name!r} not one of {scene_names()}")
    return classes[name]


def make_task(name: str, config: TaskConfig | None = None, **config_overrides) -> Task:
    """An instance of the task `name` with `config` (default: the scene's), fields replaced by `config_overrides`."""
    cls = task_class(name)
    config = config if config is not None else cls.config_class()
    if config_overrides:
        config = dataclasses.replace(config, **config_overrides)
    return cls(config)
