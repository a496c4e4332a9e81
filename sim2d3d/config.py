"""Typed run configuration and `key=value` command-line overrides (Hydra's convention).

`policy=oracle` picks a group member (sets `policy.name`), `policy.noise_px=5` sets a field,
lists are written `[a,b]`. Unknown keys fail with the list of valid ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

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

    scene: str = "wipe_table"
    seed: int = 0
    policy: PolicyConfig = field(default_factory=PolicyConfig)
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


def load_config(overrides: Sequence[str] = (), schema: type = RunConfig) -> Any:
    """Structured config of `schema` with `key=value` overrides applied and interpolations resolved."""
    base = OmegaConf.structured(schema)
    try:
        cli = OmegaConf.from_dotlist(_expand_groups(overrides))
        cfg = OmegaConf.merge(base, cli)
        OmegaConf.resolve(cfg)
    except OmegaConfBaseException as e:
        valid = ", ".join(_valid_keys(base) + [f"{g}=<name>" for g in GROUPS])
        raise ConfigError(f"{e.__class__.__name__}: {str(e).splitlines()[0]}\nvalid keys: {valid}") from None
    return cfg


def to_dict(cfg: Any) -> dict:
    """Plain, JSON-serialisable dict of a config."""
    return OmegaConf.to_container(cfg, resolve=True)
