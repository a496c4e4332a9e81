"""``python -m sim2d3d.score``: ShareRobot-style input, the printed table, skipped lines."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.distance import directed_hausdorff

from sim2d3d import score

SIZE = (640, 480)


def _write(path, records):
    with open(path, "w", encoding="utf-8") as fh:
        for r in records:
            fh.write((r if isinstance(r, str) else json.dumps(r)) + "\n")
    return str(path)


def _records():
    gt_pts = [[64, 48], [320, 240], [576, 432]]  # pixels
    return [
        # ShareRobot affordance: {x, y, width, height} in pixels; answer in [0,1000)
        {"instruction": "grasp the mug", "width": 640, "height": 480,
         "affordance": {"x": 64, "y": 96, "width": 128, "height": 96},
         "answer": '<think>mug</think><answer>{"bbox_2d": [100, 200, 300, 400]}</answer>'},
        {"instruction": "grasp the mug", "image_size": [640, 480], "gt_box": [64, 96, 192, 192],
         "answer": '<answer>{"bbox_2d": [200, 200, 400, 400]}</answer>'},
        {"instruction": "grasp", "image_size": [640, 480], "gt_box": [64, 96, 192, 192], "answer": "no idea"},
        # ShareRobot trajectory: "points" in pixels
        {"instruction": "move", "image_size": [640, 480], "points": gt_pts,
         "answer": "<answer>[[100, 100], [500, 500], [900, 900]]</answer>"},
        {"instruction": "move", "image_size": [640, 480], "points": gt_pts,
         "answer": "<answer>[[100, 150], [500, 550], [900, 950]]</answer>"},
        {"instruction": "move", "image_size": [640, 480], "points": gt_pts, "answer": "[[1, 2]]"},
        "this line is not json",
        {"instruction": "no gt", "image_size": [640, 480], "answer": "[1, 2, 3, 4]"},
    ]


def test_score_file_numbers(tmp_path):
    agg, skipped = score.score_file(_write(tmp_path / "p.jsonl", _records()))
    assert [s[0] for s in skipped] == [7, 8]
    box, tr = agg["box"], agg["trace"]
    iou2 = 100 * 200 / (200 * 200 * 2 - 100 * 200)  # [200,200,400,400] vs [100,200,300,400]
    assert box["counted"]["iou"] == pytest.approx((1 + iou2 + 0) / 3)
    assert box["excluded"]["iou"] == pytest.approx((1 + iou2) / 2)
    assert box["failure_rate"] == pytest.approx(1 / 3)
    # trace 2 is trace 1 shifted by 50 units in y; HD by scipy on the canonical points
    gt = np.array([[100, 100], [500, 500], [900, 900]], float)
    p2 = gt + [0, 50]
    hd2 = max(directed_hausdorff(p2, gt)[0], directed_hausdorff(gt, p2)[0])
    assert tr["excluded"]["hd"] == pytest.approx(hd2 / 2)
    assert tr["counted"]["hd"] == pytest.approx((0 + hd2 + 1000 * math.sqrt(2)) / 3)
    assert tr["excluded"]["dfd_px"] == pytest.approx(50 * 0.48 / 2)  # 50 units in y = 24 px
    assert tr["failure_rate"] == pytest.approx(1 / 3)
    assert agg["failure_categories"] == {"no_numbers": 1, "too_few_points": 1}


def test_cli_prints_paper_table(tmp_path):
    path = _write(tmp_path / "p.jsonl", _records())
    out = subprocess.run([sys.executable, "-m", "sim2d3d.score", path, "--json", str(tmp_path / "t.json")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    for col in ("IoU", "IoU@0.5", "DFD", "HD", "RMSE", "Avg", "boxFail%", "trFail%", "counted [0,1000)", "excluded px"):
        assert col in out.stdout
    assert "failure rate: box 33.33% (1/3), trace 33.33% (1/3)" in out.stdout
    assert "skipped line 7" in out.stderr and "skipped line 8" in out.stderr
    saved = json.loads((tmp_path / "t.json").read_text())
    assert saved["table"]["box"]["n"] == 3


def test_cli_two_call_answers_and_options(tmp_path, capsys):
    rec = {"image_size": [640, 480], "gt_box": [0.1, 0.2, 0.3, 0.4], "points": [[0.1, 0.1], [0.5, 0.5], [0.9, 0.9]],
           "gt_convention": "norm1", "box_answer": "[0.100, 0.200, 0.300, 0.400]",
           "trace_answer": "[[0.1, 0.1], [0.5, 0.5]]"}
    path = _write(tmp_path / "p.jsonl", [rec])
    assert score.main([path, "--preset", "robobrain1"]) == 0  # RoboBrain 1.0 accepts 2 points
    agg, _ = score.score_file(path, preset="robobrain1")
    assert agg["box"]["counted"]["iou"] == pytest.approx(1.0) and agg["trace"]["failures"] == 0
    agg, _ = score.score_file(path, preset="robobrain1", min_points=3)
    assert agg["trace"]["failures"] == 1
    out = capsys.readouterr().out
    assert "preset robobrain1" in out


def test_cli_rmse_modes_differ(tmp_path):
    rec = {"image_size": [1000, 1000], "points": [[0, 0], [1000, 0]],
           "answer": "[[0, 0], [100, 0], [200, 0], [1000, 0]]"}
    path = _write(tmp_path / "p.jsonl", [rec])
    arc, _ = score.score_file(path)
    trunc, _ = score.score_file(path, rmse_mode="truncate")
    # the answer's point at exactly 1000 is clipped just inside the image (1000 - 1e-6, parsing's
    # rule for the [0, 1000) range), the ground truth's is not: the distances differ by < 1e-6
    assert arc["trace"]["counted"]["rmse"] == pytest.approx(0.0, abs=1e-5)
    assert trunc["trace"]["counted"]["rmse"] == pytest.approx(math.sqrt((0 + 900**2) / 2))


def test_cli_errors(tmp_path, capsys):
    assert score.main([str(tmp_path / "missing.jsonl")]) == 2
    empty = _write(tmp_path / "e.jsonl", ["{}"])
    assert score.main([empty]) == 2
    assert "no scorable record" in capsys.readouterr().err
    pix = _write(tmp_path / "x.jsonl", [{"gt_box": [1, 2, 3, 4], "answer": "[1, 2, 3, 4]", "gt_convention": "norm1000",
                                       "convention": "pixels"}])
    agg, skipped = score.score_file(pix)
    assert agg["n"] == 0 and "image size" in skipped[0][1]
