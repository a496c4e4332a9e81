"""The experiment's settings: every key, its profile defaults (`smoke`, `full`) and valid values.

A profile fills every key not given on the command line; `key=value` items override it. Seeds are
split-relative indices of `python -m sim2d3d.dataset` (train i -> scene seed 1 000 000 + i, val
2 000 000 + i, test 3 000 000 + i). The defaults sit far from the indices the tests (0-29) and the
docs' examples (0-1000) use, and the smoke profile's far from the full one's, so neither is ever
tuned on by the other.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, ClassVar

from sim2d3d.config.load import int_at_least, non_negative, one_of, positive

PROFILES = ("smoke", "full")
SINGLE_STEP = ("insert_round_peg", "open_door", "open_drawer", "place_next_to", "press_button", "push_to_target",
               "put_in_bowl", "wipe_table")
"""The single-step scenes (put_both_in_bowl and drawer_then_place need 2 rounds)."""


@dataclass
class ExperimentSettings:
    """`python -m sim2d3d.train.experiment out=DIR profile=smoke|full [key=value ...]` (None: the profile's)."""

    rules: ClassVar[tuple] = (
        ("profile", one_of(PROFILES), " | ".join(PROFILES)),
        *((k, int_at_least(1), "an integer >= 1") for k in (
            "sft_steps", "sft_batch", "grpo_steps", "grpo_prompts", "layers", "vision_depth", "eval_max_new_tokens",
            "eval_batch", "grpo_max_completion", "curve_points", "sim_workers", "eval_workers", "torch_threads")),
        *((k, int_at_least(0), "an integer >= 0") for k in ("model_seed", "sft_seed", "grpo_seed", "sft_threads")),
        ("num_generations", int_at_least(2, 1024), "an integer in 2..1024"),
        ("hidden", int_at_least(16), "a multiple of 16 >= 16"), ("vision_hidden", int_at_least(8), "a multiple of 8 >= 8"),
        ("max_pixels", int_at_least(3136), "an integer >= 3136 (56 x 56)"),
        *((k, positive, "a finite number > 0") for k in ("sft_lr", "grpo_lr", "temperature")),
        ("beta", non_negative, "a finite number >= 0"),
        ("stop_after", lambda v: v == "" or v in STAGE_NAMES, "empty or a stage name"))

    out: str = ""
    profile: str = "smoke"
    stop_after: str = ""  # stop once this stage is done (a pilot, or the resume test); rerun to go on
    # data (split-relative indices; see the module docstring)
    scenes: Any = None
    train_seeds: str | None = None
    val_seeds: str | None = None
    test_seeds: str | None = None
    ood_seeds: str | None = None  # test-split indices of the out-of-domain set
    ood: Any = None  # RunConfig overrides making the OOD set, e.g. [camera=front] (the default view is near)
    preset: str = "default"
    # model (random init, Qwen2.5-VL architecture)
    hidden: int | None = None
    layers: int | None = None
    vision_hidden: int | None = None
    vision_depth: int | None = None
    max_pixels: int | None = None  # the processor resizes each image to at most this many pixels
    model_seed: int = 0
    # SFT (arms 1 and 2)
    sft_steps: int | None = None
    sft_lr: float | None = None
    sft_batch: int | None = None
    sft_seed: int = 0
    # GRPO (arms 3-5, from arm 2's checkpoint)
    grpo_steps: int | None = None
    grpo_prompts: int | None = None  # prompts per step (completions per step = grpo_prompts x num_generations)
    num_generations: int | None = None
    grpo_lr: float | None = None
    beta: float | None = None
    temperature: float | None = None
    grpo_max_completion: int | None = None
    grpo_seed: int = 0
    sim_workers: int = 2
    torch_threads: int = 1  # torch's intra-op threads in this process (1: no spinning against the simulator)
    sft_threads: int = 0  # torch's threads while an SFT arm trains (0: every core; no simulator runs beside it)
    # evaluation (the same sweep for every policy)
    eval_max_new_tokens: int | None = None
    eval_batch: int = 8
    eval_workers: int = 2  # worker processes of the sets (python -m sim2d3d.dataset) and of the sweeps
    curve_points: int | None = None  # checkpoints per arm evaluated on val for the learning curves


SMOKE = dict(
    scenes=["open_door", "push_to_target"], train_seeds="20000:20008", val_seeds="20000:20002",
    test_seeds="20000:20002", ood_seeds="25000:25002", ood=["camera=front"],
    hidden=128, layers=2, vision_hidden=32, vision_depth=2, max_pixels=50176,
    sft_steps=120, sft_lr=3e-3, sft_batch=4, grpo_steps=2, grpo_prompts=2, num_generations=4, grpo_lr=1e-4,
    beta=0.0, temperature=1.0, grpo_max_completion=128, eval_max_new_tokens=128, curve_points=2)
"""A handful of rows, every stage; SFT learns its 16 rows (the loss and val IoU assertions: at 120 steps
the loss falls from 6.2 to 0.31, val IoU 0 -> 0.21; 200 steps cost the test ~60 CPU s more). Answers
are up to ~110 tokens (Qwen's tokenizer writes numbers digit by digit): the token limits leave room."""

FULL = dict(
    scenes=list(SINGLE_STEP), train_seeds="10000:10050", val_seeds="10000:10010", test_seeds="10000:10025",
    ood_seeds="15000:15025", ood=["camera=front"],
    hidden=256, layers=4, vision_hidden=64, vision_depth=2, max_pixels=50176,
    sft_steps=1500, sft_lr=1e-3, sft_batch=8, grpo_steps=60, grpo_prompts=2, num_generations=4, grpo_lr=1e-5,
    beta=0.0, temperature=1.0, grpo_max_completion=144, eval_max_new_tokens=144, curve_points=4)
"""The experiment: 8 single-step scenes, 50 train episodes each, a ~3 M-parameter model."""

STAGE_NAMES = ("model", "data", "sft_all", "sft_half", "grpo_open", "grpo_sim", "grpo_both", "evaluate", "curves",
               "compare", "table", "plots")


def resolved(s: ExperimentSettings) -> ExperimentSettings:
    """`s` with every None filled from its profile (a new object)."""
    base = SMOKE if s.profile == "smoke" else FULL
    values = {f.name: getattr(s, f.name) for f in fields(s)}
    for key, value in base.items():
        if values[key] is None:
            values[key] = value
    if values["hidden"] % 16 or values["vision_hidden"] % 8:
        raise ValueError(f"hidden must be a multiple of 16 and vision_hidden of 8, got {values['hidden']}, "
                         f"{values['vision_hidden']}")
    values["scenes"] = [values["scenes"]] if isinstance(values["scenes"], str) else list(values["scenes"])
    values["ood"] = [values["ood"]] if isinstance(values["ood"], str) else list(values["ood"])
    return ExperimentSettings(**values)


def identity(s: ExperimentSettings) -> dict:
    """What makes two runs the same experiment (a rerun must match it; `stop_after` and workers do not)."""
    skip = {"stop_after", "sim_workers", "eval_workers", "torch_threads", "sft_threads", "out"}
    return {f.name: getattr(s, f.name) for f in fields(s) if f.name not in skip}
