"""The typed sections of a run's configuration: one per policy adapter, robot, render, execution,
and `RunConfig` that holds them (the scene's own fields are its `TaskConfig`, see config.scene)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class PolicyConfig:
    """What every policy has: its registered `name` (set by `policy=NAME`) and the prompt protocol.

    Each built-in adapter has its own section (below); `policy=NAME` picks it, and only its fields
    may be set. A plugin policy gets this section unless it registers its own.
    """

    name: str = ""
    preset: str = "default"  # prompt protocol; fixes the answer's coordinate convention
    max_answer_chars: int = 100_000  # longer answers are not parsed: parse failure `too_long` (>= 1)
    history: bool = False  # rounds > 1: a later round's prompt also shows the previous round's answer


@dataclass
class OracleConfig(PolicyConfig):
    """`policy=oracle`: the ground truth, as answer text (optionally with seeded pixel noise)."""

    name: str = "oracle"
    noise_px: float = 0.0  # std of the Gaussian pixel noise added to box corners and trace [px]
    error: str = "none"  # an error family real models make (ORACLE_ERRORS; see sim2d3d.policies.errors)
    error_px: float = 0.0  # its magnitude [px] (>= 0; what it means per family: sim2d3d.policies.errors)


ORACLE_ERRORS = ("none", "gaussian", "offset", "scale", "rotation", "endpoint", "reverse", "drop_points",
                 "shift_box", "wrong_object", "truncate")
"""The valid `policy.error=` families of the oracle (each one function in sim2d3d.policies.errors)."""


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
    timeout_s: float = 120.0  # total deadline per request attempt (connect + headers + body) [s]
    max_retries: int = 3  # on 408 / 429 / 5xx / connection errors, then the episode is a model_error
    backoff_s: float = 1.0  # first retry delay [s], doubled each retry (with jitter), honours Retry-After
    backoff_max_s: float = 30.0  # cap of the own backoff [s]; a server's Retry-After may ask for more, up to:
    retry_after_max_s: float = 120.0  # longest Retry-After honoured [s]; a longer one ends the request (model_error)
    max_response_bytes: int = 1_000_000  # larger response bodies are not read: a `response_too_large` model_error


@dataclass
class ReplayConfig(PolicyConfig):
    """`policy=replay`: answers produced elsewhere (python -m sim2d3d.export, then a model run)."""

    name: str = "replay"
    replay_path: str = ""  # JSONL: scene, seed, asks, prompt_hash, answer
    replay_check_hash: bool = True  # the prompt hash in the file must match the prompt built now


@dataclass
class ExpertConfig(PolicyConfig):
    """`policy=expert`: the scene's privileged 3D expert plan, executed directly (no answer, parse or lift)."""

    name: str = "expert"


POLICY_SECTIONS: dict[str, type] = {"oracle": OracleConfig, "hf": HFConfig, "openai": OpenAIConfig,
                                    "replay": ReplayConfig, "expert": ExpertConfig}
"""The config section of each policy name (plugins add theirs through `policies.base.register`)."""


def policy_section(name: str) -> type:
    """The section class of policy `name` (the bare :class:`PolicyConfig` for an unknown name)."""
    return POLICY_SECTIONS.get(name, PolicyConfig)


@dataclass
class RobotConfig:
    """`ours` (assets/panda, primitive geoms) or `menagerie` (real meshes from `path`)."""

    kind: str = "ours"
    path: str | None = None
    look: str = "auto"  # ROBOT_LOOKS: how `ours` is drawn: "auto" = "shells" smooth link shells, "plain" primitives


MIN_IMAGE_PX = 64
"""Smallest image side accepted [px]: below, a scene's affordance object may cover no pixel (8x8:
wipe_table, 32x32: open_door seed 0), and the episode cannot start. 48 still worked for every scene."""

MAX_IMAGE_PX = 4096
"""Largest image side accepted [px] (4K): an offscreen framebuffer of 100000 px is no GL's, and each
image is held several times (RGB, depth, overlays)."""


@dataclass
class RenderConfig:
    """The camera image: `width` x `height` [px], each in MIN_IMAGE_PX..MAX_IMAGE_PX."""

    width: int = 640
    height: int = 480
    shadows: bool = True  # the studio's key light casts shadows (sim2d3d.library.look.SHADOW_SIZE map)
    style: str = "studio"  # RENDER_STYLES: "studio" wood table with legs, tiled floor, walls, three lights
    # (the key one casts shadows with render.shadows=true); "flat" the plain tabletop (faster, untextured);
    # what is drawn only, never the physics


RENDER_STYLES = ("flat", "studio")
"""The valid `render.style=` looks (each built by sim2d3d.library.look.apply_style)."""


@dataclass
class ExecutionConfig:
    """Control loop settings passed to sim2d3d.execute."""

    control_dt: float = 0.02  # [s] > 0, rounded to a multiple of the physics timestep
    reach_tol_m: float = 0.01  # [m] > 0
    assist: str = "literal"  # ASSIST_MODES: "literal" executes the answer as given, "refined" adds what a
    # deployed stack observes (the grasp snapped to the object seen in depth; sim2d3d.lift.refine)


ASSIST_MODES = ("literal", "refined")
"""The valid `execution.assist=` modes."""


@dataclass
class LiftConfig:
    """How answers become 3D points (sim2d3d.lift)."""

    depth: str = "auto"  # LIFT_DEPTHS: where a trace point lies on its camera ray: "surface" (the depth
    # buffer's surface under the pixel), "model" (the answer's own depth per point; presets with depth
    # only), "auto" (model for a preset whose trace carries a depth, surface otherwise)


LIFT_DEPTHS = ("auto", "surface", "model")
"""The valid `lift.depth=` modes."""


@dataclass
class PerturbConfig:
    """`perturb.<axis>=LEVEL`: controlled variation of the episode (0 = none, 1-3 increasingly strong;
    each level's meaning in units: `python -m sim2d3d.perturb`, sim2d3d.perturb.levels)."""

    camera: int = 0  # viewpoint (azimuth, elevation, distance) and field of view
    light: int = 0  # intensity, direction, colour temperature, shadows
    texture: int = 0  # table, floor and wall materials
    distractors: int = 0  # more clutter, look-alikes of the task object
    appearance: int = 0  # the task object's colour / material within its category
    language: int = 0  # the instruction paraphrased from a written bank
    robot_init: int = 0  # joint-space noise on the start pose
    sensor: int = 0  # blur, noise and JPEG on the prompt image
    split: str = "in"  # PERTURB_SPLITS: "in" the axes' in-domain banks, "out" their held-out parts (OOD sets)


@dataclass
class RunConfig:
    """One episode: `python -m sim2d3d.run scene=wipe_table seed=3 video=true`."""

    scene: str = "wipe_table"  # scene=NAME; its config fields: scene.<field>=value (see `task`)
    seed: int = 0
    task: Any = None  # the scene.<field>=value overrides, typed by load_config (None: the scene's defaults)
    policy: PolicyConfig = field(default_factory=OracleConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    camera: str = ""  # CAMERAS: the named view rendered (front, near, side); "" = the scene's own (near)
    render: RenderConfig = field(default_factory=RenderConfig)
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    lift: LiftConfig = field(default_factory=LiftConfig)
    perturb: PerturbConfig = field(default_factory=PerturbConfig)
    rounds: Any = "auto"  # >= 1: look, answer and act up to this many times, until the task is done; auto: the
    # scene's round budget (its min_rounds: 1, or one per step; a sequence task adds its spare_rounds)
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
