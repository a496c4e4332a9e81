"""Reading a run's configuration from `key=value` overrides (Hydra's convention).

`policy=oracle` picks a group member (sets `policy.name`), `policy.noise_px=5` sets a field,
lists are written `[a,b]`. Unknown keys fail with the list of valid ones. `policy=NAME` is read
first and decides which fields `policy.<field>=` may set (each adapter has its own section);
`scene=NAME` picks the scene and `scene.<field>=value` sets a field of its config.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
import re
from typing import Any, Sequence

import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sim2d3d.config.selection import SEED_END
from sim2d3d.config.keys import unknown_key
from sim2d3d.config.scene import cli_key, config_key, scene_field_keys, scene_fields, scene_overrides, task_config
from sim2d3d.config.sections import (ASSIST_MODES, GROUPS, LIFT_DEPTHS, MAX_IMAGE_PX, MIN_IMAGE_PX, ORACLE_ERRORS,
                                     POLICY_SECTIONS, RENDER_STYLES, TASK_SECTION, ConfigError, PolicyConfig, RunConfig,
                                     policy_section)
from sim2d3d.perturb.levels import AXES, MAX_LEVEL, SPLITS
from sim2d3d.prompts.presets import PRESETS
from sim2d3d.camera.views import CAMERAS
from sim2d3d.robot.loader import ROBOT_KINDS, robot_xml_path
from sim2d3d.robot.look import ROBOT_LOOKS


_SEXAGESIMAL = re.compile(r"[-+]?[0-9][0-9_]*(:[0-5]?[0-9])+(\.[0-9_]*)?")
"""What YAML 1.1 (OmegaConf's parser) reads as a base-60 number: `1:30` -> 90, `5:2` -> 302."""


def literal_colons(value: str) -> str:
    """`value`, quoted when YAML 1.1 would read it as a base-60 number: `a:b` stays the text `a:b`
    (a range for `seeds=`, an error for an int field), never silently another number."""
    return f"'{value}'" if _SEXAGESIMAL.fullmatch(value.strip()) else value


def _expand_groups(overrides: Sequence[str]) -> list[str]:
    out = []
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"override {item!r} is not key=value")
        key, value = item.split("=", 1)
        key = config_key(key.lstrip("+"))
        if key in GROUPS:
            key = f"{key}.{GROUPS[key]}"
        out.append(f"{key}={literal_colons(value)}")
    return out


def dotlist(items: Sequence[str]) -> Any:
    """`OmegaConf.from_dotlist(items)`; a value YAML cannot read (``seeds=:``, ``scene=[a``) is a
    one-line ConfigError naming its item, not a yaml traceback."""
    try:
        return OmegaConf.from_dotlist(list(items))
    except (OmegaConfBaseException, yaml.YAMLError):
        for item in items:  # which one: each alone
            try:
                OmegaConf.from_dotlist([item])
            except (OmegaConfBaseException, yaml.YAMLError) as e:
                first = str(e).strip().splitlines()[0] if str(e).strip() else e.__class__.__name__
                raise ConfigError(f"{item}: not a value YAML reads ({first})") from None
        raise


def error_key(e: OmegaConfBaseException) -> str:
    """The config path an OmegaConf error is about ("" if it names none)."""
    key = getattr(e, "full_key", None)
    if not key:
        key = next((ln.split(":", 1)[1] for ln in str(e).splitlines() if ln.strip().startswith("full_key:")), "")
    return str(key).strip()


def omegaconf_error(e: OmegaConfBaseException) -> ConfigError:
    """The one-line ConfigError of an OmegaConf error (merging or typing a value), naming its key."""
    key = cli_key(error_key(e))
    if key and "Incompatible value 'None'" in str(e):  # `out=`: YAML reads nothing as null
        return ConfigError(f"{key}= is empty; give a value")
    where = f"{key}: " if key else ""
    return ConfigError(f"{e.__class__.__name__}: {where}{str(e).splitlines()[0]}")


def merge(base: Any, cli: Any) -> Any:
    """`cli` merged onto `base`; a value of another kind than its field's (`{a: 1}` for a list field,
    which OmegaConf reports as a bare TypeError) is a one-line ConfigError naming the key."""
    try:
        return OmegaConf.merge(base, cli)
    except TypeError:
        for key in cli:
            try:
                OmegaConf.merge(base, {key: cli[key]})
            except TypeError:
                raise ConfigError(f"{cli_key(str(key))}: a value of another kind than the key takes "
                                  f"(a list, a mapping or one value), got {cli[key]!r}") from None
        raise


def _valid_keys(node: Any, prefix: str = "") -> list[str]:
    keys = []
    for k, v in node.items():
        name = f"{prefix}{k}"
        if OmegaConf.is_dict(v):
            keys += _valid_keys(v, name + ".")
        else:
            keys.append(name)
    return keys


def _fields(section: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(section))


def _chosen_policy(cli: Any, schema: type) -> str:
    """The policy the overrides pick (the last `policy=` / `policy.name=`), else the schema's default."""
    name = OmegaConf.select(cli, "policy.name", default=None) if isinstance(cli.get("policy"), DictConfig) else None
    if name is None:
        return schema().policy.name
    if not isinstance(name, str) or not name:
        raise ConfigError(f"policy= takes one policy name (one of {', '.join(sorted(POLICY_SECTIONS))}), got {name!r}")
    return name


def _check_policy_keys(cli: Any, name: str) -> None:
    """Only the chosen policy's own fields may be set; the one-line error names them."""
    given = cli.get("policy")
    valid = _fields(policy_section(name))
    for key in given.keys() if isinstance(given, DictConfig) else ():
        if key not in valid:
            owners = [f"policy={n}" for n, c in sorted(POLICY_SECTIONS.items()) if key in _fields(c)]
            where = f" (a field of {', '.join(owners)})" if owners else ""
            fields = ", ".join(f"policy.{f}" for f in valid if f != "name")
            others = ", ".join(n for n in sorted(POLICY_SECTIONS) if n != name)
            raise ConfigError(f"policy.{key} is not a field of policy={name}{where}; valid keys of policy={name}: "
                              f"{fields} (policy=NAME picks another: {others})")


def for_chosen_policy(overrides: Sequence[str]) -> list[str]:
    """`overrides` without the `policy.<field>=` ones that only other adapters have: a sweep over
    `policy=[a,b]` sets each adapter's fields once, and each combination keeps its own."""
    expanded = _expand_groups(overrides)
    own = _fields(policy_section(_chosen_policy(dotlist(expanded), RunConfig)))
    anyone = {f for section in POLICY_SECTIONS.values() for f in _fields(section)}

    def of_another_adapter(item: str) -> bool:
        key = item.split("=", 1)[0].split(".")
        return key[0] == "policy" and len(key) > 1 and key[1] not in own and key[1] in anyone

    return [o for o, e in zip(overrides, expanded) if not of_another_adapter(e)]


def schema_for(policy_name: str, schema: type = RunConfig) -> Any:
    """The structured config of `schema` whose `policy` is the section of `policy_name` (defaults only).

    A fresh copy of a cached one: building a structured config is most of `load_config`'s time, and
    sweep workers load one config per episode.
    """
    cfg = copy.deepcopy(_schema(policy_name, schema))
    OmegaConf.set_readonly(cfg, None)
    return cfg


@functools.lru_cache(maxsize=64)
def _schema(policy_name: str, schema: type) -> Any:
    cfg = OmegaConf.structured(schema(policy=policy_section(policy_name)(name=policy_name)))
    OmegaConf.set_readonly(cfg, True)  # the cached original is never handed out
    return cfg


def run_keys(schema: type = RunConfig, policy_name: str | None = None) -> list[str]:
    """Every `key=` of `schema`: dotted leaves, `group=` shorthands and every scene's `scene.<field>`."""
    base = _schema(policy_name or schema().policy.name, schema)
    return [k for k in _valid_keys(base) if k != TASK_SECTION] + list(GROUPS) + list(_all_scene_fields())


@functools.lru_cache(maxsize=1)
def _all_scene_fields() -> tuple[str, ...]:
    from sim2d3d.tasks.registry import scene_names

    return tuple(dict.fromkeys(k for n in scene_names() for k in scene_field_keys(n)))


def _given_keys(node: dict, prefix: str = "") -> list[str]:
    """The dotted keys a command line sets (values unresolved: `out=o/${seed}` is text here)."""
    keys = []
    for k, v in node.items():
        keys += _given_keys(v, f"{prefix}{k}.") if isinstance(v, dict) and v else [f"{prefix}{k}"]
    return keys


def _check_known(cli: Any, base: Any, tool: str) -> None:
    """A key `base` does not have is one line naming the nearest ones (the scene's and the policy's own
    fields have their own checks: scene_overrides, _check_policy_keys)."""
    valid = [k for k in _valid_keys(base) if k != TASK_SECTION]
    known = set(valid)
    for key in _given_keys(OmegaConf.to_container(cli, resolve=False)):
        parts = key.split(".")
        of_a_leaf = any(".".join(parts[:i]) in known for i in range(1, len(parts)))  # `seeds={a:1}`: a bad value
        if key not in known and not of_a_leaf and parts[0] not in (TASK_SECTION, "policy"):
            scene = cli.get("scene", base.get("scene")) if TASK_SECTION in base else None
            fields = [f.key for f in scene_fields(scene)] if isinstance(scene, str) else []
            raise unknown_key(key, valid + list(GROUPS) + fields, tool)


def load_config(overrides: Sequence[str] = (), schema: type = RunConfig, *, tool: str = "run",
                auto_rounds: bool = True) -> Any:
    """Structured config of `schema` with `key=value` overrides applied and interpolations resolved.

    `policy=NAME` is read first: it decides the schema of the `policy` section (one per adapter).
    `rounds=auto` (the default) becomes the scene's `min_rounds` unless `auto_rounds` is false (a
    config of several scenes: each episode's config resolves it, see `resolve_rounds`).
    """
    cli = dotlist(_expand_groups(overrides))
    name = _chosen_policy(cli, schema)
    _check_policy_keys(cli, name)
    base = _schema(name, schema)  # read-only; the merge below makes the config's own copy of it
    _check_known(cli, base, tool)
    try:
        if TASK_SECTION in base:
            cli[TASK_SECTION] = scene_overrides(cli.get("scene", base.scene), cli)
        cfg = merge(base, cli)
        OmegaConf.set_readonly(cfg, None)  # as schema_for's copy: writable, like any config a caller builds
        OmegaConf.resolve(cfg)
    except OmegaConfBaseException as e:
        raise omegaconf_error(e) from None
    validate(cfg)
    if TASK_SECTION in cfg:
        task_config(cfg)  # the scene config's own checks
    if auto_rounds:
        resolve_rounds(cfg)
    return cfg


AUTO_ROUNDS = "auto"
"""`rounds=auto`: the scene's round budget (its task's `min_rounds`, and a sequence task's spare rounds)."""


MAX_ROUNDS = 100
"""Most rounds an episode may have: the scenes need 1 to 3; `rounds=10**9` would run for ever."""


def resolve_rounds(cfg: Any) -> Any:
    """`cfg` with `rounds=auto` replaced by its scene's round budget (`Task.round_budget` of its config:
    `min_rounds`, plus a sequence task's `spare_rounds`; what a record shows: the rounds allowed)."""
    if OmegaConf.select(cfg, "rounds", default=None) == AUTO_ROUNDS:
        from sim2d3d.tasks.registry import task_class

        cfg.rounds = int(task_class(str(cfg.scene)).round_budget(task_config(cfg)))
    return cfg


def positive(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def non_negative(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0


def int_at_least(low: int, high: int | None = None):
    """An int >= `low` (and <= `high`, when given)."""
    return lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= low and (high is None or v <= high)


def one_of(names: Sequence[str]):
    return lambda v: v in names


def perturb_level(axis: str):
    """A level of `axis` in 0..MAX_LEVEL; above 0 only for an implemented axis."""
    def ok(v: Any) -> bool:
        if not int_at_least(0, MAX_LEVEL)(v):
            return False
        if v > 0:
            from sim2d3d.perturb.registry import implemented

            return axis in implemented()
        return True
    return ok


VALUE_RULES: tuple[tuple[str, Any, str], ...] = (
    ("seed", int_at_least(0, SEED_END - 1), "a non-negative integer below 2**63"),
    ("rounds", lambda v: v == AUTO_ROUNDS or int_at_least(1, MAX_ROUNDS)(v),
     f"auto (the scene's min_rounds) or an integer in 1..{MAX_ROUNDS} (rounds of look, answer, act)"),
    ("policy.history", lambda v: isinstance(v, bool), "true or false"),
    ("render.width", int_at_least(MIN_IMAGE_PX, MAX_IMAGE_PX), f"an integer in {MIN_IMAGE_PX}..{MAX_IMAGE_PX} [px]"),
    ("render.height", int_at_least(MIN_IMAGE_PX, MAX_IMAGE_PX), f"an integer in {MIN_IMAGE_PX}..{MAX_IMAGE_PX} [px]"),
    ("render.style", one_of(RENDER_STYLES), f"one of {', '.join(RENDER_STYLES)}"),
    ("execution.control_dt", positive, "a finite number > 0 [s] (rounded to a multiple of the physics timestep)"),
    ("execution.reach_tol_m", positive, "a finite number > 0 [m]"),
    ("execution.assist", one_of(ASSIST_MODES), f"one of {', '.join(ASSIST_MODES)}"),
    ("lift.depth", one_of(LIFT_DEPTHS), f"one of {', '.join(LIFT_DEPTHS)}"),
    ("video_fps", int_at_least(1), "an integer >= 1"),
    ("policy.noise_px", non_negative, "a finite number >= 0 [px]"),
    ("policy.preset", one_of(PRESETS), f"one of {', '.join(PRESETS)}"),
    ("robot.kind", one_of(ROBOT_KINDS), f"one of {', '.join(ROBOT_KINDS)}"),
    ("robot.look", one_of(ROBOT_LOOKS), f"one of {', '.join(ROBOT_LOOKS)}"),
    ("camera", one_of(("",) + CAMERAS), f"one of {', '.join(CAMERAS)} (or '' for the scene's own)"),
    ("policy.error", one_of(ORACLE_ERRORS), f"one of {', '.join(ORACLE_ERRORS)}"),
    ("policy.error_px", non_negative, "a finite number >= 0 [px]"),
    ("policy.max_answer_chars", int_at_least(1), "an integer >= 1 [characters]"),
    *((f"perturb.{axis}", perturb_level(axis), f"a level in 0..{MAX_LEVEL} (0 = none)") for axis in AXES),
    ("perturb.split", one_of(SPLITS), f"one of {', '.join(SPLITS)}"),
)
"""(key, check, what is valid) of the run config's values: one place for `run` and the sweep."""


_ABSENT = object()


def check_values(cfg: Any, rules: Sequence[tuple[str, Any, str]]) -> None:
    """Raises a one-line ConfigError naming the first key of `rules` whose (set) value fails its check."""
    for key, ok, expected in rules:
        value = OmegaConf.select(cfg, key, default=_ABSENT)  # a key of another policy's section: absent
        if value is not _ABSENT and (value is None or not ok(value)):  # `rounds=null` is no value either
            raise ConfigError(f"{key}: expected {expected}, got {value!r}")


def validate(cfg: Any) -> None:
    """Raises a one-line ConfigError naming the first key whose value is out of range."""
    check_values(cfg, VALUE_RULES)
    depth, preset = OmegaConf.select(cfg, "lift.depth", default=None), OmegaConf.select(cfg, "policy.preset", default=None)
    if depth == "model" and preset in PRESETS and not PRESETS[preset].depth:
        with_depth = ", ".join(n for n, p in PRESETS.items() if p.depth)
        raise ConfigError(f"lift.depth: 'model' needs a preset whose trace carries a depth ({with_depth}); "
                          f"policy.preset={preset} answers in 2D")
    robot = cfg.get("robot")
    if robot is not None and robot.kind != "ours" and robot.get("look", "auto") not in ("auto", "plain"):
        raise ConfigError(f"robot.look: {robot.look!r} is for robot=ours; robot={robot.kind} is drawn with its own meshes")
    if robot is not None and robot.kind == "menagerie" and not robot.path:
        raise ConfigError("robot.path: robot=menagerie needs robot.path=DIR, the folder holding menagerie's "
                          "franka_emika_panda/panda.xml")


def check_files(cfg: Any) -> None:
    """Raises a one-line ConfigError when a file the run config names is missing (the robot's MJCF):
    checked before an episode (`run`) or a sweep's first worker starts, not when loading a config."""
    try:
        robot_xml_path(cfg.robot.kind, cfg.robot.path)
    except (ValueError, OSError) as e:
        raise ConfigError(f"robot.path: {e}") from None


def config_help(overrides: Sequence[str] = (), schema: type = RunConfig) -> str:
    """`--help` text: the defaults of `schema` with the section of the chosen policy only (`policy=NAME`)."""
    picks = [o for o in _expand_groups([o for o in overrides if "=" in o]) if o.startswith("policy.name=")]
    name = _chosen_policy(dotlist(picks), schema)
    section = policy_section(name)
    doc = (section.__doc__ or "").strip().splitlines()[0]
    others = ", ".join(n for n in sorted(POLICY_SECTIONS) if n != name)
    defaults = OmegaConf.to_container(schema_for(name, schema))
    text = (f"{doc}\n(policy=NAME picks another policy: {others}; `--help policy=NAME` shows its fields)\n\n"
            + OmegaConf.to_yaml({k: v for k, v in defaults.items() if k != TASK_SECTION}))
    if TASK_SECTION in defaults:
        text += _scene_help(next((o.split("=", 1)[1] for o in reversed(overrides) if o.startswith("scene=")),
                                 defaults.get("scene", RunConfig.scene)))
    return text


def _scene_help(scene: str) -> str:
    """The `scene.<field>=default  # type` lines of `scene`'s config."""
    fields = scene_fields(scene)
    width = max(len(f.key) + len(f.default) for f in fields) + 1
    lines = [f"{f.key}={f.default}".ljust(width) + f"  # {f.type}" for f in fields]
    return "\n".join([f"# fields of the {scene} scene (scene.<field>=value):", *lines]) + "\n"


def to_dict(cfg: Any) -> dict:
    """Plain, JSON-serialisable dict of a config; its `task` section lists every field of the scene config."""
    out = OmegaConf.to_container(cfg, resolve=True)
    if TASK_SECTION in out:
        out[TASK_SECTION] = dataclasses.asdict(task_config(cfg))
    return out
