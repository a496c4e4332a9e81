"""The results table in the seed paper's shape (ID / OOD x arm x IoU, DFD, HD, RMSE, success with
its Wilson 95 % interval), as markdown and csv, from the evaluation sweeps' summaries."""

from __future__ import annotations

import csv
from pathlib import Path

from sim2d3d.train.experiment.arms import arm
from sim2d3d.train.experiment.evaluate import CEILING, EVAL_SETS, FLOOR, POLICIES

COLUMNS = ("set", "policy", "label", "episodes", "successes", "success_rate", "success_ci_low", "success_ci_high",
           "iou", "dfd", "hd", "rmse", "answer_failure_rate")
SET_LABELS = {"test": "ID", "ood": "OOD"}


def label(name: str) -> str:
    return {FLOOR: "0 untrained (floor)", CEILING: "oracle (ceiling)"}.get(name) or arm(name).label


def rows(evaluation: dict) -> list[dict]:
    """One row per eval set x policy, in the table's order."""
    out = []
    for set_name in EVAL_SETS:
        for name in POLICIES:
            r = evaluation[set_name][name]
            out.append({"set": SET_LABELS[set_name], "policy": name, "label": label(name),
                        **{k: r[k] for k in COLUMNS[3:]}})
    return out


def write_table(out: Path, evaluation: dict, note: str) -> dict:
    """results.csv and results.md in `out`; returns their paths."""
    table = rows(evaluation)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(table)
    lines = [note, "", "| set | arm | n | success [95% CI] | IoU | DFD | HD | RMSE | answer failures |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        lines.append(f"| {r['set']} | {r['label']} | {int(r['episodes'])} | {r['success_rate']:.3f} "
                     f"[{r['success_ci_low']:.3f}, {r['success_ci_high']:.3f}] | {_f(r['iou'])} | {_f(r['dfd'])} | "
                     f"{_f(r['hd'])} | {_f(r['rmse'])} | {_f(r['answer_failure_rate'])} |")
    (out / "results.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return {"csv": str(out / "results.csv"), "md": str(out / "results.md")}


def _f(v) -> str:
    return f"{v:.3f}" if isinstance(v, float) else str(v)
