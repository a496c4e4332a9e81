"""The result record: round trips, strict JSON whatever it holds, the failure enum and episode ids."""

import json
import math

import numpy as np
import pytest

from sim2d3d.results import FAILURES, EpisodeId, EpisodeResult, ExecutionInfo, Failure, Geometry2D, round_finite


def _full() -> EpisodeResult:
    return EpisodeResult(
        "open_drawer", 7, failure="unreachable", failure_detail="waypoint 0", success=False, progress=0.25, measure=0.4,
        instruction="open the drawer", attributes={"color": "red"}, metrics={"iou": 0.5, "dfd": 12.5},
        tracking_error_mean_m=0.01, parse={"failure": "none", "failures": [], "convention": "norm1000"},
        lift_flags=["support_unknown"], answers=["<answer>...</answer>"],
        ground_truth=Geometry2D([1, 2, 3, 4], [[1, 2], [3, 4]]), prediction={"box": None, "trace": None},
        execution=ExecutionInfo("unreachable", 0.5, 10, 100), image_size=(640, 480), key="open_drawer/seed=7",
        sweep={"policy.noise_px": 5.0}, config_hash="abc",
    )


def test_round_trip_is_lossless():
    r = _full()
    back = EpisodeResult.from_json(r.to_json())
    assert back == r
    assert back.to_dict() == r.to_dict()
    assert isinstance(back.execution, ExecutionInfo) and back.failure is Failure.UNREACHABLE


def test_non_finite_anywhere_becomes_null_with_a_flag():
    r = EpisodeResult("wipe_table", 0, metrics={"dfd": float("nan"), "hd": np.float32("inf")},
                      tracking_error_max_m=-math.inf, outcome={"deep": [1.0, {"x": float("nan")}]})
    d = r.to_dict()
    text = json.dumps(d, allow_nan=False)  # strict JSON: raises if any NaN survived
    assert d["metrics"] == {"dfd": None, "hd": None} and d["tracking_error_max_m"] is None
    assert d["outcome"]["deep"][1]["x"] is None
    assert set(d["flags"]) == {"non_finite:metrics.dfd", "non_finite:metrics.hd", "non_finite:tracking_error_max_m",
                               "non_finite:outcome.deep[1].x"}
    assert EpisodeResult.from_json(text).flags == tuple(d["flags"])


def test_huge_values_stay_finite():
    r = EpisodeResult("wipe_table", 0, ground_truth=Geometry2D([1e308, -1e308, 0, 1], None))
    assert r.to_dict()["ground_truth"]["box"][:2] == [1e308, -1e308]
    assert round_finite(1e308, 4) == 1e308 and round_finite(1.23456, 2) == 1.23
    assert math.isnan(round_finite(float("nan"), 2))


def test_numpy_values_become_plain_json():
    r = EpisodeResult("wipe_table", np.int64(2), metrics={"iou": np.float64(0.25)}, success=np.bool_(True),
                      outcome={"arr": np.arange(3)})
    d = json.loads(r.to_json())
    assert d["seed"] == 2 and d["metrics"]["iou"] == 0.25 and d["success"] is True and d["outcome"]["arr"] == [0, 1, 2]


def test_unknown_and_missing_fields_of_other_schemas():
    old = {"scene": "wipe_table", "seed": 1, "failure": "none", "success": True, "future_field": {"a": 1}}
    r = EpisodeResult.from_dict(old)
    assert r.schema == 0 and r.extra == {"future_field": {"a": 1}} and r.success
    assert r.to_dict()["future_field"] == {"a": 1}


def test_failure_enum():
    assert FAILURES[0] == "none" and "model_error" in FAILURES and "error" in FAILURES
    assert Failure("timeout") is Failure.TIMEOUT and Failure.TIMEOUT == "timeout" and str(Failure.TIMEOUT) == "timeout"
    with pytest.raises(ValueError, match="not one of"):
        EpisodeResult("wipe_table", 0, failure="crashed")


@pytest.mark.parametrize("text,expected", [("wipe_table/3", ("wipe_table", 3)), ("a/b/12", ("a/b", 12))])
def test_episode_id_parse(text, expected):
    eid = EpisodeId.parse(text)
    assert tuple(eid) == expected and str(eid) == text and EpisodeId.parse(eid) is eid


@pytest.mark.parametrize("bad", ["wipe_table", "wipe_table/", "/3", "wipe_table/-1", "wipe_table/x"])
def test_episode_id_rejects(bad):
    with pytest.raises(ValueError, match="scene/seed"):
        EpisodeId.parse(bad)


def test_partial_nested_records_of_older_files_load():
    r = EpisodeResult.from_dict({"scene": "wipe_table", "seed": 0, "parse": {"failure": "empty"},
                                 "execution": {"status": "ok"}})
    assert r.parse.failure == "empty" and r.parse.failures == () and r.execution.n_ik_solves == 0
