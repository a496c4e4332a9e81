"""The experiment's data: the model built from random init, and the splits made with
`python -m sim2d3d.dataset` (train, its first half, val, test, and the out-of-domain test set)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

from sim2d3d.config.selection import parse_seeds
from sim2d3d.dataset.config import absolute_seed


class Context(NamedTuple):
    out: Path
    s: object  # ExperimentSettings, resolved


SETS = {"train": ("id", "train"), "half": ("half", "train"), "val": ("id", "val"), "test": ("id", "test"),
        "ood": ("ood", "test")}
"""Each set's dataset folder (under data/) and split."""


def indices(ctx: Context, name: str) -> list[int]:
    """The split-relative indices of set `name` (half: the first half of train's, at least one)."""
    s = ctx.s
    spec = {"train": s.train_seeds, "half": s.train_seeds, "val": s.val_seeds, "test": s.test_seeds,
            "ood": s.ood_seeds}[name]
    idx = [int(i) for i in parse_seeds(spec)]
    return idx[: max(1, len(idx) // 2)] if name == "half" else idx


def seeds(ctx: Context, name: str) -> list[int]:
    """The absolute scene seeds of set `name` (what a sweep over it runs)."""
    return [absolute_seed(SETS[name][1], i) for i in indices(ctx, name)]


def overrides(ctx: Context, name: str) -> list[str]:
    """RunConfig overrides of set `name` (the OOD change for ood; none otherwise)."""
    return list(ctx.s.ood) if name == "ood" else []


def dataset_dir(ctx: Context, name: str) -> Path:
    return ctx.out / "data" / SETS[name][0]


def base_model_dir(ctx: Context) -> Path:
    return ctx.out / "model" / "untrained"


def build_model(ctx: Context) -> dict:
    """The random-init Qwen2.5-VL checkpoint (the floor, and where SFT starts), with its size and image input."""
    from sim2d3d.train.random_qwen import build_random_qwen, parameter_count

    s = ctx.s
    out = build_random_qwen(base_model_dir(ctx), seed=int(s.model_seed), hidden=int(s.hidden), layers=int(s.layers),
                            max_pixels=int(s.max_pixels), vision_hidden=int(s.vision_hidden),
                            vision_depth=int(s.vision_depth))
    return {"dir": str(out), "parameters": parameter_count(out), "image_input": image_input(out),
            "architecture": "Qwen2_5_VLForConditionalGeneration (random init)", "hidden": s.hidden, "layers": s.layers,
            "vision_hidden": s.vision_hidden, "vision_depth": s.vision_depth, "model_seed": s.model_seed,
            "disk_bytes": sum(p.stat().st_size for p in Path(out).iterdir() if p.is_file())}


def image_input(model_dir: Path, width: int = 640, height: int = 480) -> dict:
    """What the processor makes of a rendered width x height image: its resized size and token count."""
    from transformers.models.qwen2_vl.image_processing_qwen2_vl import smart_resize

    cfg = json.loads((Path(model_dir) / "preprocessor_config.json").read_text())
    factor = cfg["patch_size"] * cfg["merge_size"]
    h, w = smart_resize(height, width, factor=factor, min_pixels=cfg["min_pixels"], max_pixels=cfg["max_pixels"])
    return {"rendered": [width, height], "resized": [int(w), int(h)], "max_pixels": cfg["max_pixels"],
            "image_tokens": int(h * w) // (factor * factor)}


def build_sets(ctx: Context) -> dict:
    """Every set with `python -m sim2d3d.dataset` (its main, in this process); each is resumable."""
    from sim2d3d.dataset.__main__ import main

    made = {}
    for name, (folder, split) in SETS.items():
        idx = indices(ctx, name)
        argv = [f"scenes=[{','.join(ctx.s.scenes)}]", f"seeds=[{','.join(map(str, idx))}]", f"split={split}",
                f"preset={ctx.s.preset}", f"out={ctx.out / 'data' / folder}", f"workers={int(ctx.s.eval_workers)}", "progress=false",
                *overrides(ctx, name)]
        if main(argv) != 0:
            raise RuntimeError(f"python -m sim2d3d.dataset {' '.join(argv)} failed")
        made[name] = {"folder": str(ctx.out / "data" / folder), "split": split, "indices": _runs(idx),
                      "seeds": _runs(seeds(ctx, name)), "episodes": len(idx) * len(ctx.s.scenes),
                      "overrides": overrides(ctx, name), "command": "python -m sim2d3d.dataset " + " ".join(argv)}
    return made


def _runs(values: list[int]) -> str:
    """`a:b` for a contiguous run (b excluded), else the list."""
    if values and values == list(range(values[0], values[-1] + 1)):
        return f"{values[0]}:{values[-1] + 1}"
    return ",".join(map(str, values))
