"""sim2d3d.gym with unusual inputs: the observation is in `observation_space` on every scene and with any
instruction (longer than the space's limit, or empty), and an action that is not text (bytes, a dict, a
number) is one clear TypeError from step(), never read as a sequence of answers."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import sim2d3d.gym  # noqa: E402,F401  (registers the scenes)

from sim2d3d.gym import env_id  # noqa: E402
from sim2d3d.gym.env import INSTRUCTION_MAX_CHARS  # noqa: E402
from scene_sample import SCENES  # noqa: E402

SMALL = {"width": 96, "height": 72}
GARBAGE = "I cannot see a table in this picture."
LONG = ("Wipe the table, " * 400).strip()  # 6,399 characters: over the space's 4,096


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_observation_is_in_the_space(scene):
    env = gymnasium.make(env_id(scene), rounds=2, **SMALL)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs), scene
    assert obs["instruction"] == info["instruction"]
    obs, *_ = env.step(GARBAGE)
    assert env.observation_space.contains(obs), scene
    env.close()


@pytest.mark.parametrize("instruction", [LONG, "", "x" * INSTRUCTION_MAX_CHARS], ids=["long", "empty", "at_limit"])
def test_any_instruction_is_in_the_space_and_the_whole_text_is_in_info(instruction):
    env = gymnasium.make("sim2d3d/wipe_table-v0", overrides={"scene.instruction": repr(instruction)}, **SMALL)
    obs, info = env.reset(seed=0)
    assert info["instruction"] == instruction  # the whole text
    assert env.observation_space.contains(obs)
    assert obs["instruction"] == instruction[:INSTRUCTION_MAX_CHARS]
    obs, _, _, _, step_info = env.step(GARBAGE)
    assert env.observation_space.contains(obs) and step_info["failure"] == "invalid_output"
    env.close()


@pytest.mark.parametrize("action", [b'{"box": [1, 2, 3, 4]}', bytearray(b"ab"), memoryview(b"abc"), {"answer": "x"},
                                    3, 2.5, np.array(["x"])])
def test_an_action_that_is_not_text_is_a_type_error(action):
    env = gymnasium.make("sim2d3d/press_button-v0", **SMALL)
    env.reset(seed=0)
    with pytest.raises(TypeError, match="expected the answer text") as e:
        env.step(action)
    if isinstance(action, (bytes, bytearray, memoryview)):
        assert "decode" in str(e.value)
    _, reward, _, _, info = env.step(GARBAGE)  # the episode goes on: the bad action played no round
    assert info["index"] == 1 and reward == 0.0
    env.close()


def test_a_two_prompt_preset_rejects_bytes_per_prompt_and_takes_a_list():
    env = gymnasium.make("sim2d3d/wipe_table-v0", preset="robobrain2", rounds=2, **SMALL)
    env.reset(seed=0)
    with pytest.raises(TypeError, match="expected the answer text"):
        env.step(b"ab")  # 2 bytes: not 2 answers
    with pytest.raises(TypeError, match="must be a str"):
        env.step((GARBAGE, b"x"))
    _, _, _, _, info = env.step([GARBAGE, None])
    assert info["index"] == 1
    env.close()
