"""The closed loop end to end on wipe_table: oracle, determinism, bad answers, unreachable traces."""

import json

import pytest

from sim2d3d.config import load_config, to_dict
from sim2d3d.pipeline import EpisodeHooks, run_episode
from sim2d3d.results import SCHEMA, EpisodeId, EpisodeResult, Failure
from sim2d3d.run import main

from answers import FixedAnswer, default_answer as _answer


def _strip(result):
    r = result.to_dict()
    r.pop("timings_s")
    return r


def test_oracle_succeeds_on_nine_of_ten_seeds():
    results = [run_episode(load_config([f"seed={s}"])).result for s in range(10)]
    wins = [r.success for r in results]
    assert sum(wins) >= 9, [(r.seed, r.failure, r.progress) for r in results]
    for r in results:
        # the oracle answer is the GT, written as integers in [0,1000) like a model would
        assert r.metrics["iou"] > 0.95 and r.metrics["dfd"] < 1.0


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
    assert r.failure == "invalid_output" and r.success is False
    assert r.parse.failure != "none"


def test_trace_into_the_sky_is_classified():
    # the top rows of the image look over the table: rays from there miss the table plane or land far away
    r = run_episode(load_config(["seed=0"]), policy=FixedAnswer(
        lambda req: _answer(list(map(float, req.ground_truth.box)), [[500, 5], [100, 5], [900, 5]]))).result
    assert r.failure in ("unreachable", "ik_failure") and not r.success


def test_trace_off_the_table_out_of_reach_is_classified():
    # points at the near corners of the image lie on the floor/table edge > 1 m from the robot base
    r = run_episode(load_config(["seed=0"]), policy=FixedAnswer(
        lambda req: _answer(list(map(float, req.ground_truth.box)), [[500, 500], [10, 990], [990, 990]]))).result
    assert r.failure in ("unreachable", "ik_failure") and not r.success, r.failure


def test_run_cli_writes_the_output_folder(tmp_path, capsys):
    out = tmp_path / "ep"
    assert main(["seed=1", f"out={out}", "video=true", "video_fps=6"]) == 0  # a few frames: each a full render
    text = capsys.readouterr().out
    assert "success" in text and str(out) in text
    for name in ("result.json", "prompt.png", "overlay.png", "episode.mp4"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0
    r = json.loads((out / "result.json").read_text())
    assert r["config"]["seed"] == 1 and r["versions"]["mujoco"]
    import cv2

    img = cv2.imread(str(out / "prompt.png"))
    assert img.shape == (480, 640, 3)
    video = cv2.VideoCapture(str(out / "episode.mp4"))
    frames = int(video.get(cv2.CAP_PROP_FRAME_COUNT))
    assert video.get(cv2.CAP_PROP_FPS) == 6 and abs(frames - 6 * r["execution"]["sim_time_s"]) <= 2, frames


def test_run_cli_rejects_bad_names(capsys):
    assert main(["scene=nope"]) == 2
    assert "wipe_table" in capsys.readouterr().err
    assert main(["sed=1"]) == 2


def test_oracle_pixel_noise_is_seeded_and_moves_the_answer():
    a = run_episode(load_config(["seed=2", "policy.noise_px=8"])).result
    b = run_episode(load_config(["seed=2", "policy.noise_px=8"])).result
    assert a.answers == b.answers
    assert 2.0 < a.metrics["dfd_px"] < 40.0  # 8 px of noise per coordinate moves the trace by pixels
    assert a.metrics["iou"] < 0.95


def test_real_mesh_robot_option_runs_the_same_episode(menagerie_dir):
    r = run_episode(load_config(["seed=0", "robot=menagerie", f"robot.path={menagerie_dir}"])).result
    assert r.failure == "none" and r.success, (r.failure, r.progress)


def test_hooks_see_every_control_step_and_change_nothing():
    cfg = load_config(["seed=3"])
    seen = []
    hooked = run_episode(cfg, hooks=EpisodeHooks([lambda m, d, t: seen.append((t, d.ctrl.copy()))])).result
    plain = run_episode(cfg).result
    assert _strip(hooked) == _strip(plain)
    assert len(seen) == int(round(hooked.execution.sim_time_s / float(cfg.execution.control_dt)))
    times = [t for t, _ in seen]
    assert times == sorted(times) and len(set(times)) == len(times)


def test_no_pictures_skips_the_final_frame_and_keeps_the_result():
    cfg = load_config(["seed=1"])
    quiet = run_episode(cfg, pictures=False)
    full = run_episode(cfg)
    assert quiet.final_rgb is None and full.final_rgb is not None
    assert _strip(quiet.result) == _strip(full.result)
    assert "render" in full.result.timings_s


def test_result_json_reads_back_as_the_same_record(tmp_path):
    out = tmp_path / "ep"
    assert main(["seed=2", f"out={out}", "quiet=true"]) == 0
    r = EpisodeResult.from_json((out / "result.json").read_text())
    assert r.schema == SCHEMA and r.episode_id == EpisodeId("wipe_table", 2) and r.failure is Failure.NONE
    assert r.to_dict() == json.loads((out / "result.json").read_text())


def test_unreachable_at_the_first_waypoint_still_writes_a_record(tmp_path):
    # regression: a NaN tracking error (no control step ran) used to make writing result.json raise
    from sim2d3d.report.result import write_episode

    cfg = load_config(["scene=open_drawer", "seed=0"])
    out = run_episode(cfg, policy=FixedAnswer(
        lambda req: _answer(list(map(float, req.ground_truth.box)), [[0, 0], [500, 500], [999, 999]])))
    assert out.result.failure in (Failure.UNREACHABLE, Failure.IK_FAILURE)
    write_episode(tmp_path, out)
    back = EpisodeResult.from_json((tmp_path / "result.json").read_text())
    assert back.failure is out.result.failure
