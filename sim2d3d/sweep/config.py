"""Sweep-level configuration and the episode plan (scenes x seeds x swept settings).

Keys of :class:`SweepConfig` (``workers=2``, ``ray.address=auto``, ...) configure the sweep; every
other ``key=value`` is a RunConfig override passed to each episode. A RunConfig override whose value
is a list (``policy.noise_px=[0,5,10]``) is swept: every value is run (cartesian product over
several swept keys). ``perturb=suite`` sweeps every perturbation axis at every level against
level 0 (:mod:`sim2d3d.sweep.suite`). ``scenes=all`` resolves to ``tasks.registry.scene_names()`` at start.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import re
from dataclasses import dataclass, field
from typing import Any, Sequence

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sim2d3d.config import (GROUPS, TASK_SECTION, ConfigError, check_files, config_key, for_chosen_policy, load_config,
                            to_dict)
from sim2d3d.config.keys import check_keys
from sim2d3d.config.load import check_values, dotlist, int_at_least, literal_colons, merge, omegaconf_error, one_of, positive, run_keys
from sim2d3d.config.selection import parse_scenes, parse_seeds  # noqa: F401 (the sweep's scenes= / seeds=)
from sim2d3d.sweep.plugins import import_plugins
from sim2d3d.sweep.suite import LEVEL_KEYS, SUITE_KEY, expand, take_suite


@dataclass
class RayConfig:
    address: str | None = None  # None: start a local Ray instance; "auto": join the running cluster
    num_cpus: int | None = None  # CPUs of a local instance (None: all)


@dataclass
class SweepConfig:
    """`python -m sim2d3d.sweep scenes=[a,b] seeds=0:50 workers=2 out=DIR policy.noise_px=[0,10]`."""

    scenes: Any = "all"  # "all", a name, or a list of names
    seeds: Any = "0:10"  # "a:b" (range, b excluded), "a:b:step", an int, or a list of ints
    workers: int = 0  # local: worker processes (0: CPUs available); ray: tasks in flight (0: cluster CPUs)
    backend: str = "local"  # local | ray
    ray: RayConfig = field(default_factory=RayConfig)
    out: str = "outputs/sweep"
    sample_images: int = 2  # per scene: prompt/overlay images for this many episodes (hash-chosen)
    video: bool = False  # also an episode.mp4 for the sampled episodes
    episode_timeout_s: float = 300.0  # wall clock per episode stage; beyond: a `timeout` record
    max_attempts: int = 3  # tries of an episode whose worker died or hung; a rerun retries it (sweep.attempts)
    inference: str = "auto"  # auto | worker | main (where the policy answers; see sweep.runner)
    batch_size: int = 0  # main-process inference: prompts per policy call (0: policy.batch_size or 1)
    concurrency: int = 0  # main-process inference: policy calls in flight (0: policy.max_concurrency or 1)
    imports: list = field(default_factory=list)  # modules imported in every worker (custom policies / scenes)
    progress: bool = True
    start_method: str = "spawn"  # spawn | forkserver (never fork: GL contexts)
    plots: bool = True
    report: bool = False  # also out/report/report.html at the end (sim2d3d.html_report)


SWEEP_KEYS = {f for f in SweepConfig.__dataclass_fields__}
RUN_RESERVED = {"scene": "scenes", "seed": "seeds", "out": "out", "quiet": None}
VOLATILE_RUN_KEYS = ("out", "quiet")  # dropped from the config stored in records


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode of a sweep: a pure function of (scene, seed, swept values, base overrides)."""

    key: str
    scene: str
    seed: int
    overrides: tuple  # RunConfig overrides, scene and seed included
    swept: tuple  # ((key, value), ...) sorted by key
    sample: bool = False  # write images (and video) for a person to look at
    video: bool = False


@dataclass
class SweepPlan:
    cfg: Any  # SweepConfig (OmegaConf)
    specs: list
    swept_keys: tuple
    base_overrides: tuple
    base_config: dict
    base_hash: str
    argv: tuple = ()


def sweep_keys() -> list[str]:
    """Every key a sweep takes: its own (`ray.*` included) and the RunConfig ones it passes on."""
    own = [k for k in SWEEP_KEYS if k != "ray"] + [f"ray.{k}" for k in RayConfig.__dataclass_fields__]
    return own + [k for k in run_keys() if k not in RUN_RESERVED]


def _check_key(key: str) -> None:
    """`key` is a sweep key or a RunConfig key (a policy's or the scene's own fields are checked by load_config)."""
    head = key.split(".", 1)[0]
    if head == "policy" and "." in key or head == "scene" and "." in key:
        return
    check_keys([key], sweep_keys(), "sweep", "python -m sim2d3d.sweep --help lists its keys; "
                                            "python -m sim2d3d.run --help the RunConfig ones")


def _split_argv(argv: Sequence[str]) -> tuple[list[str], list[tuple[str, str]]]:
    sweep_items, run_items = [], []
    for item in argv:
        if "=" not in item:
            raise ConfigError(f"argument {item!r} is not key=value")
        key, value = item.split("=", 1)
        key = key.lstrip("+")
        if key == SUITE_KEY:  # perturb=suite[:AXES]: checked by sweep.suite
            run_items.append((key, value))
            continue
        if key in RUN_RESERVED and key not in SWEEP_KEYS:
            hint = RUN_RESERVED[key]
            raise ConfigError(f"{key}= is set by the sweep" + (f"; use {hint}=" if hint else ""))
        _check_key(key)
        if key.split(".", 1)[0] in SWEEP_KEYS:
            sweep_items.append(f"{key}={literal_colons(value)}")  # `seeds=5:2` stays text (not 302)
            continue
        if key in GROUPS:
            key = f"{key}.{GROUPS[key]}"
        run_items.append((key, value))
    return sweep_items, run_items


SWEEP_RULES = (
    ("backend", one_of(("local", "ray")), "local or ray"),
    ("inference", one_of(("auto", "worker", "main")), "auto, worker or main"),
    ("start_method", one_of(("spawn", "forkserver")), "spawn or forkserver"),
    ("episode_timeout_s", positive, "a finite number > 0 [s]"),
    ("workers", int_at_least(0), "an integer >= 0 (0: the CPUs available)"),
    ("sample_images", int_at_least(0), "an integer >= 0 (per scene)"),
    ("batch_size", int_at_least(0), "an integer >= 0 (0: the policy's own)"),
    ("concurrency", int_at_least(0), "an integer >= 0 (0: the policy's own)"),
    ("max_attempts", int_at_least(1), "an integer >= 1 (tries of an episode whose worker died or hung)"),
)
"""(key, check, what is valid) of the sweep keys, checked like the run config's VALUE_RULES."""


def load_sweep_config(items: Sequence[str]) -> Any:
    base = OmegaConf.structured(SweepConfig)
    try:
        cfg = merge(base, dotlist(items))
    except OmegaConfBaseException as e:
        raise omegaconf_error(e) from None
    check_values(cfg, SWEEP_RULES)
    if not str(cfg.out).strip():
        raise ConfigError("out= is empty; give a folder")
    return cfg


def _value_text(v: Any) -> str:
    return v if isinstance(v, str) else json.dumps(v)


def episode_key(scene: str, seed: int, swept: Sequence[tuple[str, Any]]) -> str:
    """Stable identity of an episode: `scene/seed=3/policy.noise_px=5.0` (swept keys sorted)."""
    return "/".join([scene, f"seed={int(seed)}"] + [f"{k}={_value_text(v)}" for k, v in swept])


def _sample_rank(key: str) -> str:
    return hashlib.sha1(key.encode()).hexdigest()


def stable_hash(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _base_config(fixed: list[str], scene: str, swept_keys: Sequence[str]) -> dict:
    """What every episode shares (a resumed sweep must match it): the run config of the fixed
    overrides without scene, seed, volatile and swept keys; of the scene config only the fields set."""
    base = to_dict(load_config(fixed + [f"scene={scene}"], auto_rounds=False))  # rounds=auto: per scene
    for k in ("scene", "seed") + VOLATILE_RUN_KEYS + ("video",):
        base.pop(k, None)
    given = {config_key(o.split("=", 1)[0]) for o in fixed}
    base[TASK_SECTION] = {k: v for k, v in base[TASK_SECTION].items() if f"{TASK_SECTION}.{k}" in given}
    for k in swept_keys:  # swept keys are part of the episode key, not of the base
        node = base
        parts = config_key(k).split(".")
        for p in parts[:-1]:
            node = node.get(p, {})
        node.pop(parts[-1], None)
    return base


def _split_swept(run_items) -> tuple[list[str], list[tuple[str, list[str]]]]:
    """Fixed overrides, and per swept key (sorted) its `key=value` items (a list value is swept)."""
    fixed, swept_raw = [], []
    for key, value in run_items:
        try:
            parsed = OmegaConf.to_container(dotlist([f"v={value}"]))["v"]
        except ConfigError:
            raise ConfigError(f"{key}={value}: not a value YAML reads") from None
        except OmegaConfBaseException as e:
            raise ConfigError(f"{key}={value}: {e}") from None
        if isinstance(parsed, list):
            if not parsed:
                raise ConfigError(f"{key}=[] sweeps over nothing")
            swept_raw.append((key, [f"{key}={_value_text(v)}" for v in parsed]))
        else:
            fixed.append(f"{key}={value}")
    return fixed, sorted(swept_raw)


def _applicable(swept_keys: Sequence[str]):
    """Which overrides apply to a combination: a sweep over policy names keeps each adapter's own
    `policy.<field>=` overrides (see `sim2d3d.config.for_chosen_policy`)."""
    return for_chosen_policy if "policy.name" in swept_keys else list


def _combos(fixed: list[str], swept_raw, swept_keys: Sequence[str], scenes: Sequence[str]) -> list[tuple[list, tuple]]:
    """Every combination of swept values: (all its overrides, fixed ones included, and its typed
    ((key, value), ...)), duplicates dropped; an override that applies to none is an error."""
    applicable = _applicable(swept_keys)
    combos = []
    for values in itertools.product(*[vals for _, vals in swept_raw]):
        combo = applicable(fixed + list(values))  # each scene checks `scene.<field>` overrides; typed values
        checked = scenes if any(config_key(o).startswith(TASK_SECTION + ".") for o in combo) else scenes[:1]
        cfg_combo = [load_config(combo + [f"scene={s}"], auto_rounds=False) for s in checked][0]
        check_files(cfg_combo)  # e.g. robot.path: one error now, not one per episode
        swept = tuple((k, OmegaConf.select(cfg_combo, config_key(k), default=None)) for k in swept_keys)
        combos.append((combo, swept))
    unused = sorted(set(fixed).union(*[v for _, v in swept_raw]) - {o for combo, _ in combos for o in combo})
    if unused:
        raise ConfigError(f"{', '.join(unused)}: a field of none of the swept policies")
    seen, unique = set(), []  # combos that type to the same value ([5, 5.0])
    for combo, swept in combos:
        if swept not in seen:
            seen.add(swept)
            unique.append((combo, swept))
    return unique


def _scene_specs(cfg, scene: str, seeds, combos) -> list[EpisodeSpec]:
    """The scene's episodes; `sample_images` of them (hash-chosen) marked for pictures."""
    specs = []
    for combo, swept in combos:
        for seed in seeds:
            key = episode_key(scene, seed, swept)
            specs.append(EpisodeSpec(key, scene, int(seed), tuple(combo + [f"scene={scene}", f"seed={seed}"]), swept))
    chosen = set(sorted((s.key for s in specs), key=_sample_rank)[: max(int(cfg.sample_images), 0)])
    return [EpisodeSpec(s.key, s.scene, s.seed, s.overrides + (("video=true",) if cfg.video else ()),
                        s.swept, sample=True, video=bool(cfg.video)) if s.key in chosen else s for s in specs]


def make_plan(argv: Sequence[str]) -> SweepPlan:
    """Parses the command line and lists every episode of the sweep (in a fixed order)."""
    sweep_items, run_items = _split_argv(argv)
    cfg = load_sweep_config(sweep_items)
    try:
        import_plugins(list(cfg.imports))  # before the base config: a plugin policy's fields belong to it
    except ImportError as e:
        raise ConfigError(f"imports: {type(e).__name__}: {e}") from None
    scenes = parse_scenes(cfg.scenes)
    seeds = parse_seeds(cfg.seeds)
    suite = take_suite(run_items)
    fixed, swept_raw = _split_swept(suite.run_items)
    swept_keys = tuple(k for k, _ in swept_raw)
    popped = swept_keys + (LEVEL_KEYS if suite.axes is not None else ())
    # validates the fixed overrides (ConfigError lists the valid keys)
    base_config = _base_config(_applicable(swept_keys)(fixed), scenes[0], popped)
    combos = _combos(fixed, swept_raw, swept_keys, scenes)
    if suite.axes is not None:  # each combination once per suite value (sweep.suite)
        combos = expand(combos, suite.axes, suite.levels)
        swept_keys = tuple(sorted(swept_keys + (SUITE_KEY,)))
    specs = [s for scene in scenes for s in _scene_specs(cfg, scene, seeds, combos)]
    return SweepPlan(cfg, specs, swept_keys, tuple(fixed), base_config, stable_hash(base_config), tuple(argv))


def default_workers(n_specs: int) -> int:
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        cpus = os.cpu_count() or 1
    return max(1, min(cpus, n_specs))
