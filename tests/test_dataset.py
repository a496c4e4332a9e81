"""`python -m sim2d3d.dataset`: the hf folder through `datasets.load_dataset`, byte-identical files for any
worker count, resume after an interruption, ShareRobot files through `sim2d3d.score`, split seeds,
bad keys."""

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.dataset import RESERVED_SEEDS, SPLITS, absolute_seed, make_plan, split_seeds
from sim2d3d.dataset.__main__ import main
from sim2d3d.dataset.config import SPLIT_CAPACITY

datasets = pytest.importorskip("datasets")

SCENES = ["wipe_table", "put_in_bowl"]
W, H = 160, 120
COMMAND = [f"scenes=[{','.join(SCENES)}]", "seeds=0:3", "preset=maniplvm_r1", "render.width=160", "render.height=120",
           "shard_size=2", "progress=false"]
N_EPISODES = len(SCENES) * 3


def _run(out, *extra):
    rc = main(COMMAND + [f"out={out}", *extra])
    assert rc == 0
    return Path(out)


def _files(root: Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def hf_dir(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("ds") / "hf", "workers=1")


@pytest.fixture(scope="module")
def hf_rows(hf_dir, tmp_path_factory):
    ds = datasets.load_dataset(str(hf_dir), cache_dir=str(tmp_path_factory.mktemp("hf_cache")))
    assert list(ds) == ["train"]
    return ds["train"]


def _prepared(scene, seed, overrides):
    from sim2d3d.pipeline import prepare

    prep = prepare(load_config([f"scene={scene}", f"seed={seed}", "policy.preset=maniplvm_r1", *overrides]))
    prep.renderer.close()
    return prep


def test_hf_folder_loads_with_datasets(hf_rows):
    assert len(hf_rows) == N_EPISODES * 2  # maniplvm_r1 asks twice: a box row and a trace row per episode
    for col in ("image", "prompt", "completion", "answer", "instruction", "scene", "seed", "index", "preset", "box",
                "trace", "preset_box", "preset_trace", "gt_box", "gt_trace", "convention", "image_size", "task",
                "overrides"):
        assert col in hf_rows.column_names
    assert [r["seed"] for r in hf_rows] == [absolute_seed("train", i) for _ in SCENES for i in range(3) for _ in "bt"]
    row = hf_rows[2]  # wipe_table, index 1, the box prompt
    assert (row["scene"], row["index"], row["asks"], row["convention"]) == ("wipe_table", 1, "box", "pixels")
    assert row["overrides"] == [f"render.width={W}", f"render.height={H}"]
    prep = _prepared("wipe_table", row["seed"], row["overrides"])  # what the row says replays its episode
    image = np.asarray(row["image"].convert("RGB"))
    assert image.shape == (H, W, 3) and np.array_equal(image, prep.prompts[0].image)  # lossless, the prompt's own
    user = row["prompt"][0]
    assert user["role"] == "user" and [p["type"] for p in user["content"]] == ["image", "text"]
    assert user["content"][1]["text"] == prep.prompts[0].messages[0].text  # the preset's words
    assert row["completion"] == [{"role": "assistant", "content": [{"type": "text", "text": row["answer"]}]}]
    np.testing.assert_allclose(row["box"], prep.ground_truth.box)
    np.testing.assert_allclose(row["trace"], prep.ground_truth.trace)
    np.testing.assert_allclose(row["preset_box"], np.asarray(prep.ground_truth.box) * [W, H, W, H] / 1000.0)
    payload = json.loads(row["answer"].split("<answer>")[1].split("</answer>")[0])
    assert payload == {"bbox_2d": [int(round(v)) for v in row["preset_box"]]}  # the oracle's answer, in pixels
    assert row["gt_trace"] is None and hf_rows[3]["gt_box"] is None and hf_rows[3]["asks"] == "trace"


def test_answers_earn_the_full_open_loop_rewards(hf_rows):
    """The rows drop into sim2d3d.rewards.trl as TRL passes columns (`answer` is a perfect completion)."""
    from sim2d3d.rewards import trl

    cols = {k: list(hf_rows[k]) for k in ("gt_box", "gt_trace", "image_size", "convention", "gt_convention", "task")}
    answers = list(hf_rows["answer"])
    assert trl.format_reward(answers, **cols) == [1.0] * len(answers)
    aff = trl.affordance_reward(answers, **cols)
    assert [a for a in aff if a is not None] == [1.0] * N_EPISODES
    dfd = [d for d in trl.dfd_reward(answers, **cols) if d is not None]
    assert len(dfd) == N_EPISODES and min(dfd) > 0.97  # integer pixels: within a pixel of the ground truth


def test_same_files_whatever_the_worker_count(hf_dir, tmp_path):
    two = _run(tmp_path / "two", "workers=2")
    assert _files(two) == _files(hf_dir)
    again = subprocess.run([sys.executable, "-m", "sim2d3d.dataset", *COMMAND, f"out={two}"], capture_output=True,
                           text=True, timeout=120)
    assert again.returncode == 0 and f"0 rendered now, {N_EPISODES} already done" in again.stdout


def test_resume_after_interruption(hf_dir, tmp_path):
    out = tmp_path / "cut"
    cmd = [sys.executable, "-m", "sim2d3d.dataset", *COMMAND, f"out={out}", "workers=1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,  # Ctrl-C as a terminal
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # sends it, background too
    t_end = time.monotonic() + 120
    while not list((out / ".staging" / "train").glob("*.json")) and time.monotonic() < t_end:
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    staged = len(list((out / ".staging" / "train").glob("*.json")))
    assert 1 <= staged < N_EPISODES and "rerun the same command to resume" in err
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert f"{N_EPISODES - staged} rendered now, {staged} already done" in again.stdout
    assert _files(out) == _files(hf_dir)  # as if never interrupted; the staging is gone


def _score(tmp_path, answers: list, gt: Path) -> dict:
    """`python -m sim2d3d.score answers --gt gt --preset maniplvm_r1`'s headline."""
    pred = tmp_path / "answers.jsonl"
    pred.write_text("".join(json.dumps(a) + "\n" for a in answers))
    res = subprocess.run([sys.executable, "-m", "sim2d3d.score", str(pred), "--gt", str(gt), "--preset", "maniplvm_r1",
                          "--json", str(tmp_path / "score.json")], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    return json.loads((tmp_path / "score.json").read_text())["headline"]


def test_sharerobot_round_trips_through_score(hf_rows, tmp_path):
    import cv2

    out = _run(tmp_path / "sr", "format=sharerobot", "workers=2")
    aff, traj = (json.loads((out / f"train_{k}.json").read_text()) for k in ("affordance", "trajectory"))
    for rows, kind in ((aff, "affordance"), (traj, "trajectory")):
        assert len(rows) == N_EPISODES
        assert all(set(r) >= {"id", "image_path", "meta_data", "instruction", kind} for r in rows)
    assert (aff[0]["meta_data"]["original_width"], aff[0]["meta_data"]["original_height"]) == (W, H)
    image = cv2.imread(str(out / aff[0]["image_path"]))[..., ::-1]
    assert np.array_equal(image, np.asarray(hf_rows[0]["image"].convert("RGB")))  # the same render as format=hf
    oracle = {(r["scene"], r["seed"], r["asks"]): r["answer"] for r in hf_rows}
    head = _score(tmp_path, [{"id": r["id"], "answer": oracle[r["scene"], r["seed"], "box"]} for r in aff],
                  out / "train_affordance.json")
    assert (head["n"], head["n_failed"], head["iou"]) == (N_EPISODES, 0, 1.0)
    head = _score(tmp_path, [{"id": r["id"], "answer": oracle[r["scene"], r["seed"], "trace"]} for r in traj],
                  out / "train_trajectory.json")
    assert (head["n"], head["n_failed"], head["dfd"], head["hd"]) == (N_EPISODES, 0, 0.0, 0.0)
    own = [{"id": r["id"], "answer": json.dumps(r["trajectory"])} for r in traj]  # the file's own points
    assert _score(tmp_path, own, out / "train_trajectory.json")["dfd"] == 0.0


def _test_suite_seeds() -> set:
    """Every scene seed written as a literal in tests/ (seed=N, seeds=a:b, seeds=N, .build(N), range(N) of seeds)."""
    seeds = set()
    for path in Path(__file__).parent.glob("*.py"):
        if path.name == Path(__file__).name:
            continue
        text = path.read_text(encoding="utf-8")
        for a, b in re.findall(r"seeds?[=:]\s*\[?(\d+)(?::(\d+))?", text):
            seeds.update(range(int(a), int(b)) if b else [int(a)])
        seeds.update(int(n) for n in re.findall(r"\.build\((\d+)", text))
        for n in re.findall(r"(?:seed\w* in range|SEEDS = range)\((\d+)\)", text):
            seeds.update(range(int(n)))
    return seeds


def test_split_seeds_never_meet_each_other_or_the_test_suite():
    ranges = {s: split_seeds(s) for s in SPLITS}
    for i, a in enumerate(SPLITS):
        assert len(ranges[a]) == SPLIT_CAPACITY
        assert ranges[a].start >= RESERVED_SEEDS.stop  # none in the development seeds
        for b in SPLITS[i + 1:]:
            assert ranges[a].stop <= ranges[b].start or ranges[b].stop <= ranges[a].start
    used = _test_suite_seeds()
    assert {0, 19, 29} <= used and max(used) < RESERVED_SEEDS.stop, max(used)
    for split in SPLITS:
        plan = make_plan(["scenes=wipe_table", "seeds=[0,999999]", f"split={split}"])
        assert [e.seed for e in plan.episodes] == [ranges[split][0], ranges[split][-1]]


@pytest.mark.parametrize("args, message", [
    (["split=training"], "split: expected train | val | test"),
    (["format=csv"], "format: expected hf | sharerobot"),
    (["preset=nope"], "preset: expected one of default, maniplvm_r1"),
    (["seeds=1000000"], "seeds: split-relative indices must be < 1000000"),
    (["seeds=5:2"], "seeds: the range '5:2' is empty"),
    (["workers=-1"], "workers: expected an integer >= 0"),
    (["seed=3"], "seed= is not a dataset key; use seeds="),
    (["policy.noise_px=3"], "use preset="),
    (["colour=red"], "colour: not a key of python -m sim2d3d.dataset (python -m sim2d3d.dataset --help"),
    (["execution.assist=refined"], "execution.assist: not a key of python -m sim2d3d.dataset"),
    (["render.widht=160"], "did you mean render.width="),
    (["splt=val"], "did you mean split="),
    (["render.width=[160,320]"], "one value per key"),
    (["scenes=[nowhere]"], "unknown scene(s) nowhere; registered: all, "),
    (["out"], "'out' is not key=value"),
])
def test_bad_keys_are_one_line_errors(args, message, capsys, tmp_path):
    given = {a.split("=", 1)[0] for a in args}
    base = [a for a in ("scenes=wipe_table", "seeds=0") if a.split("=", 1)[0] not in given]  # each key once
    assert main(base + [f"out={tmp_path}"] + args) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "dataset.json").exists()


def test_another_command_into_the_same_folder_is_refused(hf_dir, capsys):
    assert main(COMMAND[:2] + ["preset=default", "render.width=160", "render.height=120", f"out={hf_dir}"]) == 2
    err = capsys.readouterr().err
    assert "already holds split=train made by another command (it differs in: preset, shard_size)" in err
    assert main(COMMAND + ["format=sharerobot", "split=val", f"out={hf_dir}"]) == 2
    assert "holds format=hf splits (train)" in capsys.readouterr().err


def test_rows_are_what_trl_puts_the_image_into(hf_rows):
    """TRL's trainers put `image` into the prompt's placeholder; Qwen2.5-VL's chat template then shows one image."""
    from sim2d3d.policies.hf import hide_triton_if_unsafe

    hide_triton_if_unsafe()  # this process has rendered: torch must not load triton (see there)
    data_utils = pytest.importorskip("trl.data_utils")
    import jinja2
    from tiny_qwen import CHAT_TEMPLATE

    row = hf_rows[1]
    assert data_utils.is_conversational(row)
    messages = data_utils.prepare_multimodal_messages(row["prompt"] + row["completion"], images=[row["image"]])
    assert messages[0]["content"][0]["image"] is row["image"]
    text = jinja2.Template(CHAT_TEMPLATE).render(messages=messages, add_generation_prompt=False)
    assert text.count("<|image_pad|>") == 1 and text.count("<|im_start|>assistant\n" + row["answer"]) == 1
    assert row["prompt"][0]["content"][1]["text"] in text


def test_an_episode_that_cannot_be_prepared_is_skipped_and_named(tmp_path):
    """The observe stage's failure record (a sweep `EpisodeDone`) is a skipped episode: no rows, its reason kept."""
    from sim2d3d.dataset import staging as stg
    from sim2d3d.dataset.build import _spec, _Stager, _summary, make_writer
    from sim2d3d.results import Failure
    from sim2d3d.sweep.jobs import EpisodeDone
    from sim2d3d.sweep.stages import failure_result

    plan = make_plan(["scenes=wipe_table", "seeds=0", "format=sharerobot", f"out={tmp_path}"])
    staging = stg.Staging(tmp_path, "train")
    writer = make_writer(plan, staging)
    ep = plan.episodes[0]
    why = f"RuntimeError: wipe_table seed {ep.seed}: the affordance object is not visible"
    failed = failure_result(_spec(plan, ep), Failure.ERROR, why + "\nTraceback (most recent call last): ...")
    _Stager(plan, staging, writer, None)(ep, EpisodeDone(failed))
    files = writer.finish()
    assert json.loads((tmp_path / "train_affordance.json").read_text()) == []
    assert _summary(plan, staging, files)["skipped"] == [{"scene": "wipe_table", "seed": ep.seed, "reason": why}]
