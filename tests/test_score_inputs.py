"""Hostile input files and rows for ``python -m sim2d3d.score``: unreadable files are one error line
naming the file (rc 2), unreadable JSONL lines are counted skips, repeated ids are reported and
scored once, malformed fields are classified rows, never a traceback."""

import json
import random
import warnings

import pytest

from sim2d3d import score
from sim2d3d.score.default import score_rows
from sim2d3d.score.files import FileError, Row, image_size, load, read_rows
from sim2d3d.score.protocols import PROTOCOLS, get_protocol

META = {"original_dataset": "bridge", "original_width": 640, "original_height": 480}
TRAJ = {"meta_data": META, "trajectory": [[64, 48], [320, 240], [576, 432]]}


def _error(capsys, argv) -> str:
    assert score.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    return err.strip()


def _jsonl(path, rows):
    path.write_text("\n".join(r if isinstance(r, str) else json.dumps(r) for r in rows) + "\n")
    return str(path)


@pytest.mark.parametrize("side", ["predictions", "annotations"])
def test_non_utf8_files_are_one_error_naming_file_and_line(tmp_path, capsys, side):
    good = _jsonl(tmp_path / "good.jsonl", [dict(TRAJ, id=1, answer="[[0.1, 0.1]]")])
    bad = tmp_path / "bad.jsonl"
    bad.write_bytes(b'{"id": 1}\n{"id": 2, "answer": "caf\xe9"}\n')
    argv = [str(bad)] if side == "predictions" else [good, f"gt={bad}"]
    line = _error(capsys, argv)
    assert str(bad) in line and "not UTF-8" in line and "line 2" in line and "0xe9" in line


def test_a_utf8_bom_and_unicode_line_separators_read(tmp_path):
    path = tmp_path / "p.jsonl"
    rows = [dict(TRAJ, id=1, instruction="move\u2028it\x0cnow", answer="[[0.1, 0.1]]"), dict(TRAJ, id=2, answer="x")]
    path.write_bytes(b"\xef\xbb\xbf" + "\n".join(json.dumps(r, ensure_ascii=False) for r in rows).encode())
    read = read_rows(str(path))
    assert [r.record for r in read.rows] == rows and read.skipped == []


def test_deep_json_array_is_one_error(tmp_path, capsys):
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    line = _error(capsys, [str(path)])
    assert str(path) in line and "nested too deeply" in line
    with pytest.raises(FileError):
        read_rows(str(path))


def test_deep_and_bad_jsonl_lines_are_counted_skips(tmp_path, capsys):
    rows = [dict(TRAJ, id=1, answer="[[64, 48], [320, 240], [576, 432]]"), "[" * 100_000 + "]" * 100_000,
            '{"id": 3, "answer": ' + "[" * 50_000, "7", '"text"', "{bad json", dict(TRAJ, id=2, answer="[[0, 0]]")]
    path = _jsonl(tmp_path / "p.jsonl", rows)
    read = read_rows(path)
    assert [w for w, _ in read.skipped] == [2, 3, 4, 5, 6] and len(read.rows) == 2
    assert "nested too deeply" in read.skipped[0][1] and "not a JSON object" in read.skipped[2][1]
    assert score.main([path, "protocol=flageval_sharerobot"]) == 0
    err = capsys.readouterr().err
    assert all(f"skipped line {n}:" in err for n in (2, 3, 4, 5, 6))


@pytest.mark.parametrize("text, expect", [
    ('[{"id": 1},\n {"id": 2,,}]', "line 2 column"),
    ("[1, 2", "not a valid JSON array"),
    ("[" + "1" * 5000 + "]", "not a valid JSON array"),
    ('{\n  "rows": [{"id": 1}]\n}\n', "one JSON object over several lines"),
])
def test_files_that_are_neither_an_array_nor_jsonl(tmp_path, capsys, text, expect):
    path = tmp_path / "f.json"
    path.write_text(text)
    line = _error(capsys, [str(path)])
    assert str(path) in line and expect in line


def test_duplicate_prediction_ids_are_reported_and_scored_once(tmp_path, capsys):
    ann = [dict(TRAJ, id="a"), dict(TRAJ, id="b"), dict(TRAJ, id="b", trajectory=[[0, 0], [1, 1]])]
    perfect, wrong = "[[64, 48], [320, 240], [576, 432]]", "[[600, 400]]"
    preds = [{"id": "a", "answer": perfect}, {"id": "b", "answer": perfect}, {"id": "a", "answer": wrong},
             {"id": "b", "answer": wrong}, {"id": "a", "answer": wrong}]
    pred_path, ann_path = _jsonl(tmp_path / "p.jsonl", preds), str(tmp_path / "a.json")
    (tmp_path / "a.json").write_text(json.dumps(ann))
    loaded = load(pred_path, ann_path)
    assert [r.where for r in loaded.rows] == [1, 2]  # the first row of each id, in file order
    assert loaded.duplicates == (3, ["a", "b", "a"])
    assert [w for w, _ in loaded.skipped] == [3, 4, 5] and "line 1, is the one scored" in loaded.skipped[0][1]
    assert loaded.join.duplicate_annotations == (1, ["b"])
    out = tmp_path / "o.json"
    assert score.main([pred_path, f"gt={ann_path}", "protocol=flageval_sharerobot", f"json={out}"]) == 0
    err = capsys.readouterr().err
    assert "duplicate prediction ids: 3 rows" in err and "duplicate annotation ids: 1 rows" in err
    saved = json.loads(out.read_text())
    assert saved["headline"]["n"] == 2 and saved["headline"]["dfd"] == pytest.approx(0.0)
    assert saved["duplicate_prediction_ids"] == {"count": 3, "first": ["a", "b", "a"]}
    assert saved["join"]["duplicate_annotation_ids"] == {"count": 1, "first": ["b"]}
    alone = load(_jsonl(tmp_path / "q.jsonl", [dict(TRAJ, **p) for p in preds]))  # no gt file: the same rule
    assert [r.where for r in alone.rows] == [1, 2] and alone.duplicates.count == 3


@pytest.mark.parametrize("record", [{"image_size": 5}, {"image_size": ["a", 2]}, {"image_size": [640, 0]},
                                    {"width": float("nan"), "height": 3}, {"meta_data": {"original_width": "640",
                                                                                         "original_height": 480}}])
def test_malformed_image_sizes_are_value_errors(record):
    with pytest.raises(ValueError, match="image"):
        image_size(record)


WEIRD = [None, 0, -1, 1e308, float("nan"), True, "", "abc", "[[1,2],[3,4]]", "[1,2,3,4]", [], [1], [1, 2], [1, 2, 3, 4],
         [[1, 2]], [[1, 2], [3, 4], [5, 6]], [["a", "b"]], [[None, None]], [[1, 2, 3]], [[[1]]], {"x": 1},
         {"x": 1, "y": 2, "width": 3, "height": 4}, {"x": "a", "y": 2, "width": 3, "height": 4}, 10**30,
         [10**30] * 4, [[10**400, 1]], {"original_width": 640, "original_height": 0}, {"original_width": 640,
         "original_height": 480}, [640, 480], ["a", 1], "<answer>[[1,2],[3,4],[5,6]]</answer>", "[[9**9**9, 1]]",
         '<answer>{"bbox_2d": [1,2,3,4]}</answer>', "[[1e999, 2], [3, 4]]", "[" * 300 + "]" * 300, "-" * 3000 + "1",
         "[[1j, 2]]", "norm1000", "pixels", "auto", "<answer>" * 50]
FIELDS = ["answer", "trajectory", "points", "affordance", "gt_box", "meta_data", "image_size", "width", "height",
          "box_answer", "trace_answer", "convention", "gt_convention", "id"]


def test_malformed_rows_are_classified_never_raised():
    rng = random.Random(0)
    records = [{k: rng.choice(WEIRD) for k in rng.sample(FIELDS, rng.randint(1, 8))} for _ in range(1500)]
    rows = [Row(i, r) for i, r in enumerate(records, 1)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # inf - inf in the distances of huge numbers
        for name in PROTOCOLS:
            out = get_protocol(name).evaluate(rows)
            assert len(out.rows) >= 1
        agg, skipped = score_rows(rows)
    assert agg["n"] + len(skipped) == len(rows)
