"""sim2d3d.gym: `gymnasium.make("sim2d3d/<scene>-v0")`, a step per round, checked by gymnasium's own checker,
driven by the oracle's answers and compared with the episode the pipeline plays by itself."""

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import sim2d3d.gym  # noqa: E402  (registers the scenes)
from gymnasium.utils.env_checker import check_env  # noqa: E402

from sim2d3d.config import ConfigError, load_config  # noqa: E402
from sim2d3d.gym import AnyText, env_id, register_envs  # noqa: E402
from sim2d3d.pipeline import run_episode  # noqa: E402
from sim2d3d.pipeline.rounds import EpisodeSession  # noqa: E402
from sim2d3d.policies import make_policy  # noqa: E402
from sim2d3d.prompts import get_preset  # noqa: E402
from sim2d3d.results import Failure  # noqa: E402
from sim2d3d.tasks.registry import scene_names  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"width": 160, "height": 120}  # fast renders where the test does not need the full image
GARBAGE = "I cannot see a table in this picture."


def oracle_action(env, oracle):
    """The oracle's answer to the env's current round (built on that round's ground truth), as the action."""
    answers = oracle.respond(env.unwrapped.requests())
    return answers[0] if len(answers) == 1 else tuple(answers)


@pytest.fixture(scope="module")
def oracle():
    return make_policy(load_config(["policy=oracle"]).policy)


def test_every_scene_has_an_id_that_makes_its_env():
    assert register_envs() == tuple(f"sim2d3d/{s}-v0" for s in scene_names())  # idempotent
    for scene in scene_names():
        env = gymnasium.make(env_id(scene))
        assert env.unwrapped.scene == scene and env.spec.id == f"sim2d3d/{scene}-v0"
        env.close()
    env = gymnasium.make("sim2d3d.gym:sim2d3d/wipe_table-v0")  # gymnasium's module:id form imports it
    assert env.unwrapped.scene == "wipe_table"


def test_the_package_declares_the_entry_point_and_the_extra():
    tomllib = pytest.importorskip("tomllib")  # python >= 3.11
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    target = meta["entry-points"]["gymnasium.envs"]["sim2d3d"]
    module, attr = target.split(":")
    assert getattr(__import__(module, fromlist=[attr]), attr) is register_envs
    assert any(d.startswith("gymnasium") for d in meta["optional-dependencies"]["gym"])
    assert any("gym" in d.split("[")[-1] for d in meta["optional-dependencies"]["test"] if d.startswith("sim2d3d["))


@pytest.mark.parametrize("scene,preset", [("press_button", "default"), ("open_drawer", "robobrain2")])
def test_check_env_passes(scene, preset):
    env = gymnasium.make(env_id(scene), rounds=2, preset=preset, render_mode="rgb_array", **SMALL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # gymnasium warns on anything doubtful
        check_env(env.unwrapped)
    env.close()


def test_spaces_admit_any_answer_and_a_sample_is_a_classified_round():
    env = gymnasium.make("sim2d3d/put_in_bowl-v0", rounds=3, max_answer_chars=2000, **SMALL)
    space = env.action_space
    assert isinstance(space, AnyText) and space.max_length == 2000
    for text in ("", "好的，盒子在 [1, 2, 3, 4]", "<think>…</think>\n’", "x" * 2000):
        assert space.contains(text)
    assert not space.contains("x" * 2001) and not space.contains(3)
    obs, _ = env.reset(seed=0)
    assert obs in env.observation_space
    space.seed(7)
    for _ in range(2):
        _, reward, terminated, _, info = env.step(space.sample())
        assert info["failure"] in {f.value for f in Failure}
        json.dumps(info, allow_nan=False)
        if info["failure"] in ("invalid_output", "model_error"):
            assert reward == 0.0 and not terminated
    env.close()


def test_reset_shows_the_episode_of_that_seed():
    env = gymnasium.make("sim2d3d/wipe_table-v0", **SMALL)
    obs, info = env.reset(seed=5)
    cfg = load_config(["scene=wipe_table", "seed=5", *(f"render.{k}={v}" for k, v in SMALL.items())])
    with EpisodeSession(cfg) as session:  # the pipeline, on its own
        expected = session.observe()
        instruction = session.episode.instruction
    assert obs["image"].dtype == np.uint8 and obs["image"].shape == (120, 160, 3)
    np.testing.assert_array_equal(obs["image"], expected.rgb)
    assert obs["instruction"] == instruction == info["instruction"]
    assert [p["messages"] for p in info["prompts"]] == [p.to_dicts() for p in expected.prompts]
    assert info["prompts"][0]["messages"][0]["content"][0] == {"type": "image"}
    np.testing.assert_allclose(info["ground_truth"]["box"], expected.ground_truth.box, atol=1e-4)
    json.dumps(info, allow_nan=False)
    env.close()


def test_same_seed_same_observation_and_info():
    env = gymnasium.make("sim2d3d/push_to_target-v0", **SMALL)
    a, info_a = env.reset(seed=11)
    b, info_b = env.reset(seed=11)
    c, _ = env.reset(seed=12)
    np.testing.assert_array_equal(a["image"], b["image"])
    assert a["instruction"] == b["instruction"] and info_a == info_b
    assert not np.array_equal(a["image"], c["image"])  # the scene is drawn from the seed
    env.reset(seed=3)
    d, _ = env.reset()  # no seed: drawn from the env's generator, itself seeded by the last seed given
    env.reset(seed=3)
    e, _ = env.reset()
    np.testing.assert_array_equal(d["image"], e["image"])
    env.close()


@pytest.mark.parametrize("scene,preset", [("put_in_bowl", "default"), ("open_drawer", "maniplvm_r1")])
def test_an_oracle_driven_loop_succeeds_and_matches_the_pipeline(scene, preset, oracle):
    env = gymnasium.make(env_id(scene), rounds=3, preset=preset, render_mode="rgb_array")
    obs, info = env.reset(seed=1)
    progress0 = info["progress"]
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(oracle_action(env, oracle))
        total, steps = total + reward, steps + 1
        json.dumps(info, allow_nan=False)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["success"] and info["end"] == "success" and info["next"] is None
    assert total == pytest.approx(info["progress"] - progress0, abs=1e-5)
    np.testing.assert_array_equal(env.render(), obs["image"])
    result = env.unwrapped.episode_result
    assert result.success and result.success_round == steps
    cfg = load_config([f"scene={scene}", "seed=1", "rounds=3", f"policy.preset={preset}"])
    alone = run_episode(cfg, pictures=False).result  # the same episode, the session asking the oracle itself
    assert [r.as_raw() for r in result.rounds] == [r.as_raw() for r in alone.rounds]
    with pytest.raises(RuntimeError, match="reset"):
        env.step("x")
    env.close()


def test_garbage_scores_nothing_then_the_oracle_finishes_in_round_two(oracle):
    env = gymnasium.make("sim2d3d/put_in_bowl-v0", rounds=3)
    obs0, info0 = env.reset(seed=2)
    obs1, reward, terminated, truncated, info1 = env.step(GARBAGE)
    assert (reward, terminated, truncated) == (0.0, False, False)
    assert info1["failure"] == "invalid_output" and info1["parse"]["failure"] == "no_numbers"
    assert info1["execution"] is None and info1["next"]["round"] == 2
    np.testing.assert_array_equal(obs1["image"], obs0["image"])  # nothing moved
    assert info1["progress"] == info0["progress"]
    _, reward, terminated, _, info = env.step(oracle_action(env, oracle))
    assert terminated and info["index"] == 2 and info["execution"] is not None
    assert reward == pytest.approx(info["progress"] - info1["progress"], abs=1e-6) and reward > 0
    assert env.unwrapped.episode_result.success_round == 2
    env.close()


def test_one_gl_context_and_a_renderer_per_running_episode():
    from sim2d3d.render import context

    env = gymnasium.make("sim2d3d/wipe_table-v0", **SMALL)
    env.reset(seed=0)
    gl, live = context._GL_CONTEXT, len(context._LIVE)
    env.reset(seed=1)  # the previous episode's renderer is released, the GL context stays
    assert context._GL_CONTEXT is gl and gl is not None and len(context._LIVE) == live
    env.close()
    assert len(context._LIVE) == live - 1


def test_truncated_after_k_rounds_and_the_success_reward():
    env = gymnasium.make("sim2d3d/press_button-v0", rounds=2, reward="success", **SMALL)
    env.reset(seed=0)
    _, r1, term1, trunc1, info1 = env.step(GARBAGE)
    _, r2, term2, trunc2, info2 = env.step(GARBAGE)
    assert (r1, term1, trunc1, info1["end"]) == (0.0, False, False, None)
    assert (r2, term2, trunc2, info2["end"]) == (0.0, False, True, "rounds")
    assert len(env.unwrapped.episode_result.rounds) == 2 and not env.unwrapped.episode_result.success
    with pytest.raises(RuntimeError, match="reset"):
        env.step(GARBAGE)
    env.close()
    env.close()  # idempotent


def test_a_two_prompt_preset_takes_one_answer_per_prompt():
    env = gymnasium.make("sim2d3d/wipe_table-v0", preset="robobrain2", rounds=2, **SMALL)
    assert isinstance(env.action_space, gymnasium.spaces.Tuple) and len(env.action_space) == 2
    _, info = env.reset(seed=0)
    assert [p["asks"] for p in info["prompts"]] == list(get_preset("robobrain2").asks)
    with pytest.raises(ValueError, match="2 prompt"):
        env.step(GARBAGE)
    _, reward, _, _, info = env.step((GARBAGE, None))  # None: no answer to that prompt
    assert reward == 0.0 and info["failure"] in ("invalid_output", "model_error")
    env.close()


def test_make_arguments_are_checked_and_name_the_valid_choices():
    with pytest.raises(ConfigError, match="maniplvm_r1"):
        gymnasium.make("sim2d3d/wipe_table-v0", preset="nope")
    with pytest.raises(ConfigError, match="reset"):
        gymnasium.make("sim2d3d/wipe_table-v0", overrides=["seed=3"])
    with pytest.raises(ConfigError, match="rounds"):
        gymnasium.make("sim2d3d/wipe_table-v0", rounds=0)
    with pytest.raises(ValueError, match="progress, success"):
        gymnasium.make("sim2d3d/wipe_table-v0", reward="dense")
    with pytest.raises(TypeError, match="preset"):
        gymnasium.make("sim2d3d/wipe_table-v0", presett="default")
    with pytest.raises(ValueError, match="rgb_array"):
        sim2d3d.gym.Sim2D3DEnv("wipe_table", render_mode="human")  # make() wraps "human" as rgb_array
    typed = gymnasium.make("sim2d3d/wipe_table-v0", preset="maniplvm_r1", **SMALL)
    listed = gymnasium.make("sim2d3d/wipe_table-v0", overrides={"policy.preset": "maniplvm_r1",
                                                                 "render.width": 160, "render.height": 120})
    assert typed.reset(seed=0)[1] == listed.reset(seed=0)[1]
    typed.close(), listed.close()


def test_the_documented_agent_loop_runs_and_succeeds(capsys):
    doc = ROOT / "docs" / "models.md"
    text = doc.read_text().split("## gymnasium: a model in the loop", 1)[1].split("\n## ", 1)[0]
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    exec(compile(code, str(doc), "exec"), {})
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("round 1: none, progress 1.00, reward +1.00") and out[-1] == "success at round 1"
