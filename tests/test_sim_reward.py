"""SimReward: hand-made completions run in their scenes (ground truth top, a do-nothing answer low,
garbage lowest), the cache (no physics on a hit), a killed worker and a hung episode, the episode log,
TRL's call shapes, and the Ray backend against the local pool."""

import logging
import os
import signal
import threading
import time

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.pipeline import prepare
from sim2d3d.prompts import get_preset
from sim2d3d.rewards import SimReward, SimRewardConfig
from sim2d3d.rewards.trl import make_reward
from sim2d3d.sweep.store import iter_records

SCENES = ("press_button", "push_to_target")
GARBAGE = "I would move the arm towards the object and then press it."


def _answers(scene: str, seed: int, preset: str) -> tuple[tuple, tuple]:
    """The ground truth as the preset's answer text (what the oracle writes), and a do-nothing answer:
    a small box in the image's top-left corner and a trace that stays on one point."""
    cfg = load_config([f"scene={scene}", f"seed={seed}", "policy=oracle", f"policy.preset={preset}"])
    prep = prepare(cfg)
    prep.renderer.close()
    gt, p = prep.ground_truth, get_preset(preset)
    truth = p.render(np.asarray(gt.box, float), np.asarray(gt.trace, float), gt.image_size, think="ground truth")
    idle = p.render(np.array([0.0, 0.0, 40.0, 40.0]), np.array([[20.0, 20.0]] * 3), gt.image_size, think="wait")
    return truth, idle


@pytest.fixture(scope="module")
def batch():
    """Per scene (seed 0, default preset): ground truth, do-nothing, garbage (as TRL columns)."""
    comps, kinds, scenes = [], [], []
    for scene in SCENES:
        truth, idle = _answers(scene, 0, "default")
        for kind, text in (("truth", truth[0]), ("idle", idle[0]), ("garbage", GARBAGE)):
            comps.append(text)
            kinds.append(kind)
            scenes.append(scene)
    return {"completions": comps, "kinds": kinds, "scene": scenes, "seed": [0] * len(comps), "preset": "default"}


def _cols(batch, completions=None) -> dict:
    return {"completions": completions or batch["completions"], "scene": batch["scene"], "seed": batch["seed"],
            "preset": batch["preset"]}


@pytest.fixture(scope="module")
def local(batch, tmp_path_factory):
    log_dir = tmp_path_factory.mktemp("sim_reward_log")
    with SimReward(workers=2, log_dir=str(log_dir), reuse_scenes=False) as reward:
        first = reward(prompts=[None] * len(batch["completions"]), **_cols(batch))
        yield reward, first, log_dir


def test_truth_top_idle_low_garbage_lowest(local, batch):
    reward, rewards, _ = local
    by = {}
    for kind, scene, r in zip(batch["kinds"], batch["scene"], rewards):
        by[(scene, kind)] = r
    for scene in SCENES:
        assert by[(scene, "truth")] == pytest.approx(1.0)  # success and full progress
        assert by[(scene, "garbage")] == reward.config.invalid_reward
        assert by[(scene, "garbage")] < by[(scene, "idle")] < by[(scene, "truth")]
    # garbage never reached a worker: 2 scenes x (truth, idle) episodes ran
    assert reward.stats.invalid == 2 and reward.stats.episodes_run == 4 and reward.stats.errors == 0


def test_cache_hits_run_no_physics(local, batch):
    reward, first, _ = local
    ran, hits = reward.stats.episodes_run, reward.stats.cache_hits
    again = reward(**_cols(batch))  # TRL's call without prompts
    assert again == first
    assert reward.stats.episodes_run == ran  # no episode handed to a worker
    assert reward.stats.cache_hits == hits + 4
    # a changed sim setting is another key: it runs
    extra = reward(completions=batch["completions"][:1], scene=SCENES[0], seed=0, preset="default",
                   overrides=[["execution.reach_tol_m=0.004"]])
    assert reward.stats.episodes_run == ran + 1 and len(extra) == 1


def test_chat_messages_and_name(local, batch):
    reward, first, _ = local
    chats = [[{"role": "assistant", "content": t}] for t in batch["completions"]]
    assert reward(**_cols(batch, chats)) == first
    assert reward.__name__ == "sim_reward"
    fmt = make_reward("format_reward")  # composes as a separate TRL reward function
    fmt_r = fmt(batch["completions"], task="both")
    assert [f for f, k in zip(fmt_r, batch["kinds"]) if k == "garbage"] == [0.0, 0.0]


def test_a_cut_escape_in_a_completion_runs_like_the_clean_one(local, batch):
    """A lone surrogate (what a cut "\\ud83d" escape decodes to) in the reasoning: the episode runs in its
    worker and scores as the clean answer; the batch, its cache key and its log line are fine."""
    reward, first, log_dir = local
    i = batch["kinds"].index("truth")
    cut = batch["completions"][i].replace("ground truth", "ground truth \ud83d")
    assert cut != batch["completions"][i]
    got = reward(completions=[cut, GARBAGE + "\udc80"], scene=batch["scene"][i], seed=0, preset="default")
    assert got == [first[i], reward.config.invalid_reward]
    last = [r for r in iter_records(log_dir / "episodes.jsonl") if r.run["reward_call"] == reward.stats.calls]
    assert sorted(r.run["reward"] for r in last) == sorted(got)


def test_episode_log_readable_by_sweep_tools(local, batch):
    from sim2d3d.compare.load import load_run

    reward, first, log_dir = local
    records = list(iter_records(log_dir / "episodes.jsonl"))
    call1 = [r for r in records if r.run["reward_call"] == 1]
    assert [r.run["reward"] for r in sorted(call1, key=lambda r: r.run["reward_row"])] == first
    assert len({r.key for r in records}) == len(records)  # one line each
    assert all(r.answers[0] == batch["completions"][r.run["reward_row"]] for r in call1)
    run = load_run(log_dir)
    assert len(run.records) == len(records)
    cached = [r for r in records if r.run["reward_call"] == 2]
    assert sum(r.run["cached"] for r in cached) == 4


def _stable(log_dir, call: int) -> dict:
    """A call's records by row, without what differs from run to run (timings, run facts, key)."""
    recs = [r for r in iter_records(log_dir / "episodes.jsonl") if r.run["reward_call"] == call]
    return {r.run["reward_row"]: {k: v for k, v in r.to_dict().items() if k not in ("timings_s", "run", "key")}
            for r in recs}


def test_same_records_one_worker_reused_scenes_and_a_killed_worker(local, batch, caplog, tmp_path):
    """One worker that renders each scene once (reuse_scenes) gives the records two workers that render
    every episode gave; a worker killed mid-call costs that call the error reward, not the next one."""
    _, first, local_log = local
    valid = [i for i, k in enumerate(batch["kinds"]) if k != "garbage"]
    with SimReward(workers=1, cache=False, error_reward=-0.25, log_dir=str(tmp_path)) as reward:
        pool = reward._runner.backend
        stop = threading.Event()
        killed = []

        def kill_when_busy():
            while not stop.is_set():
                for w in pool.workers:
                    if w.job is not None and w.proc.pid:
                        os.kill(w.proc.pid, signal.SIGKILL)
                        killed.append(w.proc.pid)
                        return
                time.sleep(0.005)

        t = threading.Thread(target=kill_when_busy, daemon=True)
        t.start()
        i = valid[0]
        with caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
            got = reward(completions=[batch["completions"][i]], scene=batch["scene"][i], seed=0, preset="default")
        stop.set()
        t.join(5)
        assert killed and got == [-0.25] and reward.stats.errors == 1
        assert any("died" in rec.getMessage() for rec in caplog.records)
        assert pool.respawns == 1
        # the next call works, on the replacement worker, and gives what two workers gave
        again = reward(completions=[batch["completions"][j] for j in valid], scene=[batch["scene"][j] for j in valid],
                       seed=0, preset="default")
        assert again == [first[j] for j in valid]
    want = _stable(local_log, 1)
    assert _stable(tmp_path, 2) == {n: want[j] for n, j in enumerate(valid)}


def test_hung_episode_gets_error_reward(batch, caplog):
    i = batch["kinds"].index("truth")
    with SimReward(workers=1, timeout_s=0.05, error_reward=None) as reward:
        with caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
            got = reward(completions=[batch["completions"][i], GARBAGE], scene=batch["scene"][i], seed=0,
                         preset="default")
        assert got == [None, reward.config.invalid_reward]  # None: TRL's "not applicable"
        assert any("timeout" in rec.getMessage() for rec in caplog.records)
        assert reward._runner.backend.respawns == 1
        assert reward(completions=[GARBAGE], scene="wipe_table", seed=1, preset="default") == [-1.0]


def test_raising_episode_gets_error_reward(batch, caplog):
    """An episode that raises in its worker (here: a robot file that is not there) is `error_reward`, logged,
    not cached (the next call tries it again)."""
    i = batch["kinds"].index("truth")
    bad = [["robot.kind=menagerie", "robot.path=/nonexistent/panda.xml"]]
    with SimReward(workers=1, error_reward=-0.5) as reward:
        with caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
            got = reward(completions=[batch["completions"][i]], scene=batch["scene"][i], seed=0, preset="default",
                         overrides=bad)
            again = reward(completions=[batch["completions"][i]], scene=batch["scene"][i], seed=0, preset="default",
                           overrides=bad)
        assert got == again == [-0.5]
        assert reward.stats.errors == 2 and reward.stats.episodes_run == 2 and reward.stats.cache_hits == 0
        assert sum("raised" in rec.getMessage() for rec in caplog.records) == 2


def test_two_call_preset_answers_one_call(tmp_path):
    """maniplvm_r1 asks box and trace in two calls: a completion answers one (`asks`), the oracle the other."""
    truth, _ = _answers("push_to_target", 0, "maniplvm_r1")
    cols = dict(completions=[truth[1], GARBAGE, truth[0]], scene="push_to_target", seed=0, preset="maniplvm_r1",
                asks=["trace", "trace", "box"])
    cache = tmp_path / "cache.jsonl"
    with SimReward(workers=1, start=False, cache_path=str(cache)) as reward:
        got = reward(**cols)
        assert got[0] == pytest.approx(1.0) and got[1] == -1.0
        assert got[2] == pytest.approx(1.0)
        with pytest.raises(ValueError, match="valid: both, box, trace"):
            reward(completions=[truth[1]], scene="push_to_target", seed=0, preset="maniplvm_r1", asks="point")
    with SimReward(workers=1, start=False, cache_path=str(cache)) as again:  # the on-disk cache outlives the first
        assert again(**cols) == got
        assert again.stats.episodes_run == 0 and again.stats.cache_hits == 2


def test_columns_and_settings_are_checked():
    with SimReward(start=False) as reward:
        with pytest.raises(ValueError, match=r"\['seed'\]"):
            reward(completions=["x"], scene="wipe_table", preset="default")
        with pytest.raises(ValueError, match="unknown prompt preset"):
            reward(completions=["x"], scene="wipe_table", seed=0, preset="nope")
        with pytest.raises(ValueError, match="'seed' must hold integers"):
            reward(completions=["x"], scene="wipe_table", seed=-1, preset="default")
        with pytest.raises(ValueError, match="3 rows for 2"):
            reward(completions=["x", "y"], scene=["wipe_table"] * 3, seed=0, preset="default")
        assert reward(completions=[None, ""], scene="wipe_table", seed=0, preset="default") == [-1.0, -1.0]
        assert reward.stats.episodes_run == 0
    with pytest.raises(ValueError, match="valid: local, ray"):
        SimRewardConfig(backend="slurm")
    with pytest.raises(TypeError, match="valid: success, progress"):
        SimReward(sucess=1.0, start=False)
    with pytest.raises(ValueError, match="all 0"):
        SimRewardConfig(success=0, progress=0, subgoals=0)
    assert SimRewardConfig(success=1, progress=1, subgoals=2).mix(True, 0.5, 0.25) == pytest.approx((1 + 0.5 + 0.5) / 4)


def test_ray_backend_same_rewards(local, batch):
    ray = pytest.importorskip("ray")
    _, first, _ = local
    owned = not ray.is_initialized()
    if owned:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        with SimReward(backend="ray", workers=2, cache=False) as reward:
            got = reward(**_cols(batch))
            assert got == first
            assert reward.stats.episodes_run == 4 and reward.stats.errors == 0
    finally:
        if owned:
            ray.shutdown()


def test_rounds_override_runs_every_round_with_scene_reuse(batch, caplog):
    """`rounds=2` in a row's overrides: the worker does not hand a cached scene (its renderer closed after
    the prompt) to an episode that renders again; the record has its rounds, no error."""
    i = batch["kinds"].index("idle")
    with SimReward(workers=1, reuse_scenes=True, error_reward=-0.5) as reward:
        with caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
            got = reward(completions=[batch["completions"][i]] * 2, scene=batch["scene"][i], seed=0,
                         preset="default", overrides=[[], ["rounds=2"]])
        assert reward.stats.errors == 0 and not any("raised" in rec.getMessage() for rec in caplog.records)
        assert -0.5 not in got
