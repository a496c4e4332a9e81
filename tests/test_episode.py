"""The closed loop end to end on wipe_table: oracle, determinism, bad answers, unreachable traces."""

import json

import pytest

from sim2d3d.config import load_config, to_dict
from sim2d3d.pipeline import run_episode
from sim2d3d.run import main

from answers import FixedAnswer, default_answer as _answer


def _strip(result):
    r = dict(result)
    r.pop("timings_s")
    return r


def test_oracle_succeeds_on_nine_of_ten_seeds():
    results = [run_episode(load_config([f"seed={s}"])).result for s in range(10)]
    wins = [r["success"] for r in results]
    assert sum(wins) >= 9, [(r["seed"], r["failure"], r["progress"]) for r in results]
    for r in results:
        # the oracle answer is the GT, written as integers in [0,1000) like a model would
        assert r["metrics"]["iou"] > 0.95 and r["metrics"]["dfd"] < 1.0


def test_same_seed_twice_gives_the_same_result(tmp_path):
    cfg = load_config(["seed=4", f"out={tmp_path}"])
    a = run_episode(cfg, config_dict=to_dict(cfg)).result
    b = run_episode(cfg, config_dict=to_dict(cfg)).result
    assert json.dumps(_strip(a), sort_keys=True) == json.dumps(_strip(b), sort_keys=True)


@pytest.mark.parametrize("text", ["", "garbage", "<answer>[nan, 1, 2, 3]</answer>", "<answer>{}</answer>",
                                  "<answer>" + ", ".join(f"[{i % 900}, {i % 700}]" for i in range(10000)) + "</answer>",
                                  None, "<answer>{\"box\": [1e400, 2, 3, 4], \"trace\": [[1, 2]]}</answer>"])
def test_bad_answers_are_invalid_output_not_exceptions(text):
    r = run_episode(load_config(["seed=0"]), policy=FixedAnswer(text)).result
    assert r["failure"] == "invalid_output" and r["success"] is False
    assert r["parse"]["failure"] != "none"


def test_trace_into_the_sky_is_classified():
    # the top rows of the image look over the table: rays from there miss the table plane or land far away
    r = run_episode(load_config(["seed=0"]), policy=FixedAnswer(
        lambda req: _answer(list(map(float, req.ground_truth.box)), [[500, 5], [100, 5], [900, 5]]))).result
    assert r["failure"] in ("unreachable", "ik_failure") and not r["success"]


def test_trace_off_the_table_out_of_reach_is_classified():
    # points at the near corners of the image lie on the floor/table edge > 1 m from the robot base
    r = run_episode(load_config(["seed=0"]), policy=FixedAnswer(
        lambda req: _answer(list(map(float, req.ground_truth.box)), [[500, 500], [10, 990], [990, 990]]))).result
    assert r["failure"] in ("unreachable", "ik_failure") and not r["success"], r["failure"]


def test_run_cli_writes_the_output_folder(tmp_path, capsys):
    out = tmp_path / "ep"
    assert main(["seed=1", f"out={out}", "video=true"]) == 0
    text = capsys.readouterr().out
    assert "success" in text and str(out) in text
    for name in ("result.json", "prompt.png", "overlay.png", "episode.mp4"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0
    r = json.loads((out / "result.json").read_text())
    assert r["config"]["seed"] == 1 and r["versions"]["mujoco"]
    import cv2

    img = cv2.imread(str(out / "prompt.png"))
    assert img.shape == (480, 640, 3)


def test_run_cli_rejects_bad_names(capsys):
    assert main(["scene=nope"]) == 2
    assert "wipe_table" in capsys.readouterr().err
    assert main(["sed=1"]) == 2


def test_oracle_pixel_noise_is_seeded_and_moves_the_answer():
    a = run_episode(load_config(["seed=2", "policy.noise_px=8"])).result
    b = run_episode(load_config(["seed=2", "policy.noise_px=8"])).result
    assert a["answers"] == b["answers"]
    assert 2.0 < a["metrics"]["dfd_px"] < 40.0  # 8 px of noise per coordinate moves the trace by pixels
    assert a["metrics"]["iou"] < 0.95


def test_real_mesh_robot_option_runs_the_same_episode(menagerie_dir):
    r = run_episode(load_config(["seed=0", "robot=menagerie", f"robot.path={menagerie_dir}"])).result
    assert r["failure"] == "none" and r["success"], (r["failure"], r["progress"])
