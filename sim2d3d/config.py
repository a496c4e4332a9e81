"""Typed run configuration and `key=value` command-line overrides (Hydra's convention).

`policy=oracle` picks a group member (sets `policy.name`), `policy.noise_px=5` sets a field,
lists are written `[a,b]`. Unknown keys fail with the list of valid ones.

`scene=NAME` picks the scene and `scene.<field>=value` sets a field of that scene's config (a
`TaskConfig` subclass, e.g. `scene.n_distractors=0`). The overrides are the `task` section of the
config, `task_config(cfg)` is the whole scene config and `to_dict` records all its fields; `scene`
itself stays the name, so `out=outputs/${scene}/...` reads the name.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Sequence

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException


@dataclass
class PolicyConfig:
    """Where answers come from: `oracle` (the ground truth, as text), `hf` (a local transformers
    checkpoint), `openai` (an OpenAI-compatible chat-completions server), `replay` (a JSONL file).

    Fields are flat (`policy.model=...`); each comment says which policies read it.
    """

    name: str = "oracle"
    preset: str = "default"
    noise_px: float = 0.0  # oracle: std of Gaussian pixel noise added to box corners and trace
    # hf / openai: the model, and generation settings (part of the response-cache key)
    model: str = ""  # hf: checkpoint folder or hub id; openai: the model name the server knows
    max_new_tokens: int = 512
    temperature: float = 0.0  # 0 = greedy (the seed's evaluation); > 0 samples
    top_p: float = 1.0  # with temperature > 0
    top_k: int = 0  # with temperature > 0; 0 = off
    repetition_penalty: float = 1.0  # hf only (explicit: the checkpoint's generation_config is not used)
    sample_seed: int = 0  # with temperature > 0: torch seed (hf) / request `seed` (openai), + episode seed
    # response cache on disk: "auto" (on when generation is greedy), "on", "off"
    cache: str = "auto"
    cache_dir: str = ""  # "" = $SIM2D3D_CACHE_DIR or ~/.cache/sim2d3d/responses
    # hf: where and how the checkpoint runs
    device: str = "auto"  # "auto" (cuda if available, else cpu), "cpu", "cuda", "cuda:1", ...
    dtype: str = "auto"  # "auto" (bfloat16 on cuda, float32 on cpu), "float32", "bfloat16", "float16"
    attn_implementation: str = ""  # "" = transformers' default (sdpa); "eager", "flash_attention_2"
    batch_size: int = 8  # prompts per generate() call
    min_pixels: int | None = None  # Qwen processor resize bounds; None = the checkpoint's preprocessor_config
    max_pixels: int | None = None
    trust_remote_code: bool = False
    # openai: the server
    base_url: str = "http://127.0.0.1:8000/v1"
    api_key_env: str = ""  # name of the environment variable holding the key ("" = no key); the value is never logged
    concurrency: int = 4  # requests in flight
    timeout_s: float = 120.0  # per request (socket timeout)
    max_retries: int = 3  # on 408 / 429 / 5xx / connection errors, then the episode is a model_error
    backoff_s: float = 1.0  # first retry delay, doubled each retry (with jitter), honours Retry-After
    backoff_max_s: float = 30.0
    # replay: answers produced elsewhere (python -m sim2d3d.export, then a model run)
    replay_path: str = ""  # JSONL: scene, seed, asks, prompt_hash, answer
    replay_check_hash: bool = True  # the prompt hash in the file must match the prompt built now


@dataclass
class RobotConfig:
    """`ours` (assets/panda, primitive geoms) or `menagerie` (real meshes from `path`)."""

    kind: str = "ours"
    path: str | None = None


@dataclass
class RenderConfig:
    width: int = 640
    height: int = 480
    shadows: bool = False


@dataclass
class ExecutionConfig:
    """Control loop settings passed to sim2d3d.execute."""

    control_dt: float = 0.02
    reach_tol_m: float = 0.01


@dataclass
class RunConfig:
    """One episode: `python -m sim2d3d.run scene=wipe_table seed=3 video=true`."""

    scene: str = "wipe_table"  # scene=NAME; its config fields: scene.<field>=value (see `task`)
    seed: int = 0
    task: Any = None  # the scene.<field>=value overrides, typed by load_config (None: the scene's defaults)
    policy: PolicyConfig = field(default_factory=PolicyConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    render: RenderConfig = field(default_factory=RenderConfig)
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    video: bool = False
    video_fps: int = 25
    out: str = "outputs/${scene}/seed${seed}"
    quiet: bool = False


GROUPS = {"policy": "name", "robot": "kind"}
"""Config groups: `group=value` is shorthand for `group.<field>=value`."""

SCENE_PREFIX, TASK_SECTION = "scene.", "task"
"""`scene.<field>` on the command line is `task.<field>` in the config."""


class ConfigError(ValueError):
    """A bad override; the message says what is valid."""


def _expand_groups(overrides: Sequence[str]) -> list[str]:
    out = []
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"override {item!r} is not key=value")
        key, value = item.split("=", 1)
        key = config_key(key.lstrip("+"))
        if key in GROUPS:
            key = f"{key}.{GROUPS[key]}"
        out.append(f"{key}={value}")
    return out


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


def _scene_overrides(scene: str, cli: Any) -> dict:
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
    except OmegaConfBaseException:
        for k in given:  # one key at a time, so that the error names it
            try:
                OmegaConf.merge(tmpl, {k: given[k]})
            except OmegaConfBaseException as e:
                raise ConfigError(f"{SCENE_PREFIX}{k}={given[k]}: {str(e).splitlines()[0]}") from None
        raise
    return {k: typed[k] for k in given}


def _error_key(e: OmegaConfBaseException) -> str:
    """The config path an OmegaConf error is about ("" if it names none)."""
    key = getattr(e, "full_key", None)
    if not key:
        key = next((ln.split(":", 1)[1] for ln in str(e).splitlines() if ln.strip().startswith("full_key:")), "")
    return str(key).strip()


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
        raise ConfigError(f"{cfg.scene} scene config: {e}") from None


class SceneField(NamedTuple):
    """One field of a scene config: its command-line key, default (as typed on the command line) and type."""

    key: str
    default: str
    type: str


def scene_fields(scene: str) -> list[SceneField]:
    """Every field of `scene`'s config, in order (what `--help` lists)."""
    cls = _scene_config_class(scene)
    defaults = cls()
    return [SceneField(SCENE_PREFIX + f.name, _cli_value(getattr(defaults, f.name)), str(f.type))
            for f in dataclasses.fields(cls)]


def _cli_value(v: Any) -> str:
    """`v` as written in a `key=value` override (`true`, `[0.1,0.2]`, text as is)."""
    return v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))


def _valid_keys(node: Any, prefix: str = "") -> list[str]:
    keys = []
    for k, v in node.items():
        name = f"{prefix}{k}"
        if OmegaConf.is_dict(v):
            keys += _valid_keys(v, name + ".")
        else:
            keys.append(name)
    return keys


def load_config(overrides: Sequence[str] = (), schema: type = RunConfig) -> Any:
    """Structured config of `schema` with `key=value` overrides applied and interpolations resolved.

    Its `task` section holds the `scene.<field>` overrides, typed and checked by the scene's config
    (`task_config` gives the whole scene config).
    """
    base, cli = OmegaConf.structured(schema), None
    try:
        cli = OmegaConf.from_dotlist(_expand_groups(overrides))
        if TASK_SECTION in base:
            cli[TASK_SECTION] = _scene_overrides(cli.get("scene", base.scene), cli)
        cfg = OmegaConf.merge(base, cli)
        OmegaConf.resolve(cfg)
    except OmegaConfBaseException as e:
        key = cli_key(_error_key(e))
        valid = [k for k in _valid_keys(base) if k != TASK_SECTION] + [f"{g}=<name>" for g in GROUPS]
        if TASK_SECTION in base:
            valid += [f.key for f in scene_fields((cli or {}).get("scene", base.scene))]
        where = f"{key}: " if key else ""
        msg = f"{e.__class__.__name__}: {where}{str(e).splitlines()[0]}"
        raise ConfigError(f"{msg}\nvalid keys: {', '.join(valid)}") from None
    if TASK_SECTION in cfg:
        task_config(cfg)  # the scene config's own checks
    return cfg


def to_dict(cfg: Any) -> dict:
    """Plain, JSON-serialisable dict of a config; its `task` section lists every field of the scene config."""
    out = OmegaConf.to_container(cfg, resolve=True)
    if TASK_SECTION in out:
        out[TASK_SECTION] = dataclasses.asdict(task_config(cfg))
    return out
