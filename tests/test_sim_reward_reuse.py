"""SimReward's per-prompt reuse in a worker: a prompt's later completions (its scene rendered once, the
compiled model copied, the config loaded once) give the records that fresh episodes give; the model copies
are bitwise fresh builds that an episode's writes never reach; jobs go out by prompt group."""

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
from omegaconf.errors import ReadonlyConfigError

from sim2d3d.config import load_config, to_dict
from sim2d3d.pipeline import prepare
from sim2d3d.pipeline.observe import make_task_for
from sim2d3d.prompts import get_preset
from sim2d3d.rewards import SimReward
from sim2d3d.rewards.sim_job import SCENES, run_reward_job
from sim2d3d.rewards.sim_pool import GroupQueue, JobOutcome
from sim2d3d.sweep import stages
from sim2d3d.sweep.config import VOLATILE_RUN_KEYS, EpisodeSpec
from sim2d3d.tasks.compiled import ModelCache


def _texts(scene: str, seed: int, n: int) -> list[str]:
    """`n` different answers near the ground truth (shifted by a few canonical units each)."""
    prep = prepare(load_config([f"scene={scene}", f"seed={seed}", "policy=oracle"]))
    prep.renderer.close()
    gt, p = prep.ground_truth, get_preset("default")
    box, trace = np.asarray(gt.box, float), np.asarray(gt.trace, float)
    return [p.render(box + 3 * k, trace + 2 * k, gt.image_size, think="go")[0] for k in range(n)]


def _records(texts, scene: str, seed: int, reuse: bool) -> list[dict]:
    """The records SimReward gets for `texts`, its jobs run in this process in order."""
    got = []

    def run(jobs):
        out = {}
        for job in jobs:
            rec = run_reward_job(job).record
            got.append({k: v for k, v in rec.to_dict().items() if k not in ("timings_s", "run")})
            out[job.cache_key] = JobOutcome(rec, "ok", "", "here")
        return out

    reward = SimReward(workers=1, start=False, cache=False, reuse_scenes=reuse)
    reward._runner.run = run
    reward(completions=texts, scene=[scene] * len(texts), seed=[seed] * len(texts), preset="default")
    reward.close()
    return got


@pytest.mark.parametrize("scene", ["wipe_table", "press_button"])  # both write to their episode as it runs
def test_reused_prompt_gives_fresh_records(scene):
    texts = _texts(scene, 2, 4)
    hits = SCENES.models.hits
    reused = _records(texts, scene, 2, reuse=True)  # a render, a compile, then two model copies
    assert SCENES.models.hits - hits == 2
    fresh = _records(texts, scene, 2, reuse=False)
    assert len(fresh) == 4 and reused == fresh
    assert len({str(r["execution"]) for r in fresh}) > 1  # the answers differ, so do the episodes


def _model_arrays(m: mujoco.MjModel) -> dict:
    return {k: np.array(getattr(m, k)) for k in ("geom_rgba", "geom_pos", "geom_size", "body_pos", "body_mass",
                                                  "qpos0", "jnt_range", "actuator_gainprm", "light_pos")}


def test_model_cache_copies_are_fresh_builds():
    cfg = load_config(["scene=wipe_table", "seed=3"])
    task, cache = make_task_for(cfg), ModelCache(2)
    fresh = task.build(3)
    first = task.build(3, models=cache)
    first.model.geom_rgba[:] = 0.5  # what the episode writes (the stain tracker hides wiped cells)
    first.data.qpos[:] = 0.1
    again = task.build(3, models=cache)
    assert (cache.hits, cache.misses) == (1, 1)
    assert again.model is not first.model and again.data is not first.data
    want = _model_arrays(fresh.model)
    for k, v in _model_arrays(again.model).items():
        assert np.array_equal(v, want[k]), k
    assert again.state.tracker.cell_ids.tolist() == fresh.state.tracker.cell_ids.tolist()
    for ep in (fresh, again):
        ep.data.ctrl[:] = 0.3
        mujoco.mj_step(ep.model, ep.data, nstep=50)
    assert again.data.qpos.tobytes() == fresh.data.qpos.tobytes()
    assert again.data.qvel.tobytes() == fresh.data.qvel.tobytes()
    with pytest.raises(ValueError, match="size"):
        ModelCache(0)


def test_config_loaded_once_per_overrides_read_only():
    spec = EpisodeSpec("k", "open_door", 4, ("scene=open_door", "policy=oracle", "seed=4"), ())
    cfg, d = stages._load(spec)
    cfg2, d2 = stages._load(spec)
    assert cfg2 is cfg and d2 == d and d2 is not d
    with pytest.raises(ReadonlyConfigError):
        cfg.seed = 5
    want = to_dict(load_config(list(spec.overrides)))
    for k in VOLATILE_RUN_KEYS:
        want.pop(k, None)
    assert d == want
    d["seed"] = -1
    assert stages._load(spec)[1]["seed"] == 4


def _job(group: str, i: int):
    return SimpleNamespace(spec=SimpleNamespace(overrides=(f"scene={group}",)), name=f"{group}{i}")


def test_jobs_go_out_by_prompt_group():
    queue = GroupQueue([_job(g, i) for g in "abc" for i in range(3)] + [_job("d", 0)])
    assert len(queue) == 10
    got = [queue.pop().name, queue.pop().name]  # two idle workers: two different prompts, largest first
    assert got == ["a0", "b0"]
    b, a = ("scene=b",), ("scene=a",)
    assert [queue.pop(b).name, queue.pop(a).name, queue.pop(b).name] == ["b1", "a1", "b2"]
    assert queue.pop(b).name == "c0"  # b is done: the largest prompt left
    assert queue.pop(a).name == "a2"
    assert [queue.pop(a).name, queue.pop(("scene=c",)).name] == ["c1", "c2"]  # a worker helps with c
    assert queue.pop(("scene=c",)).name == "d0" and len(queue) == 0
    with pytest.raises(IndexError):
        queue.pop()


def test_a_reward_workers_scene_has_no_colour_pass_and_no_shadow_map():
    """The default look casts shadows; a reward worker's observe stage (no prompt image) draws no colour
    pass and makes no shadow map, and its depth, segmentation and ground truth are a full prepare's."""
    cfg = load_config(["scene=put_in_bowl", "seed=3"])
    assert cfg.render.shadows and cfg.render.style == "studio"
    full, bare = prepare(cfg), prepare(cfg, msaa=0, colour=False)
    try:
        assert full.renderer.shadows and not bare.renderer.shadows and bare.frames.rgb is None
        assert np.array_equal(full.frames.seg, bare.frames.seg) and np.array_equal(full.frames.depth, bare.frames.depth)
        assert np.array_equal(full.ground_truth.box, bare.ground_truth.box)
        assert np.array_equal(full.ground_truth.trace, bare.ground_truth.trace)
    finally:
        full.renderer.close(), bare.renderer.close()
