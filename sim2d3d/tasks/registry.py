"""Registry of scenes: every `scenes/<name>/task.py` that defines `TASK` (a Task subclass), and every
`<name>/task.yaml` (a task declared as data, `sim2d3d.families.declared`) in `scenes/` and in the extra
scene folders (`SCENES_ENV`, `add_scene_dir`)."""

from __future__ import annotations

import dataclasses
import importlib.util
import os
import sys
from functools import lru_cache
from pathlib import Path

from sim2d3d.paths import scenes_dir
from sim2d3d.tasks.base import Task, TaskConfig


SCENES_ENV = "SIM2D3D_SCENE_DIRS"
"""Extra folders of declared tasks (`<name>/task.yaml`), separated by os.pathsep; worker processes inherit it."""


def extra_scene_dirs() -> tuple[Path, ...]:
    """The extra scene folders named by `SCENES_ENV`, in order."""
    return tuple(Path(p) for p in os.environ.get(SCENES_ENV, "").split(os.pathsep) if p)


def add_scene_dir(path) -> None:
    """Registers the declared tasks in folder `path` (each `<name>/task.yaml`) from now on, here and in
    the worker processes started later (it joins `SCENES_ENV`)."""
    path = Path(path).resolve()
    if not path.is_dir():
        raise ValueError(f"add_scene_dir: {path} is not a folder")
    if path not in extra_scene_dirs():
        os.environ[SCENES_ENV] = os.pathsep.join(str(p) for p in (*extra_scene_dirs(), path))
    _task_classes.cache_clear()


def _declared(found: dict[str, type[Task]]) -> None:
    """Adds the tasks declared as data (`task.yaml`) in scenes/ and the extra folders to `found`."""
    from sim2d3d.families.declared import TASK_FILE, declare

    for folder in (scenes_dir(), *extra_scene_dirs()):
        for path in sorted(Path(folder).glob(f"*/{TASK_FILE}")):
            if path.parent.name in found:
                raise ValueError(f"{path}: a scene {path.parent.name!r} is already registered")
            found[path.parent.name] = declare(path, check=False)  # checked when made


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
    _declared(found)
    return dict(sorted(found.items()))


def scene_names() -> tuple[str, ...]:
    """Names of all registered scenes, sorted."""
    return tuple(_task_classes())


def declared_names() -> tuple[str, ...]:
    """Names of the registered tasks declared as data (`task.yaml`), sorted."""
    return tuple(n for n, cls in _task_classes().items() if getattr(cls, "declared_in", None))


def task_class(name: str, check: bool = True) -> type[Task]:
    """The Task subclass of scene `name`; the error names the valid scenes. `check`: a task declared as
    data has its file's values checked by its config (once per process; ValueError naming the file);
    False only reads the class (its field names: the command line's keys)."""
    classes = _task_classes()
    if name not in classes:
        raise ValueError(f"scene {name!r} not one of {scene_names()}")
    if check and getattr(classes[name], "declared_in", None):
        _checked(classes[name])
    return classes[name]


@lru_cache(maxsize=None)
def _checked(cls: type[Task]) -> None:
    from sim2d3d.families.declared import check_defaults

    check_defaults(cls.declared_in, cls.config_class)


def make_task(name: str, config: TaskConfig | None = None, **config_overrides) -> Task:
    """An instance of the task `name` with `config` (default: the scene's), fields replaced by `config_overrides`."""
    cls = task_class(name)
    config = config if config is not None else cls.config_class()
    if config_overrides:
        config = dataclasses.replace(config, **config_overrides)
    return cls(config)
