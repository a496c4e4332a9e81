"""``python -m sim2d3d.score`` arguments: ``key=value`` like the other tools (flags as aliases),
every value range-checked and the options checked together, each bad one a single error line
with rc 2 before any file is read."""

import json
import subprocess
import sys

import pytest

from sim2d3d import score

META = {"original_dataset": "bridge", "original_width": 640, "original_height": 480}


@pytest.fixture
def files(tmp_path):
    ann = [{"id": "t", "meta_data": META, "trajectory": [[64, 48], [320, 240], [576, 432]]},
           {"id": "a", "meta_data": META, "affordance": {"x": 64, "y": 96, "width": 120, "height": 90}}]
    pred = [{"id": "t", "answer": "[[64, 48], [320, 240], [576, 432]]"}, {"id": "a", "answer": "[64, 96, 184, 186]"}]
    (tmp_path / "ann.json").write_text(json.dumps(ann))
    (tmp_path / "pred.jsonl").write_text("\n".join(json.dumps(p) for p in pred) + "\n")
    return tmp_path, str(tmp_path / "pred.jsonl"), str(tmp_path / "ann.json")


def _one_error(capsys, argv) -> str:
    assert score.main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
    return lines[0]


def test_key_value_reads_as_the_flags(files, capsys):
    tmp, pred, ann = files
    run = subprocess.run([sys.executable, "-m", "sim2d3d.score", "protocol=flageval_sharerobot", f"pred={pred}",
                          f"ann={ann}", f"json={tmp / 'kv.json'}"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert score.main([pred, "--gt", ann, "--protocol=flageval_sharerobot", "--json", str(tmp / "flags.json")]) == 0
    assert score.main([f"file={pred}", f"gt={ann}", "protocol=flageval_sharerobot", f"json={tmp / 'keys.json'}"]) == 0
    kv, flags, keys = (json.loads((tmp / f).read_text()) for f in ("kv.json", "flags.json", "keys.json"))
    assert kv == flags == keys and kv["headline"]["n"] == 2 and kv["headline"]["iou"] == 1.0
    assert score.main([pred, f"gt={ann}", "rmse_n=7", "--min-points", "2", "max_points=4", "rmse-mode=truncate"]) == 0
    assert "preset default" in capsys.readouterr().out


@pytest.mark.parametrize("arg, nearest", [("protcol=flageval_sharerobot", "protocol"), ("rmse_nn=3", "rmse_n"),
                                          ("--gt-conventoin=pixels", "gt_convention"), ("jsn=out.json", "json"),
                                          ("--min_point=2", "min_points")])
def test_unknown_key_names_the_nearest(files, capsys, arg, nearest):
    _, pred, _ = files
    line = _one_error(capsys, [pred, arg])
    assert "unknown key" in line and f"did you mean {nearest}" in line


@pytest.mark.parametrize("arg", [
    "rmse_n=0", "rmse_n=-3", "rmse_n=1000000000", "rmse_n=" + "9" * 5000, "rmse_n=abc", "rmse_n=2.5", "rmse_n=1e3",
    "rmse_n=", "min_points=0", "max_points=99999999", "min_points=٣", "protocol=flageval", "preset=nope",
    "convention=norm", "gt_convention=auto", "rmse_mode=fast", "gt=", "--rmse-n",
])
def test_bad_values_are_one_error_line(files, capsys, arg):
    _, pred, _ = files
    line = _one_error(capsys, [pred, arg])
    assert arg.split("=")[0].lstrip("-").replace("-", "_") in line


def test_options_are_checked_together(files, capsys):
    tmp, pred, ann = files
    assert "min_points=5 is more than max_points=3" in _one_error(capsys, [pred, "min_points=5", "max_points=3"])
    assert "preset default" in _one_error(capsys, [pred, "min_points=11"])  # the preset's max_points is 10
    assert "max_points=1" in _one_error(capsys, [pred, "preset=robobrain1", "max_points=1"])
    assert "protocol=default only" in _one_error(capsys, [pred, "protocol=maniplvm_r1", "--preset", "robobrain2"])
    assert "rmse_n=" in _one_error(capsys, [pred, "protocol=flageval_sharerobot", "rmse_n=5"])
    assert "twice" in _one_error(capsys, [pred, "protocol=default", "--protocol", "maniplvm_r1"])
    assert "one predictions file" in _one_error(capsys, [pred, ann])
    assert "predictions file" in _one_error(capsys, [f"gt={ann}"])
    assert "unknown option" in _one_error(capsys, [pred, "-x"])


def test_output_paths_are_checked_before_scoring(files, capsys):
    tmp, pred, ann = files
    before = (tmp / "pred.jsonl").read_text()
    assert "is a folder" in _one_error(capsys, [pred, f"json={tmp}"])
    assert "does not exist" in _one_error(capsys, [pred, f"json={tmp / 'missing' / 'out.json'}"])
    assert "overwritten" in _one_error(capsys, [pred, f"gt={ann}", f"json={pred}"])
    assert "overwritten" in _one_error(capsys, [pred, f"gt={ann}", f"json={ann}"])
    assert (tmp / "pred.jsonl").read_text() == before
    assert "No such file" in _one_error(capsys, [str(tmp / "nope.jsonl")])
    assert "Is a directory" in _one_error(capsys, [pred, f"gt={tmp}"])


def test_a_path_with_an_equals_sign_is_the_predictions_file(files, capsys):
    tmp, pred, ann = files
    odd = tmp / "lr=0.1.jsonl"
    odd.write_text((tmp / "pred.jsonl").read_text())
    assert score.main([str(odd), f"gt={ann}"]) == 0


def test_help(capsys):
    assert score.main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(f"{k}=" in out for k in ("file", "gt", "protocol", "rmse_n", "min_points", "json"))
