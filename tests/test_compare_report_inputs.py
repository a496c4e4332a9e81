"""compare and report on hostile folders: records of the wrong type, run names with markdown
characters, run paths relative to another directory, lone surrogates, NaN, symlinked pictures,
colliding sample folders, and bad out= / seed= arguments."""

import json
import os
import re

import cv2
import numpy as np
import pytest

from sim2d3d.compare.__main__ import main as compare_main
from sim2d3d.compare.write import run_compare
from sim2d3d.html_report import REPORT, write_report
from sim2d3d.html_report.__main__ import main as report_main
from sim2d3d.html_report.compare_runs import md_cells
from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.config import episode_key
from sim2d3d.sweep.sample_dir import key_dir, legacy_key_dir
from sim2d3d.sweep.store import EpisodeStore

BLOB = re.compile(r'<script type="application/json" id="episodes">(.*?)</script>', re.S)


def _rec(scene, seed, success, **kw):
    return EpisodeResult(scene, seed, success=success, metrics={"iou": 0.5}, key=episode_key(scene, seed, ()),
                         versions={"sim2d3d": "0"}, **kw)


def _run(path, records, lines=()):
    """A sweep folder written with the store, then raw `lines` appended (as a hand edit or another writer)."""
    store = EpisodeStore(path)
    store.check_manifest({"base_config": {"policy": {"name": "x"}}, "base_hash": "h", "swept_keys": []})
    for r in records:
        store.append(r)
    store.close()
    with open(path / "episodes.jsonl", "a", encoding="utf-8") as f:
        f.writelines(line + "\n" for line in lines)
    return path


def _bad_line(at, **fields):
    return json.dumps({**_rec("s", at, False).to_dict(), **fields})


def _blob(page_path):
    return json.loads(BLOB.search(page_path.read_text()).group(1))


def test_compare_skips_and_flags_records_of_the_wrong_type(tmp_path):
    a = _run(tmp_path / "a", [_rec("s", k, True) for k in range(6)])
    bad = [_bad_line(4, success="false"), _bad_line(5, seed="zero"), _bad_line(5, seed=1e400).replace("Infinity", "1e400"),
           _bad_line(5, scene=["s"])]
    b = _run(tmp_path / "b", [_rec("s", k, False) for k in range(4)], bad)
    w = run_compare([str(a), str(b)], str(tmp_path / "out"), n_boot=50, plots=False)
    rate = {r.run: r.rate for r in w.comparison.runs}  # one scene: one group
    assert rate["b"] == 0.0  # "false" is not a success: that line is left out, not counted
    texts = [f.text for f in w.flags if f.kind == "skipped"]
    assert any("episodes.jsonl:5: field 'success' must be a bool (true or false), got str" in t for t in texts)
    assert any("field 'seed' must be a non-negative integer" in t and "str" in t for t in texts)
    assert any("field 'seed'" in t and "float inf" in t for t in texts)
    assert any("field 'scene' must be a string, got list" in t for t in texts)
    assert "left out, not a record" in w.files["compare_md"].read_text()


def test_compare_cli_out_and_seed_errors_are_one_line(tmp_path, capsys):
    a = _run(tmp_path / "a", [_rec("s", k, True) for k in range(3)])
    b = _run(tmp_path / "b", [_rec("s", k, False) for k in range(3)])
    (tmp_path / "file").write_text("x")
    for args, want in [([f"out={tmp_path / 'file'}"], "is a file"), (["out="], "out= is empty"),
                       (["bootstrap_seed=-1"], "non-negative"), (["seed=1"], "bootstrap_seed="),
                       (["bootstrap_seed=x"], "integer"), ([f"out={tmp_path / 'file' / 'sub'}"], "out=")]:
        assert compare_main([str(a), str(b), *args]) == 2, args
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and want in err[0], (args, err)
    assert not (tmp_path / "file" / "compare.md").exists()
    assert compare_main([str(a), str(b), f"out={tmp_path / 'o'}", "bootstrap_seed=3", "plots=false"]) == 0
    assert "bootstrap seed 3" in (tmp_path / "o" / "compare.md").read_text()


def test_run_names_with_markdown_characters_and_relative_paths_reach_the_report(tmp_path, monkeypatch):
    (tmp_path / "runs").mkdir()
    _run(tmp_path / "runs" / "a", [_rec("s", k, k % 2 == 0) for k in range(4)])
    _run(tmp_path / "runs" / "b", [_rec("s", k, k % 3 == 0) for k in range(4)])
    names = ["x|y", "z*`w\\"]
    monkeypatch.chdir(tmp_path / "runs")  # paths relative to this directory
    run_compare(["a", "b"], out="../cmp", n_boot=20, plots=False, names=names)
    md = (tmp_path / "cmp" / "compare.md").read_text()
    rows = [md_cells(ln) for ln in md.split("## Runs", 1)[1].split("\n## ", 1)[0].splitlines() if ln.startswith("| ")]
    assert [r[0] for r in rows[1:]] == names and all(len(r) == len(rows[0]) for r in rows)  # one cell per name
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the report runs from another directory
    for drop_json in (False, True):  # compare_runs.json, then compare.md alone (relative to its folder)
        if drop_json:
            (tmp_path / "cmp" / "compare_runs.json").unlink()
        problems = []
        data = _blob(write_report(tmp_path / "cmp", log=problems.append))
        assert data["runs"] == names and len(data["episodes"]) == 8 and not problems
    os.rename(tmp_path / "runs" / "b", tmp_path / "runs" / "gone")
    problems = []
    data = _blob(write_report(tmp_path / "cmp", log=problems.append))
    assert data["runs"] == ["x|y"] and any("run z*`w\\" in p and "is gone" in p for p in problems)


def test_an_older_compare_md_with_cwd_relative_backticked_paths_is_read(tmp_path, monkeypatch):
    _run(tmp_path / "a", [_rec("s", 0, True)])
    (tmp_path / "cmp").mkdir()
    (tmp_path / "cmp" / "compare.md").write_text("# Comparison\n\n## Runs\n\n| run | folder | episodes |\n|---|---|---|\n"
                                                 "| a | `a` | 1 |\n\n## Flags\n")
    monkeypatch.chdir(tmp_path)
    assert _blob(write_report(tmp_path / "cmp"))["runs"] == ["a"]


def test_lone_surrogates_in_answers_and_names_are_written(tmp_path):
    cut = "<answer>\ud83d"  # what a cut "\ud83d" escape reads back as
    a = _run(tmp_path / "a\udcff", [_rec("s\ud83d", k, True, answers=(cut,), instruction="\udc00") for k in range(3)])
    b = _run(tmp_path / "b", [_rec("s\ud83d", k, False, answers=(cut,)) for k in range(3)])
    page = write_report(a)
    page.read_text(encoding="utf-8")  # valid UTF-8
    assert _blob(page)["episodes"][0]["answers"] == [cut]  # the data keeps the text exactly
    assert not [p for p in page.parent.rglob("*") if "tmp" in p.name]  # no temporary file left
    w = run_compare([str(a), str(b)], str(tmp_path / "cmp"), n_boot=20, plots=True)
    assert "s\ufffd" in w.files["compare_md"].read_text(encoding="utf-8")
    assert json.loads(w.files["compare_runs"].read_text())["runs"][0]["name"] == "a\udcff"  # kept exactly
    cmp_page = write_report(tmp_path / "cmp")
    assert _blob(cmp_page)["runs"] == ["a\udcff", "b"]


def test_nan_in_subgoals_is_a_skipped_line_and_the_report_is_written(tmp_path, capsys):
    good = _rec("s", 0, True, subgoals={"reached": True})
    line = json.dumps({**_rec("s", 1, True).to_dict(), "subgoals": {"reached": float("nan")}})
    folder = _run(tmp_path / "sw", [good], [line])
    assert report_main([str(folder)]) == 0
    out = capsys.readouterr().out
    assert "episodes.jsonl:2: field 'subgoals.reached' must be a bool (true or false), got float nan" in out
    data = _blob(folder / "report" / REPORT)
    assert [e["seed"] for e in data["episodes"]] == [0]
    assert "Left out of this report" in (folder / "report" / REPORT).read_text()


def _png(path, value=120):
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), np.full((8, 8, 3), value, np.uint8))


def test_a_picture_linked_to_outside_the_run_folder_is_not_copied(tmp_path):
    secret = tmp_path / "outside" / "secret.png"
    _png(secret, 7)
    recs = [_rec("s", k, True) for k in range(2)]
    folder = _run(tmp_path / "sw", recs)
    d0, d1 = (folder / "episodes" / key_dir(r.key) for r in recs)
    _png(d0 / "overlay.png")
    d0.mkdir(exist_ok=True)
    (d0 / "prompt.png").symlink_to(d0 / "overlay.png")  # a link within the run folder: fine
    d1.mkdir(parents=True)
    (d1 / "prompt.png").symlink_to(secret)  # a link out of it: never copied
    problems = []
    data = _blob(write_report(folder, log=problems.append))
    media = {e["seed"]: e["media"] for e in data["episodes"]}
    assert set(media[0]) == {"prompt", "overlay"} and media[1] == {}
    assert any("prompt.png: a link to outside" in p for p in problems)
    assert not any(p.read_bytes() == secret.read_bytes() for p in (folder / "report").rglob("*.png"))


def test_sample_folders_are_unique_deterministic_and_bounded():
    k1, k2 = "s/seed=0/policy.preset=a b", "s/seed=0/policy.preset=a_b"
    assert legacy_key_dir(k1) == legacy_key_dir(k2) and key_dir(k1) != key_dir(k2)
    assert key_dir(k1) == key_dir(k1) and key_dir(k1).startswith("s__seed=0__policy.preset=a_b-")
    assert len(key_dir("s/" + "x" * 5000).encode()) < 255 and key_dir("s/\ud83d") != key_dir("s/\ud83e")


def test_the_report_finds_old_sample_folders_only_where_one_episode_has_that_name(tmp_path):
    recs = [EpisodeResult("s", 0, key=k, sweep={"policy.preset": v}) for k, v in
            (("s/seed=0/policy.preset=a b", "a b"), ("s/seed=0/policy.preset=a_b", "a_b"), ("s/seed=0/policy.preset=c", "c"))]
    folder = _run(tmp_path / "sw", recs)
    _png(folder / "episodes" / legacy_key_dir(recs[0].key) / "prompt.png")  # ambiguous: either of two
    _png(folder / "episodes" / legacy_key_dir(recs[2].key) / "prompt.png")  # only c's
    media = {e["key"]: e["media"] for e in _blob(write_report(folder))["episodes"]}
    assert media[recs[2].key] and not media[recs[0].key] and not media[recs[1].key]


def test_report_out_errors_are_one_line(tmp_path, capsys):
    folder = _run(tmp_path / "sw", [_rec("s", 0, True)])
    (tmp_path / "file").write_text("x")
    for out, want in ((tmp_path / "file", "is a file"), ("", "out= is empty")):
        assert report_main([str(folder), f"out={out}"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and want in err[0]
    assert (tmp_path / "file").read_text() == "x"


def test_a_failed_write_leaves_neither_a_file_nor_a_temporary_one(tmp_path, monkeypatch):
    from sim2d3d.report import files

    def refuse(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, "replace", refuse)
    with pytest.raises(OSError):
        files.write_text(tmp_path / "a.md", "x\ud83d")
    with pytest.raises(OSError):
        files.copy_file(__file__, tmp_path / "b")
    assert list(tmp_path.iterdir()) == []
