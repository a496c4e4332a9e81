"""Sweeps end to end: determinism across worker counts / inference modes / Ray, resume after SIGINT
and SIGKILL, timeouts and failures as records, pipelined main-process inference."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from sim2d3d.results import EpisodeResult, Failure
from sim2d3d.sweep import run_sweep
from sim2d3d.sweep.pool import keep_pools
from sim2d3d.sweep.store import iter_records, load_records

BASE = ["scenes=[wipe_table]", "progress=false", "plots=false", "sample_images=0"]
VOLATILE = ("timings_s", "run")


def _stable(out: Path) -> dict:
    recs = {}
    for r in iter_records(out / "episodes.jsonl"):
        assert isinstance(r, EpisodeResult) and r.key not in recs, f"duplicate record {r.key}"
        recs[r.key] = {k: v for k, v in r.to_dict().items() if k not in VOLATILE}
    return dict(sorted(recs.items()))


@pytest.fixture(scope="module")
def one_worker(tmp_path_factory):
    out = tmp_path_factory.mktemp("w1")
    res = run_sweep(BASE + ["seeds=0:2", "policy.noise_px=[0,20]", "workers=1", f"out={out}", "sample_images=1"])
    assert res.ran == 4 and not res.interrupted
    return out, res


def test_deterministic_across_workers_and_modes(one_worker, tmp_path):
    one_worker, _ = one_worker
    ref = _stable(one_worker)
    assert len(ref) == 4 and sum(r["success"] for r in ref.values()) >= 2
    assert ref["wipe_table/seed=0/policy.noise_px=20.0"]["sweep"] == {"policy.noise_px": 20.0}
    two, main = tmp_path / "w2", tmp_path / "main"
    with keep_pools():  # the second sweep runs on the first one's warm workers, with the same records
        res = run_sweep(BASE + ["seeds=0:2", "policy.noise_px=[20,0]", "workers=2", f"out={two}"])
        assert res.workers == 2 and res.mode == "worker"
        assert _stable(two) == ref
        # two phases (prompts in a worker, oracle answers in the main process, episode in a worker)
        res = run_sweep(BASE + ["seeds=0:2", "policy.noise_px=[0,20]", "workers=2", "inference=main", f"out={main}"])
        assert res.mode == "main"
        assert _stable(main) == ref
    pids = [{int(r.run["worker"].rsplit(":", 1)[1]) for r in iter_records(o / "episodes.jsonl")} for o in (two, main)]
    assert pids[1] <= pids[0] and pids[0], pids  # the kept pool's workers ran the second sweep
    for pid in pids[0]:  # and the block's end closed them
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    # rerun: nothing to do; summaries and the sample written
    res = run_sweep(BASE + ["seeds=0:2", "policy.noise_px=[0,20]", "workers=2", f"out={two}"])
    assert res.ran == 0 and res.skipped == 4
    assert (two / "summary.csv").exists() and (two / "summary.md").exists()
    assert len(list(one_worker.glob("episodes/*/overlay.png"))) == 1


def test_stored_lines_round_trip(one_worker):
    out, res = one_worker
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == 4
    loaded = load_records(out / "episodes.jsonl")
    for line in lines:
        rec = EpisodeResult.from_json(line)
        assert json.loads(rec.to_json()) == json.loads(line)  # nothing lost, nothing added
        assert EpisodeResult.from_dict(rec.to_dict()) == rec
        assert loaded[rec.key] == rec == res.records[rec.key]  # what the sweep returned is what a resume reads
        assert rec.key.startswith(f"{rec.episode_id.scene}/seed={rec.episode_id.seed}/")
        assert rec.config_hash and rec.run["stage"] == "full" and not rec.extra


def _raise_os_error(*args, **kwargs):
    raise OSError("disk full")


def test_sample_pictures_never_change_the_category(monkeypatch, tmp_path):
    from sim2d3d.sweep import stages
    from sim2d3d.sweep.config import make_plan
    from sim2d3d.sweep.jobs import FullJob

    plan = make_plan(BASE + ["seeds=0", "sample_images=1", f"out={tmp_path / 'x'}"])
    job = FullJob(plan.specs[0], plan.base_hash)
    assert job.spec.sample
    good = stages.run_full(job)
    assert {"overlay.png", "prompt.png", "result.json"} <= set(good.files) and good.record.flags == ()
    monkeypatch.setattr("sim2d3d.report.result.write_episode", _raise_os_error)  # in the worker
    bad = stages.run_full(job)
    assert bad.files == {} and bad.record.flags == ("sample_files_failed: OSError: disk full",)
    assert bad.record.failure is good.record.failure and bad.record.success == good.record.success
    assert bad.record.replace(flags=(), timings_s={}, run={}) == good.record.replace(timings_s={}, run={})
    # writing them in the main process fails: the record is stored, flagged, its category kept
    monkeypatch.undo()
    monkeypatch.setattr("sim2d3d.sweep.store.EpisodeStore.write_file", _raise_os_error)
    res = run_sweep(BASE + ["seeds=0", "sample_images=1", "workers=1", f"out={tmp_path / 'y'}"])
    rec = res.records[job.spec.key]
    assert rec.flags == ("sample_files_failed: OSError: disk full",)
    assert rec.failure is good.record.failure and rec.success == good.record.success
    assert not list((tmp_path / "y").glob("episodes/*/*"))


BAD_ANSWERS = [  # (scene, seed, answer): what a model might say; each ends in some category
    ("open_drawer", 0, '{"box": [0, 0, 999, 999], "trace": [[0, 0], [500, 500], [999, 999]]}'),  # waypoint 0 out of reach
    ("open_drawer", 1, '{"box": [1e308, 100, 200, 400], "trace": [[1, 2], [3, 4], [5, 6]]}'),  # out of range
    ("open_drawer", 2, "I cannot see a drawer here."),
    ("wipe_table", 0, '{"box": [300, 300, 500, 500], "trace": [[999, 999], [998, 0], [0, 998], [1, 1]]}'),
    ("wipe_table", 1, '{"box": [300, 300, 300, 300], "trace": [[400, 400], [450, 450], [500, 500]]}'),  # empty box
]


def _without_volatile(record: EpisodeResult) -> dict:
    return {k: v for k, v in record.to_dict().items() if k not in VOLATILE}


@pytest.mark.parametrize("policy", ["oracle", "replay"])
def test_sampled_and_unsampled_episodes_give_identical_records(policy, tmp_path):
    """An episode sampled for pictures gets exactly the record it gets unsampled (flags included)."""
    import dataclasses

    from sim2d3d.sweep import stages
    from sim2d3d.sweep.config import make_plan
    from sim2d3d.sweep.jobs import FullJob

    answers = tmp_path / "answers.jsonl"
    answers.write_text("".join(json.dumps({"scene": sc, "seed": se, "asks": "both", "answer": a}) + "\n"
                               for sc, se, a in BAD_ANSWERS))
    extra = [f"policy.replay_path={answers}"] if policy == "replay" else []
    plan = make_plan(["scenes=[open_drawer,wipe_table]", "seeds=0:3", "sample_images=3", f"policy={policy}",
                      *extra, f"out={tmp_path / 'x'}"])
    wanted = {(sc, se) for sc, se, _ in BAD_ANSWERS} if policy == "replay" else {("open_drawer", 0), ("wipe_table", 2)}
    specs = [s for s in plan.specs if (s.scene, s.seed) in wanted]
    assert len(specs) == len(wanted) and all(s.sample for s in specs)
    failures = set()
    for spec in specs:
        sampled = stages.run_full(FullJob(spec, plan.base_hash))
        unsampled = stages.run_full(FullJob(dataclasses.replace(spec, sample=False), plan.base_hash))
        assert {"overlay.png", "prompt.png", "result.json"} <= set(sampled.files) and unsampled.files == {}
        assert _without_volatile(sampled.record) == _without_volatile(unsampled.record), spec.key
        assert json.loads(sampled.files["result.json"])["failure"] == sampled.record.failure.value
        failures.add(sampled.record.failure)
    assert Failure.ERROR not in failures
    if policy == "replay":  # the answers above reach several stages, not one
        assert len(failures) >= 2, failures


def test_ray_backend_same_records(one_worker, tmp_path):
    pytest.importorskip("ray")
    one_worker, _ = one_worker
    out = tmp_path / "ray"
    res = run_sweep(BASE + ["seeds=0:2", "policy.noise_px=[0,20]", "backend=ray", "ray.num_cpus=2", f"out={out}"])
    assert res.ran == 4 and res.workers == 2
    assert _stable(out) == _stable(one_worker)
    assert all(r.run["worker"].startswith("ray-") for r in iter_records(out / "episodes.jsonl"))


PLUGIN = '''
import time
from sim2d3d.policies.base import Policy, register
from sim2d3d.policies.oracle import OraclePolicy
try:
    from sim2d3d.policies import ModelError  # adapters return it in place of a text
except ImportError:
    ModelError = None

@register("sweeptest_flaky_oracle")
class FlakyOracle(OraclePolicy):
    runs_in_worker = True
    def respond(self, requests):
        if requests[0].seed == 1:
            time.sleep(3600)
        if requests[0].seed == 2:
            raise RuntimeError("model exploded")
        if requests[0].seed == 3:
            import os
            os._exit(3)
        return super().respond(requests)

@register("sweeptest_remote")
class Remote(Policy):
    concurrency = 4
    def __init__(self, cfg):
        pass
    def respond(self, requests):
        time.sleep(1.0)
        if requests[0].seed % 2:
            raise ConnectionError("server down")
        if requests[0].seed == 4 and ModelError is not None:
            return [ModelError("http_503", "overloaded")] * len(requests)
        return ["I cannot see a box here."] * len(requests)
'''


@pytest.fixture()
def plugin(tmp_path, monkeypatch):
    d = tmp_path / "plugin"
    d.mkdir()
    (d / "sweeptest_plugin.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(d))  # spawn passes sys.path to the workers
    return "sweeptest_plugin"


def test_failures_are_records_and_hung_workers_replaced(plugin, tmp_path):
    out = tmp_path / "fail"
    res = run_sweep(BASE + ["seeds=0:5", "policy=sweeptest_flaky_oracle", "workers=2", "episode_timeout_s=5",
                            f"imports=[{plugin}]", f"out={out}"])
    recs = {r.seed: r for r in iter_records(out / "episodes.jsonl")}
    assert sorted(recs) == [0, 1, 2, 3, 4]
    assert recs[0].success and recs[4].success
    assert recs[1].failure is Failure.TIMEOUT and "wall clock" in recs[1].failure_detail
    assert recs[2].failure is Failure.MODEL_ERROR and "exploded" in recs[2].failure_detail
    assert recs[3].failure is Failure.ERROR and "worker died" in recs[3].failure_detail
    assert recs[1].run["stage"] == "full" and recs[1].key == "wipe_table/seed=1"
    assert res.respawns == 2
    assert "fail_timeout" in (out / "summary.csv").read_text().splitlines()[0]


def test_main_process_inference_pipelined(plugin, tmp_path):
    out = tmp_path / "remote"
    import sim2d3d.policies as policies

    has_model_error = hasattr(policies, "ModelError")
    res = run_sweep(BASE + ["seeds=0:6", "policy=sweeptest_remote", "workers=2", f"imports=[{plugin}]", f"out={out}"])
    assert res.mode == "main" and res.inference["max_in_flight"] >= 2
    recs = {r.seed: r for r in iter_records(out / "episodes.jsonl")}
    assert sorted(recs) == list(range(6))
    for s, r in recs.items():
        if s % 2:
            assert r.failure is Failure.MODEL_ERROR and "server down" in r.failure_detail
            assert r.ground_truth.box is not None and r.instruction and r.run["stage"] == "inference"
        elif s == 4 and has_model_error:
            assert r.failure is Failure.MODEL_ERROR and "overloaded" in r.failure_detail
        else:
            assert r.failure is Failure.INVALID_OUTPUT and r.answers[0] == "I cannot see a box here."
            assert r.run["stage"] == "answers" and r.timings_s["policy"] == r.run["inference_s"] > 0  # the main process' call


def _wait_lines(path: Path, n: int, proc, limit=60.0):
    t_end = time.monotonic() + limit
    while time.monotonic() < t_end:
        if path.exists() and path.read_bytes().count(b"\n") >= n:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    raise AssertionError(f"no {n} records in {limit} s")


def _default_sigint() -> None:
    """In the child: Ctrl-C as a terminal delivers it. A suite started in the background (`cmd &` in a
    script) inherits SIGINT ignored, and Python then never raises KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_interrupt_and_sigkill_then_resume(tmp_path):
    out = tmp_path / "kill"
    cmd = [sys.executable, "-m", "sim2d3d.sweep", *BASE, "seeds=0:6", "workers=2", f"out={out}"]
    jsonl = out / "episodes.jsonl"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    # Ctrl-C: clean stop, summaries and a resume hint
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, start_new_session=True,
                         preexec_fn=_default_sigint)
    try:
        _wait_lines(jsonl, 1, p)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == 130, err
    assert "resume with: python -m sim2d3d.sweep" in err and (out / "summary.csv").exists()
    n_first = len(list(iter_records(jsonl)))
    # SIGKILL of the sweep process (its workers are left to notice and exit)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, start_new_session=True)
    try:
        _wait_lines(jsonl, n_first + 2, p)
        os.kill(p.pid, signal.SIGKILL)
        p.wait(10)
        with open(jsonl, "ab") as f:  # as if it died mid-write
            f.write(b'{"key": "wipe_table/seed=5", "sce')
    finally:
        time.sleep(0.5)
        try:
            os.killpg(p.pid, signal.SIGKILL)  # workers still finishing an episode
        except ProcessLookupError:
            pass
    done_before = {r.key for r in iter_records(jsonl)}
    assert 0 < len(done_before) < 6
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    keys = [json.loads(line)["key"] for line in jsonl.read_text().splitlines()]
    assert sorted(keys) == sorted(f"wipe_table/seed={s}" for s in range(6))  # every episode exactly once
    assert f"{6 - len(done_before)} episodes run, {len(done_before)} already done" in p.stdout


def test_cli_errors(tmp_path, capsys):
    from sim2d3d.sweep.__main__ import main

    assert main(["seeds=0:2", "policy.noise_px=-1x", f"out={tmp_path}"]) == 2
    assert main(["scenes=[nope]", f"out={tmp_path}"]) == 2
    assert main(["--help"]) == 0
    # another base config into the same folder is refused
    out = tmp_path / "m"
    run_sweep(BASE + ["seeds=0:1", "workers=1", "policy.noise_px=0", f"out={out}"])
    capsys.readouterr()
    assert main(BASE + ["seeds=0:1", "workers=1", "policy.noise_px=5", f"out={out}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()  # one line, naming what differs
    assert len(err) == 1 and "another base config" in err[0] and "policy.noise_px: 0.0 -> 5.0" in err[0], err
