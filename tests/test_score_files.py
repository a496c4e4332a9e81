"""ShareRobot annotation files as published (JSON array / JSONL), the ``--gt`` join on id, and the
default protocol's exact IoU@t at pixel ties."""

import json
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest

from sim2d3d import score
from sim2d3d.metrics import aggregate, iou, score_answer
from sim2d3d.metrics.box import iou_exact, rational
from sim2d3d.parsing import parse_answer
from sim2d3d.parsing.coords import pixels_to_canonical
from sim2d3d.score.files import image_size, join, read_rows

META = {"original_dataset": "bridge", "original_width": 640, "original_height": 480}


def sharerobot_annotations():
    """Rows in ShareRobot's published layout (pixels of a 640x480 image)."""
    return [
        {"id": "traj-0", "image_path": "bridge/0.jpg", "meta_data": META, "instruction": "move the pot",
         "trajectory": [[64, 48], [320, 240], [576, 432]]},
        {"id": 7, "image_path": "bridge/7.jpg", "meta_data": META, "instruction": "move the cloth",
         "points": [[100, 100], [200, 150], [300, 300]]},
        {"id": "aff-0", "image_path": "bridge/1.jpg", "meta_data": META, "instruction": "grasp the mug",
         "affordance": {"x": 64, "y": 96, "width": 120, "height": 90}},
        {"id": "never-answered", "image_path": "bridge/2.jpg", "meta_data": META, "instruction": "x",
         "affordance": {"x": 0, "y": 0, "width": 10, "height": 10}},
    ]


def predictions():
    return [
        {"id": "traj-0", "answer": "<answer>[[100, 100], [500, 500], [900, 900]]</answer>"},
        {"id": "7", "answer": "[[156.25, 208.33], [312.5, 312.5], [468.75, 625.0]]"},  # id as text
        {"id": "aff-0", "answer": '<think>mug</think><answer>{"bbox_2d": [100, 200, 287.5, 387.5]}</answer>'},
        {"id": "ghost", "answer": "[1, 2, 3, 4]"},
        {"answer": "no id at all"},
    ]


def _write_json(path, rows):
    path.write_text(json.dumps(rows, indent=1))
    return str(path)


def _write_jsonl(path, rows):
    path.write_text("\n".join(json.dumps(r) for r in rows) + "\n")
    return str(path)


def test_json_array_and_jsonl_read_the_same_rows(tmp_path):
    arr = read_rows(_write_json(tmp_path / "a.json", sharerobot_annotations()))
    lines = read_rows(_write_jsonl(tmp_path / "a.jsonl", sharerobot_annotations()))
    assert [r.record for r in arr.rows] == [r.record for r in lines.rows] == sharerobot_annotations()
    assert (arr.unit, lines.unit) == ("item", "line")
    assert image_size(arr.rows[0].record) == (640.0, 480.0)  # from meta_data
    bad = read_rows(_write_json(tmp_path / "b.json", [{"id": 1}, 5, "x"]))
    assert len(bad.rows) == 1 and [w for w, _ in bad.skipped] == [2, 3]


def test_join_reports_unpaired_ids(tmp_path):
    preds = read_rows(_write_jsonl(tmp_path / "p.jsonl", predictions())).rows
    anns = read_rows(_write_json(tmp_path / "a.json", sharerobot_annotations() + [{"id": "aff-0"}])).rows
    joined = join(preds, anns)
    assert [r.record["id"] for r in joined.rows] == ["traj-0", 7, "aff-0"]  # the annotation's fields win
    assert joined.rows[1].record["answer"].startswith("[[156.25")  # the prediction's answer
    assert joined.predictions.count == 2 and joined.predictions.first == ["ghost", "(#5: no id)"]
    assert joined.annotations.count == 1 and joined.annotations.first == ["never-answered"]
    assert joined.duplicate_annotations == (1, ["aff-0"])


def test_default_protocol_scores_sharerobot_files_with_gt(tmp_path):
    pred = _write_jsonl(tmp_path / "p.jsonl", predictions())
    ann = _write_json(tmp_path / "a.json", sharerobot_annotations())
    agg, skipped = score.score_file(pred, ann)
    assert [w for w, _ in skipped] == [4, 5] and "ghost" in skipped[0][1]
    assert agg["trace"]["n"] == 2 and agg["box"]["n"] == 1
    # the affordance: xywh pixels -> canonical [100, 200, 287.5, 387.5]: the answer is exact
    assert agg["box"]["counted"]["iou"] == pytest.approx(1.0)
    # trajectory 7 is its ground truth in [0,1000) (to 2 decimals): HD by numpy on pixel points
    gt = np.array([[100, 100], [200, 150], [300, 300]], float)
    ans = np.array([[156.25, 208.33], [312.5, 312.5], [468.75, 625.0]]) * [0.64, 0.48]
    d = np.linalg.norm(gt[:, None] - ans[None], axis=-1)
    hd7 = max(d.min(0).max(), d.min(1).max())
    # trajectory traj-0's answer is its ground truth (64, 48) px = (100, 100) units, ...: HD 0
    assert agg["trace"]["excluded"]["hd_px"] == pytest.approx((0 + hd7) / 2, abs=1e-6)


def test_cli_reports_unpaired_and_writes_headline(tmp_path):
    pred = _write_jsonl(tmp_path / "p.jsonl", predictions())
    ann = _write_json(tmp_path / "a.json", sharerobot_annotations())
    out = tmp_path / "o.json"
    run = subprocess.run([sys.executable, "-m", "sim2d3d.score", pred, "--gt", ann, "--json", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "unpaired: 2 predictions without a matching annotation (first: ghost, (#5: no id))" in run.stderr
    assert "unpaired: 1 annotations without a matching prediction (first: never-answered)" in run.stderr
    saved = json.loads(out.read_text())
    head = saved["headline"]
    assert head["protocol"] == "default" and head["n"] == 3 and head["n_failed"] == 0
    assert set(head) >= {"dfd", "hd", "rmse", "iou", "iou@0.5"}
    assert head["iou"] == pytest.approx(saved["table"]["box"]["counted"]["iou"])
    assert saved["join"]["unpaired_annotations"] == {"count": 1, "first": ["never-answered"]}
    conflict = subprocess.run([sys.executable, "-m", "sim2d3d.score", pred, "--protocol", "maniplvm_r1",
                               "--preset", "robobrain2"], capture_output=True, text=True, timeout=120)
    assert conflict.returncode == 2 and "preset=" in conflict.stderr


# IoU@t at exact pixel ties: ground truth [64, 96, 184, 186] px (xywh 64, 96, 120, 90) on 640x480
GT_PX = [64, 96, 184, 186]
TIES = {"above": [49, 86, 145, 176], "below": [48, 105, 144, 195]}  # float IoU 0.5000000000000001 / 0.4999999999999999


def _pixel_iou(a, b) -> Fraction:
    """Exact IoU of integer pixel boxes, by counting pixels on a grid (independent of metrics.box)."""
    grid = np.zeros((480, 640, 2), bool)
    grid[a[1]:a[3], a[0]:a[2], 0] = True
    grid[b[1]:b[3], b[0]:b[2], 1] = True
    return Fraction(int((grid[..., 0] & grid[..., 1]).sum()), int((grid[..., 0] | grid[..., 1]).sum()))


def _score(box_px):
    parsed = parse_answer(json.dumps(box_px), want="box", convention="pixels", image_size=(640, 480))
    gt = pixels_to_canonical(np.array(GT_PX, float), (640, 480))
    return parsed, gt, score_answer(parsed, gt, None, (640, 480))


@pytest.mark.parametrize("side", sorted(TIES))
def test_iou_at_threshold_is_exact_at_pixel_ties(side):
    box = TIES[side]
    assert _pixel_iou(box, GT_PX) == Fraction(1, 2)
    parsed, gt, s = _score(box)
    float_iou = iou(parsed.box, gt)
    assert float_iou != 0.5 and (float_iou > 0.5) == (side == "above")  # the rounding this fixes
    assert iou_exact(parsed.box, gt) == Fraction(1, 2)
    agg = aggregate([s])["box"]["counted"]
    assert agg["iou@0.5"] == 0.0  # a tie is not strictly better than 0.5, on either side
    assert agg["iou"] == pytest.approx(0.5)


def test_iou_at_threshold_counts_a_pixel_above_the_tie():
    box = [49, 86, 146, 176]  # one pixel column wider than the "above" tie
    assert _pixel_iou(box, GT_PX) > Fraction(1, 2)
    assert aggregate([_score(box)[2]])["box"]["counted"]["iou@0.5"] == 1.0


def test_rational_snaps_conversions_only():
    assert rational(1000 * 97 / 480) == Fraction(1000 * 97, 480)
    assert rational(0.1) == Fraction(1, 10)
    noisy = 123.45678901234567
    assert rational(noisy) == Fraction(noisy)  # an arbitrary float keeps its exact value
    assert rational(500.0000002) == Fraction(500.0000002)  # near a simple fraction, but not within ulps
