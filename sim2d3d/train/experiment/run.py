"""The experiment's stages in order, its manifest, and what a run returns."""

from __future__ import annotations

import csv
import json
import platform
from dataclasses import asdict
from pathlib import Path
from typing import NamedTuple

from sim2d3d.train.experiment import arms, data, evaluate, plots, table
from sim2d3d.train.experiment.settings import ExperimentSettings, identity, resolved
from sim2d3d.train.experiment.stages import Stage, done, run_stages, torch_threads, write_json

OOD_NOTE = ("OOD: the test split's episodes at other seeds, seen through {ood} (a viewpoint no training, val or "
            "ID-test image has); ID: the test split, the training camera.")


def _curves(ctx) -> dict:
    result = evaluate.curves(ctx)
    with open(ctx.out / "curves.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["arm", "step", "val_success_rate", "val_iou", "val_answer_failure_rate"])
        for name, pts in result.items():
            for p in pts:
                w.writerow([name, p["step"], p["success_rate"], p["iou"], p["answer_failure_rate"]])
    return result


def _table(ctx) -> dict:
    note = (f"Measured by `python -m sim2d3d.train.experiment profile={ctx.s.profile}`: scenes "
            f"{', '.join(ctx.s.scenes)}; success with its Wilson 95 % interval; IoU, DFD, HD, RMSE as the sweep "
            "summary gives them (failures counted at each metric's penalty). " + OOD_NOTE.format(ood=" ".join(ctx.s.ood)))
    return table.write_table(ctx.out, done(ctx.out, "evaluate")["result"], note)


STAGES = [
    Stage("model", data.build_model),
    Stage("data", data.build_sets),
    *(Stage(name, lambda ctx, name=name: arms.train_arm(ctx, name)) for name in arms.ARM_NAMES),
    Stage("evaluate", evaluate.evaluate),
    Stage("curves", _curves),
    Stage("compare", evaluate.compare),
    Stage("table", _table),
    Stage("plots", lambda ctx: plots.write_plots(ctx, done(ctx.out, "curves")["result"])),
]


class ExperimentResult(NamedTuple):
    out: str
    stages: list  # StageOutcome per stage run or skipped
    manifest: dict


def check_manifest(out: Path, s: ExperimentSettings) -> None:
    """A rerun into `out` must be the same experiment (a ValueError names the first key that differs)."""
    path = out / "manifest.json"
    if not path.is_file():
        return
    before = json.loads(path.read_text())["identity"]
    now = json.loads(json.dumps(identity(s)))
    for key in sorted(set(before) | set(now)):
        if before.get(key) != now.get(key):
            raise ValueError(f"{out} holds another experiment: {key}={before.get(key)!r} there, {now.get(key)!r} now "
                             "(use another out=, or the same settings to resume)")


def manifest(out: Path, s: ExperimentSettings) -> dict:
    """Settings, each stage's result (model size and image input, splits, arms' seeds and budgets), versions."""
    import sim2d3d

    stages = {st.name: (done(out, st.name) or {}) for st in STAGES}
    return {"identity": identity(s), "settings": asdict(s), "ood": OOD_NOTE.format(ood=" ".join(s.ood)),
            "stages": {k: {"wall_s": v.get("wall_s"), "cpu_s": v.get("cpu_s"), "result": v.get("result")}
                       for k, v in stages.items() if v},
            "versions": {"sim2d3d": getattr(sim2d3d, "__version__", None), "python": platform.python_version(),
                         **_versions()}}


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for pkg in ("torch", "transformers", "trl", "mujoco"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


def run_experiment(s: ExperimentSettings, log=print) -> ExperimentResult:
    """Runs (or resumes) the experiment `s` into `s.out`; the manifest is rewritten after every run."""
    s = resolved(s)
    out = Path(s.out)
    check_manifest(out, s)
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "manifest.json", manifest(out, s))
    ctx = data.Context(out, s)
    try:
        with torch_threads(s.torch_threads):
            outcomes = run_stages(ctx, STAGES, s.stop_after, log)
    finally:
        write_json(out / "manifest.json", manifest(out, s))
    return ExperimentResult(str(out), outcomes, manifest(out, s))
