"""Does a trained arm read the image? Two checks on an evaluation set's sweep records, beside the table:

- the **scene prior**: a constant answer per scene, the mean of the training rows' ground-truth boxes
  (the rows the arm was trained on: all of train for arm 1, the half for the others), scored by IoU
  on the set's ground truth as the arm is (a mean IoU with a bootstrap 95 % interval). An arm whose
  IoU is near its prior's answers each scene's usual box;
- **tracking**: within each scene, the Pearson correlation between the predicted box's centre and the
  true one's (x and y, over the scene's episodes with a parsed box); near 0 when the answer does not
  follow the object.

`python -m sim2d3d.train.experiment.grounding out=DIR [set=test]` writes `grounding.md` and
`grounding.csv` into the experiment's folder DIR (after its `evaluate` stage).
"""

from __future__ import annotations

import csv
import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import NamedTuple

import numpy as np

from sim2d3d.metrics.box import iou
from sim2d3d.train.experiment.arms import ARM_NAMES, arm
from sim2d3d.train.experiment.evaluate import EVAL_SETS

PRIOR_ROWS = {"sft_all": "id"}
"""The dataset folder (under data/) whose train rows an arm saw; every other arm: `half`."""
BOOTSTRAP = 2000


class Grounding(NamedTuple):
    """One arm on one set: its IoU and its scene prior's (mean, 95 % bootstrap interval), and the mean
    over scenes of the within-scene correlation of predicted and true box centres (x, y)."""

    arm: str
    episodes: int
    iou: tuple[float, float, float]
    prior_iou: tuple[float, float, float]
    track_x: float
    track_y: float
    track_x_by_scene: dict


def scene_prior(rows) -> dict[str, np.ndarray]:
    """Per scene, the mean xyxy of the rows' ground-truth boxes (`rows`: dicts with scene, gt_box)."""
    boxes = defaultdict(list)
    for r in rows:
        box = r["gt_box"]
        boxes[r["scene"]].append(json.loads(box) if isinstance(box, str) else box)
    return {s: np.mean(np.asarray(b, float), axis=0) for s, b in boxes.items()}


def mean_ci(values, seed: int = 0) -> tuple[float, float, float]:
    """Mean and percentile-bootstrap 95 % interval (BOOTSTRAP resamples)."""
    v = np.asarray(values, float)
    rng = np.random.default_rng(seed)
    means = v[rng.integers(0, len(v), size=(BOOTSTRAP, len(v)))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    return float(v.mean()), float(lo), float(hi)


def pearson(a, b) -> float:
    """Pearson's r of two equal-length samples; nan when either is constant or shorter than 3."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 3 or a.std() == 0 or b.std() == 0:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def _centre(box) -> np.ndarray:
    b = np.asarray(box, float)
    return np.array([(b[0] + b[2]) / 2, (b[1] + b[3]) / 2])


def check(records: list[dict], prior: dict[str, np.ndarray], name: str = "") -> Grounding:
    """The two checks on one sweep's records (each with scene, ground_truth.box, prediction.box or
    none: an unreadable answer scores IoU 0, as in the table)."""
    ious, prior_ious = [], []
    pairs = defaultdict(list)
    for r in records:
        truth = r["ground_truth"]["box"]
        pred = (r.get("prediction") or {}).get("box")
        ious.append(iou(pred, truth) if pred is not None else 0.0)
        prior_ious.append(iou(prior[r["scene"]], truth) if r["scene"] in prior else 0.0)
        if pred is not None:
            pairs[r["scene"]].append((_centre(pred), _centre(truth)))
    by_scene = {s: [pearson([p[0][k] for p in v], [p[1][k] for p in v]) for k in (0, 1)] for s, v in sorted(pairs.items())}
    track = np.array(list(by_scene.values()), float).reshape(-1, 2)
    return Grounding(name, len(records), mean_ci(ious), mean_ci(prior_ious),
                     float(np.nanmean(track[:, 0])) if np.isfinite(track[:, 0]).any() else float("nan"),
                     float(np.nanmean(track[:, 1])) if np.isfinite(track[:, 1]).any() else float("nan"),
                     {s: round(v[0], 3) for s, v in by_scene.items()})


def _records(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]


def _train_rows(out: Path, folder: str) -> list[dict]:
    import pyarrow.parquet as pq

    files = sorted((out / "data" / folder / "data").glob("train-*.parquet"))
    if not files:
        raise FileNotFoundError(f"{out}/data/{folder}/data: no train-*.parquet (run the experiment's data stage)")
    return [r for f in files for r in pq.read_table(f, columns=["scene", "gt_box"]).to_pylist()]


def grounding(out: Path, set_name: str = "test") -> list[Grounding]:
    """The checks for every arm on `set_name`'s evaluation sweeps in experiment folder `out`."""
    out = Path(out)
    priors = {folder: scene_prior(_train_rows(out, folder)) for folder in {"id", "half"}}
    return [check(_records(out / "eval" / set_name / name / "episodes.jsonl"), priors[PRIOR_ROWS.get(name, "half")], name)
            for name in ARM_NAMES]


def write(out: Path, set_name: str = "test") -> Path:
    """grounding.csv and grounding.md in `out`; returns the markdown's path."""
    found = grounding(out, set_name)
    f3 = lambda t: f"{t[0]:.3f} [{t[1]:.3f}, {t[2]:.3f}]"  # noqa: E731
    lines = [f"Does each arm read the image? ({set_name} set; `python -m sim2d3d.train.experiment.grounding`.) "
             "IoU against the scene prior (a constant answer per scene: the mean ground-truth box of the rows "
             "the arm trained on), and the within-scene correlation of predicted and true box centres.", "",
             "| arm | n | IoU [95% CI] | scene prior IoU [95% CI] | r(centre x) | r(centre y) | r(x) by scene |",
             "|---|---|---|---|---|---|---|"]
    for g in found:
        lines.append(f"| {arm(g.arm).label} | {g.episodes} | {f3(g.iou)} | {f3(g.prior_iou)} | {g.track_x:.2f} | "
                     f"{g.track_y:.2f} | {', '.join(f'{s} {v:.2f}' for s, v in g.track_x_by_scene.items())} |")
    (out / "grounding.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    with open(out / "grounding.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["set", "arm", "episodes", "iou", "iou_low", "iou_high", "prior_iou", "prior_low", "prior_high",
                    "track_x", "track_y"])
        for g in found:
            w.writerow([set_name, g.arm, g.episodes, *(round(v, 4) for v in g.iou), *(round(v, 4) for v in g.prior_iou),
                        round(g.track_x, 4), round(g.track_y, 4)])
    return out / "grounding.md"


USAGE = f"usage: python -m sim2d3d.train.experiment.grounding out=DIR [set={'|'.join(EVAL_SETS)}]"


def parse(argv: list[str]) -> tuple[Path, str]:
    """(experiment folder, set name) of a command line; ValueError naming the problem (nothing runs)."""
    bad = [a for a in argv if "=" not in a]
    args = dict(a.split("=", 1) for a in argv if "=" in a)
    unknown = [k for k in args if k not in ("out", "set")]
    if bad or unknown:
        raise ValueError(f"{(bad + unknown)[0]!r} is not a key=value of out, set; {USAGE}")
    if "out" not in args:
        raise ValueError(f"out= is required; {USAGE}")
    if args.get("set", "test") not in EVAL_SETS:
        raise ValueError(f"set must be one of {', '.join(EVAL_SETS)}, got {args['set']!r}")
    return Path(args["out"]), args.get("set", "test")


def main(argv: list[str] | None = None) -> int:
    try:
        out, set_name = parse(sys.argv[1:] if argv is None else list(argv))
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(write(out, set_name).read_text(encoding="utf-8"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
