"""Reading records back: every field type-checked (results.schema), bad lines named, counted and
skipped (results.read), the sweep store's error naming file:line:field, and the replay file's fields."""

import json

import pytest

from sim2d3d.policies import make_policy
from sim2d3d.config import load_config
from sim2d3d.results import EpisodeResult
from sim2d3d.results.fields import FieldError
from sim2d3d.results.read import lines, problem_lines, read_jsonl
from sim2d3d.sweep.store import EpisodeStore, iter_records

GOOD = EpisodeResult("s", 1, success=True, key="s/seed=1", subgoals={"reached": True}).to_dict()


def _with(**fields) -> dict:
    return {**GOOD, **fields}


BAD = [  # (the change, the field the error must name)
    ({"success": "false"}, "success"),
    ({"success": 1}, "success"),
    ({"seed": "zero"}, "seed"),
    ({"seed": float("inf")}, "seed"),
    ({"seed": 0.9}, "seed"),
    ({"seed": -1}, "seed"),
    ({"seed": 10 ** 30}, "seed"),
    ({"scene": ["a"]}, "scene"),
    ({"subgoals": {"reached": float("nan")}}, "subgoals.reached"),
    ({"subgoals": [{"name": "x"}]}, "subgoals"),
    ({"metrics": {"iou": "0.5"}}, "metrics.iou"),
    ({"metrics": {"iou": True}}, "metrics.iou"),
    ({"progress": None}, "progress"),
    ({"failure": "bogus"}, "failure"),
    ({"answers": [1]}, "answers[0]"),
    ({"flags": "abc"}, "flags"),
    ({"image_size": [640]}, "image_size"),
    ({"execution": {"status": "done", "n_ik_solves": 2.5}}, "execution.n_ik_solves"),
    ({"prediction": {"box": [0, 0, "a", 1]}}, "prediction.box[2]"),
    ({"rounds": [{"index": 1, "success": "yes"}]}, "rounds[0].success"),
    ({"rounds": [{"index": 0.5}]}, "rounds[0].index"),
    ({"success_round": True}, "success_round"),
    ({"key": 5}, "key"),
    ({"outcome": {"deep": [1, {"x": float("nan")}]}}, "outcome.deep[1].x"),
    ({"future": float("nan")}, "future"),
    ({"schema": "3"}, "schema"),
    ({"progress": 10 ** 400}, "progress"),  # JSON reads 1 and 400 zeros as an int no float holds
    ({"metrics": {"iou": -10 ** 400}}, "metrics.iou"),
    ({"tracking_error_max_m": 10 ** 400}, "tracking_error_max_m"),
    ({"config": {"seed": 10 ** 400}}, "config.seed"),
]


@pytest.mark.parametrize("change,field", BAD, ids=[f for _, f in BAD])
def test_a_wrong_type_is_an_error_naming_the_field(change, field):
    with pytest.raises(FieldError) as e:
        EpisodeResult.from_dict(_with(**change))
    assert e.value.field == field and f"field '{field}' must be" in str(e.value)


def test_missing_fields_and_deep_nesting_are_errors_not_tracebacks():
    with pytest.raises(FieldError, match="'seed' is missing"):
        EpisodeResult.from_dict({"scene": "s"})
    deep = []
    for _ in range(5000):
        deep = [deep]
    with pytest.raises(FieldError, match="nested more than"):
        EpisodeResult.from_dict(_with(config={"x": deep}))
    with pytest.raises(FieldError, match="must be a record"):
        EpisodeResult.from_dict([1, 2])


def test_what_to_dict_writes_reads_back_and_integral_floats_are_ints():
    r = EpisodeResult.from_dict(_with(seed=3.0, image_size=[640.0, 480], execution={"status": "done", "n_ik_solves": 4.0}))
    assert r.seed == 3 and type(r.seed) is int and r.image_size == (640, 480) and r.execution.n_ik_solves == 4
    assert EpisodeResult.from_dict(GOOD).to_dict() == GOOD
    nan = EpisodeResult.from_dict(_with(metrics={"dfd": float("nan")}, tracking_error_max_m=float("inf")))
    assert nan.to_dict()["metrics"] == {"dfd": None} and "non_finite:metrics.dfd" in nan.to_dict()["flags"]
    old = {"scene": "s", "seed": 0, "metrics": None, "subgoals": None, "progress": 0.5}  # an older writer's nulls
    assert EpisodeResult.from_dict(old).subgoals == {} and EpisodeResult.from_dict(old).measure == 0.5


def _jsonl(path, rows) -> None:
    path.write_bytes(b"".join((r if isinstance(r, bytes) else json.dumps(r).encode()) + b"\n" for r in rows))


def test_read_jsonl_skips_and_names_each_bad_line(tmp_path):
    p = tmp_path / "episodes.jsonl"
    _jsonl(p, [GOOD, _with(success="false"), b"not json", _with(success="no"), [1], _with(seed="zero"),
               _with(success="false")])
    with open(p, "ab") as f:
        f.write(b'{"scene": "s", "se')  # a cut last line
    got = read_jsonl(p)
    assert [r.seed for r in got.records] == [1]
    assert [(s.line, s.reason.split(",")[0]) for s in got.skipped] == [
        (2, "field 'success' must be a bool (true or false)"), (3, "not JSON (Expecting value: line 1 column 1 (char 0))"),
        (4, "field 'success' must be a bool (true or false)"), (5, "not a JSON object but list"),
        (6, "field 'seed' must be a non-negative integer (below 2**63)"),
        (7, "field 'success' must be a bool (true or false)"), (8, "a cut last line (the writer was stopped mid-line)")]
    shown = problem_lines(got.skipped)
    assert shown[0] == f"{p}:2: field 'success' must be a bool (true or false), got str (and 2 more line(s) like it)"
    assert len(shown) == 5 and shown[-1] == f"{p}:8: a cut last line (the writer was stopped mid-line)"
    assert problem_lines(got.skipped, limit=3)[-1] == "... and 2 more skipped line(s) with 2 other problem(s)"


def test_an_overlong_line_is_skipped_unread(tmp_path):
    p = tmp_path / "x.jsonl"
    p.write_bytes(b'{"a": "' + b"x" * 5000 + b'"}\n' + json.dumps(GOOD).encode() + b"\n")
    assert [d if isinstance(d, str) else "record" for _, d in lines(p, limit=1000)] == \
        ["a line longer than 1000 bytes", "record"]


def test_the_store_refuses_a_bad_record_naming_file_line_and_field(tmp_path):
    store = EpisodeStore(tmp_path)
    store.append(EpisodeResult.from_dict(GOOD))
    store.close()
    with open(tmp_path / "episodes.jsonl", "a") as f:
        f.write(json.dumps(_with(key="s/seed=2", seed=2, success="false")) + "\n")
    with pytest.raises(ValueError, match=r"episodes.jsonl:2: not an episode record: field 'success' must be a bool"):
        list(iter_records(tmp_path / "episodes.jsonl"))
    with pytest.raises(ValueError, match="episodes.jsonl:2"):
        EpisodeStore(tmp_path)  # a resume stops on it rather than re-running or miscounting it


REPLAY_BAD = [('"seed": 1e400', "seed"), ('"round": 1e400', "round"), ('"preset": ["a"]', "preset"),
              ('"seed": 0.9', "seed"), ('"scene": 3', "scene"), ('"asks": null', "asks")]


@pytest.mark.parametrize("field_json,field", REPLAY_BAD, ids=[f for f, _ in REPLAY_BAD])
def test_a_replay_line_of_the_wrong_type_is_an_error_naming_line_and_field(tmp_path, field_json, field):
    p = tmp_path / "answers.jsonl"
    line = {"scene": "wipe_table", "seed": 0, "asks": "both", "answer": "x"}
    body = json.dumps(line)[:-1] + ", " + field_json + "}"
    p.write_text(json.dumps(line) + "\n" + body + "\n")
    with pytest.raises(ValueError) as e:
        make_policy(load_config(["policy=replay", f"policy.replay_path={p}"]).policy)
    assert "answers.jsonl:2:" in str(e.value) and f"field '{field}' must be" in str(e.value)


def test_a_replay_line_keeps_its_integral_seed_and_other_fields(tmp_path):
    p = tmp_path / "answers.jsonl"
    p.write_text(json.dumps({"scene": "wipe_table", "seed": 2.0, "round": 1, "asks": "both", "answer": "a",
                             "messages": [{"role": "user"}]}) + "\n")
    pol = make_policy(load_config(["policy=replay", f"policy.replay_path={p}"]).policy)
    assert list(pol.entries) == [("wipe_table", 2, 1, "both")]
