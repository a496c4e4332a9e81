"""Typed run configuration and `key=value` command-line overrides (Hydra's convention).

`policy=oracle` picks a group member (sets `policy.name`), `policy.noise_px=5` sets a field,
lists are written `[a,b]`. Unknown keys fail with the list of valid ones. Each policy adapter has its
own section (`OracleConfig`, `HFConfig`, `OpenAIConfig`, `ReplayConfig`): `policy=NAME` is read first
and decides which fields `policy.<field>=` may set.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Sequence

import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException


@dataclass
class PolicyConfig:
    """What every policy has: its registered `name` (set by `policy=NAME`) and the prompt protocol.

    Each built-in adapter has its own section (below); `policy=NAME` picks it, and only its fields
    may be set. A plugin policy gets this section unless it registers its own.
    """

    name: str = ""
    preset: str = "default"  # prompt protocol; fixes the answer's coordinate convention


@dataclass
class OracleConfig(PolicyConfig):
    """`policy=oracle`: the ground truth, as answer text (optionally with seeded pixel noise)."""

    name: str = "oracle"
    noise_px: float = 0.0  # std of the Gaussian pixel noise added to box corners and trace [px]


@dataclass
class ModelPolicyConfig(PolicyConfig):
    """Shared by the model adapters (hf, openai): the model, generation settings and response cache."""

    model: str = ""  # hf: checkpoint folder or hub id; openai: the model name the server knows
    # generation settings (part of the response-cache key)
    max_new_tokens: int = 512
    temperature: float = 0.0  # 0 = greedy (the seed's evaluation); > 0 samples
    top_p: float = 1.0  # with temperature > 0
    top_k: int = 0  # with temperature > 0; 0 = off
    sample_seed: int = 0  # with temperature > 0: torch seed (hf) / request `seed` (openai), + episode seed
    # response cache on disk: "auto" (on when generation is greedy), "on", "off"
    cache: str = "auto"
    cache_dir: str = ""  # "" = $SIM2D3D_CACHE_DIR or ~/.cache/sim2d3d/responses


@dataclass
class HFConfig(ModelPolicyConfig):
    """`policy=hf`: a local transformers checkpoint (Qwen2.5-VL family), run in this process."""

    name: str = "hf"
    repetition_penalty: float = 1.0  # explicit: the checkpoint's generation_config is not used
    device: str = "auto"  # "auto" (cuda if available, else cpu), "cpu", "cuda", "cuda:1", ...
    dtype: str = "auto"  # "auto" (bfloat16 on cuda, float32 on cpu), "float32", "bfloat16", "float16"
    attn_implementation: str = ""  # "" = transformers' default (sdpa); "eager", "flash_attention_2"
    batch_size: int = 8  # prompts per generate() call
    min_pixels: int | None = None  # Qwen processor resize bounds; None = the checkpoint's preprocessor_config
    max_pixels: int | None = None
    trust_remote_code: bool = False


@dataclass
class OpenAIConfig(ModelPolicyConfig):
    """`policy=openai`: an OpenAI-compatible chat-completions server (vLLM, SGLang, hosted APIs)."""

    name: str = "openai"
    base_url: str = "http://127.0.0.1:8000/v1"
    api_key_env: str = ""  # name of the environment variable holding the key ("" = no key); the value is never logged
    concurrency: int = 4  # requests in flight
    timeout_s: float = 120.0  # per request (socket timeout) [s]
    max_retries: int = 3  # on 408 / 429 / 5xx / connection errors, then the episode is a model_error
    backoff_s: float = 1.0  # first retry delay [s], doubled each retry (with jitter), honours Retry-After
    backoff_max_s: float = 30.0


@dataclass
class ReplayConfig(PolicyConfig):
    """`policy=replay`: answers produced elsewhere (python -m sim2d3d.export, then a model run)."""

    name: str = "replay"
    replay_path: str = ""  # JSONL: scene, seed, asks, prompt_hash, answer
    replay_check_hash: bool = True  # the prompt hash in the file must match the prompt built now


POLICY_SECTIONS: dict[str, type] = {"oracle": OracleConfig, "hf": HFConfig, "openai": OpenAIConfig,
                                    "replay": ReplayConfig}
"""The config section of each policy name (plugins add theirs through `policies.base.register`)."""


def policy_section(name: str) -> type:
    """The section class of policy `name` (the bare :class:`PolicyConfig` for an unknown name)."""
    return POLICY_SECTIONS.get(name, PolicyConfig)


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

    scene: str = "wipe_table"
    seed: int = 0
    policy: PolicyConfig = field(default_factory=OracleConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    render: RenderConfig = field(default_factory=RenderConfig)
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    camera_jitter: bool = False  # a small seeded move of the scene camera (every scene)
    video: bool = False
    video_fps: int = 25
    out: str = "outputs/${scene}/seed${seed}"
    quiet: bool = False


GROUPS = {"policy": "name", "robot": "kind"}
"""Config groups: `group=value` is shorthand for `group.<field>=value`."""


class ConfigError(ValueError):
    """A bad override; the message says what is valid."""


def _expand_groups(overrides: Sequence[str]) -> list[str]:
    out = []
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"override {item!r} is not key=value")
        key, value = item.split("=", 1)
        key = key.lstrip("+")
        if key in GROUPS:
            key = f"{key}.{GROUPS[key]}"
        out.append(f"{key}={value}")
    return out


def _valid_keys(node: Any, prefix: str = "") -> list[str]:
    keys = []
    for k, v in node.items():
        name = f"{prefix}{k}"
        if OmegaConf.is_config(v):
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
    own = _fields(policy_section(_chosen_policy(OmegaConf.from_dotlist(expanded), RunConfig)))
    anyone = {f for section in POLICY_SECTIONS.values() for f in _fields(section)}

    def of_another_adapter(item: str) -> bool:
        key = item.split("=", 1)[0].split(".")
        return key[0] == "policy" and len(key) > 1 and key[1] not in own and key[1] in anyone

    return [o for o, e in zip(overrides, expanded) if not of_another_adapter(e)]


def schema_for(policy_name: str, schema: type = RunConfig) -> Any:
    """The structured config of `schema` whose `policy` is the section of `policy_name` (defaults only)."""
    return OmegaConf.structured(schema(policy=policy_section(policy_name)(name=policy_name)))


def load_config(overrides: Sequence[str] = (), schema: type = RunConfig) -> Any:
    """Structured config of `schema` with `key=value` overrides applied and interpolations resolved.

    `policy=NAME` is read first: it decides the schema of the `policy` section (one per adapter).
    """
    try:
        cli = OmegaConf.from_dotlist(_expand_groups(overrides))
    except (OmegaConfBaseException, yaml.YAMLError) as e:  # e.g. a value YAML cannot read: `key=...`
        raise ConfigError(f"{e.__class__.__name__}: {str(e).splitlines()[0]}") from None
    name = _chosen_policy(cli, schema)
    _check_policy_keys(cli, name)
    base = schema_for(name, schema)
    try:
        cfg = OmegaConf.merge(base, cli)
        OmegaConf.resolve(cfg)
    except OmegaConfBaseException as e:
        valid = ", ".join(_valid_keys(base) + [f"{g}=<name>" for g in GROUPS])
        raise ConfigError(f"{e.__class__.__name__}: {str(e).splitlines()[0]}\nvalid keys: {valid}") from None
    return cfg


def config_help(overrides: Sequence[str] = (), schema: type = RunConfig) -> str:
    """`--help` text: the defaults of `schema` with the section of the chosen policy only (`policy=NAME`)."""
    picks = [o for o in _expand_groups([o for o in overrides if "=" in o]) if o.startswith("policy.name=")]
    name = _chosen_policy(OmegaConf.from_dotlist(picks), schema)
    section = policy_section(name)
    doc = (section.__doc__ or "").strip().splitlines()[0]
    others = ", ".join(n for n in sorted(POLICY_SECTIONS) if n != name)
    return (f"{doc}\n(policy=NAME picks another policy: {others}; `--help policy=NAME` shows its fields)\n\n"
            + OmegaConf.to_yaml(schema_for(name, schema)))


def to_dict(cfg: Any) -> dict:
    """Plain, JSON-serialisable dict of a config."""
    return OmegaConf.to_container(cfg, resolve=True)
