"""The executor's kept IKs: a kept IK, reset for a new plan, drives the robot exactly as a new one;
the key tells robots apart; an IK on the scene model itself is never kept; threads never share one."""

import threading

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.execute import ExecConfig, TcpIK
from sim2d3d.execute.ik_cache import IKS, IKCache, robot_key
from sim2d3d.pipeline import run_episode
from sim2d3d.pipeline.observe import make_task_for


def _record(scene: str, seed: int, noise: float = 0.0) -> dict:
    cfg = load_config([f"scene={scene}", f"seed={seed}", "policy=oracle", f"policy.noise_px={noise}", "quiet=true"])
    rec = run_episode(cfg, pictures=False).result.to_dict()
    rec.pop("timings_s")
    return rec


def _episode(scene: str = "push_to_target", seed: int = 1):
    return make_task_for(load_config([f"scene={scene}", f"seed={seed}"])).build(seed)


# put_in_bowl and place_next_to: library scenes whose robots sit alike (the same bodies before it)
@pytest.mark.parametrize("first, then", [("push_to_target", "push_to_target"), ("put_in_bowl", "place_next_to")])
def test_kept_ik_gives_the_records_of_a_new_one(first, then):
    IKS.clear()
    fresh = _record(then, 3, noise=6.0)
    IKS.clear()
    _record(first, 4)  # leaves its IK, in another state, for the next plan
    hits = IKS.hits
    kept = _record(then, 3, noise=6.0)
    assert IKS.hits > hits  # the second plan did run on the kept IK
    assert kept == fresh
    assert kept["execution"]["n_ik_solves"] > 100 and kept["execution"]["status"] == "ok"


def test_key_tells_robot_placements_apart():
    ep = _episode()
    key = robot_key(ep.model, ep.robot)
    assert robot_key(_episode("push_to_target", 2).model, ep.robot) == key  # the same robot, base and qpos layout
    assert robot_key(_episode("open_door", 2).model, ep.robot) != key  # its robot joints sit elsewhere in qpos
    m = ep.model
    root = m.body(ep.robot.root_body).id
    m.body_pos[root, 0] += 0.01  # the base elsewhere
    assert robot_key(m, ep.robot) != key
    m.body_pos[root, 0] -= 0.01
    assert robot_key(m, ep.robot) == key
    hand = m.body(ep.robot.hand_body).id
    m.body_quat[hand] = [0.0, 1.0, 0.0, 0.0]  # a link of the arm turned
    assert robot_key(m, ep.robot) != key
    assert robot_key(_episode().model, ep.robot._replace(home_arm_qpos=np.zeros(7))) != key


def test_ik_on_the_scene_model_is_not_kept():
    ep, cache = _episode(), IKCache(4)
    on_scene = cache.get(ep.model, ep.robot, "w", lambda: TcpIK(ep.model, ep.robot, robot_only=False))
    assert on_scene.on_scene_model and len(cache.items) == 0
    again = cache.get(ep.model, ep.robot, "w", lambda: TcpIK(ep.model, ep.robot, robot_only=False))
    assert again is not on_scene and cache.misses == 2
    small = cache.get(ep.model, ep.robot, "w", lambda: TcpIK(ep.model, ep.robot))
    assert cache.get(ep.model, ep.robot, "w", lambda: TcpIK(ep.model, ep.robot)) is small
    assert cache.get(ep.model, ep.robot, "other weights", lambda: TcpIK(ep.model, ep.robot)) is not small
    assert (cache.hits, cache.misses) == (1, 4)


def test_threads_never_share_an_ik_and_the_cache_is_bounded():
    ep, cache = _episode(), IKCache(2)
    got = []
    make = lambda: TcpIK(ep.model, ep.robot)  # noqa: E731
    t = threading.Thread(target=lambda: got.append(cache.get(ep.model, ep.robot, "w", make)))
    t.start()
    t.join()
    here = cache.get(ep.model, ep.robot, "w", make)
    assert got[0] is not here and cache.misses == 2
    cache.get(ep.model, ep.robot, "w2", make)
    assert len(cache.items) == 2  # the oldest went
    with pytest.raises(ValueError, match="size"):
        IKCache(0)


def test_the_executor_uses_the_kept_ik_weights():
    from sim2d3d.execute.executor import _kept_ik

    ep = _episode()
    a = _kept_ik(ep.model, ep.robot, ExecConfig())
    assert _kept_ik(ep.model, ep.robot, ExecConfig()) is a
    b = _kept_ik(ep.model, ep.robot, ExecConfig(posture_cost=2e-3))
    assert b is not a and float(b.posture_task.cost[0]) == pytest.approx(2e-3)
