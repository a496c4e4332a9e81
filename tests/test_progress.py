"""`progress` derives from the ordered subgoals (1 on success, else k / (n + 1)); `measure` is the
task's own physical measure, what `progress` held before (records of schema < 3 read back so)."""

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.pipeline.rounds import EpisodeSession
from sim2d3d.results import EpisodeResult
from sim2d3d.tasks.registry import make_task, task_class
from scene_sample import SCENES
from sim2d3d.tasks.subgoals import subgoal_progress


def _expected(subgoals: dict, success: bool) -> float:
    """Recomputed from a record's booleans: they are a prefix of True, success is the stage after them."""
    flags = list(subgoals.values())
    k = sum(flags)
    assert flags == [True] * k + [False] * (len(flags) - k), subgoals
    return 1.0 if success else round(k / (len(flags) + 1), 6)


def test_subgoal_progress_is_one_only_on_success_and_grows_with_each_stage():
    for n in (0, 1, 4, 6, 12):
        values = [subgoal_progress(k, n, False) for k in range(n + 1)]
        assert values == [k / (n + 1) for k in range(n + 1)]
        assert all(a < b for a, b in zip(values, values[1:])) and values[-1] < 1.0
        assert all(subgoal_progress(k, n, True) == 1.0 for k in range(n + 1))
    for bad in (-1, 5):
        with pytest.raises(ValueError, match="n_reached"):
            subgoal_progress(bad, 4, False)


def _play(scene: str, overrides: list[str]):
    """An episode played round by round: its record, each round's record, the task's evaluation at the end."""
    cfg = load_config([f"scene={scene}", *overrides])
    with EpisodeSession(cfg) as s:
        rounds = []
        while not s.done:
            rounds.append(s.step())
        final = make_task(scene).evaluate(s.episode)  # the scene's own measure on the final state
        assert rounds[-1].progress == pytest.approx(s.progress, abs=1e-6)
        out = s.finish(pictures=False)
    return out.result, rounds, final


@pytest.mark.parametrize("scene", SCENES)
@pytest.mark.parametrize("overrides", [["seed=0"], ["seed=1", "policy.error=offset", "policy.error_px=20"]],
                         ids=["oracle", "offset20"])
def test_progress_is_the_subgoal_formula_and_measure_the_scenes_own(scene, overrides):
    rounds_k = task_class(scene).min_rounds
    r, rounds, final = _play(scene, [*overrides, f"rounds={rounds_k}"])
    assert len(r.subgoals) == len(task_class(scene).subgoals)
    for rec in (r, *rounds):
        assert rec.progress == _expected(rec.subgoals, rec.success)
        assert (rec.progress == 1.0) == rec.success
        assert 0.0 <= rec.measure <= 1.0
    assert [x.progress for x in rounds] == sorted(x.progress for x in rounds)  # subgoals stay reached
    assert r.measure == rounds[-1].measure == round(final.measure, 6) and r.outcome == final.details
    assert EpisodeResult.from_json(r.to_json()).measure == r.measure


@pytest.mark.parametrize("scene", ["wipe_table", "open_drawer", "open_door", "push_to_target"])
def test_measure_is_the_physical_quantity_the_details_report(scene):
    """Independent of the scenes' evaluate: the same quantity from the record's own details."""
    r, _, _ = _play(scene, ["seed=2", "policy.error=offset", "policy.error_px=25"])
    d, c = r.outcome, task_class(scene).config_class()
    want = {
        "wipe_table": lambda: d["wiped_fraction"],
        "open_drawer": lambda: np.clip(d["opened_fraction"] / c.success_fraction, 0, 1),
        "open_door": lambda: np.clip(d["hinge_angle_deg"] / d["threshold_deg"], 0, 1),
        "push_to_target": lambda: np.clip(1 - (d["distance_to_target_m"] - c.success_radius_m)
                                          / (d["initial_distance_m"] - c.success_radius_m), 0, 1),
    }[scene]()
    assert r.measure == pytest.approx(float(want), abs=2e-3)  # the details are rounded (4 digits, 0.01 deg)


def test_a_record_older_than_schema_3_reads_its_progress_as_the_measure():
    old = {"scene": "wipe_table", "seed": 3, "success": False, "progress": 0.62, "schema": 2,
           "subgoals": {"reached": True, "grasped": False}, "rounds": [{"index": 1, "progress": 0.62}]}
    r = EpisodeResult.from_dict(old)
    assert r.measure == 0.62 and r.rounds[0].measure == 0.62 and r.progress == 0.62  # progress as read
    new = EpisodeResult.from_dict({**old, "schema": 3, "progress": 1 / 3})
    assert new.measure is None and new.rounds[0].measure is None and new.progress == 1 / 3  # as read


def test_sweep_summary_shows_mean_progress_and_mean_measure_side_by_side(tmp_path):
    from sim2d3d.sweep.summary import summary_rows, write_summaries

    recs = [EpisodeResult("a", i, success=s, progress=p, measure=m, subgoals={"reached": True, "placed": s})
            for i, (s, p, m) in enumerate([(True, 1.0, 1.0), (False, 1 / 3, 0.7), (False, 1 / 3, 0.1)])]
    recs.append(EpisodeResult("a", 9, failure="error"))  # a crashed worker's record: no measure, counts as 0
    row = summary_rows(recs)[-1]
    assert row["progress_mean"] == pytest.approx((1 + 2 / 3) / 4) and row["measure_mean"] == pytest.approx(1.8 / 4)
    paths = write_summaries(tmp_path, recs, plots=False)
    header = paths["summary_csv"].read_text().splitlines()[0].split(",")
    assert header.index("measure_mean") == header.index("progress_mean") + 1
    md = paths["summary_md"].read_text()
    assert "| progress | measure |" in md and "| 0.417 | 0.45 |" in md
