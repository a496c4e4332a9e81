"""`Sim2D3DEnv`: one sim2d3d scene as a gymnasium environment, a step per round (`rounds=K`).

`reset(seed=s)` builds scene seed `s` (the episode `python -m sim2d3d.run seed=s` plays) and shows
it; `step(answer)` parses, lifts, plans and executes the model's answer text from the robot's
current state (one round of `EpisodeSession`) and shows the scene as it left it. The reward is the
task progress gained this round (`reward="progress"`; progress derives from the scene's ordered
subgoals, `tasks.subgoals.subgoal_progress`, so a subgoal reached stays counted and the gain is never
negative) or 1 for the round that finished the task (`reward="success"`); `terminated` when the
task is done, `truncated` after round K (or when the object to act on is out of view, `info["end"]`).

Observation: `{"image": (H, W, 3) uint8, "instruction": str}`; the instruction is at most
`INSTRUCTION_MAX_CHARS` characters (a longer one, from a `scene.instruction=` override, is clipped;
`info["instruction"]` of `reset` is the whole text), so the observation is always in
`observation_space`. Action: the answer text (`AnyText`: a `str`), or, for a preset that asks twice
(a box call, then a trace call), a tuple or list of one text per prompt; None (or a `ModelError`) is
"no answer". Any other type (bytes included: decode them first) is a TypeError from `step` (the
wrong number of answers: a ValueError), and no round is played; every str is a valid answer, the
round classifies what it cannot read.
`info` of `reset`: the round's prompts (chat messages; an `{"type": "image"}` part is the image),
ground truth and the task's progress (from its subgoals); of `step`: the round's record (`RoundResult`, strict JSON)
with the next round's prompts and ground truth under `"next"`. Scenes share the process-wide GL
context.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from sim2d3d.config import to_dict
from sim2d3d.gym.config import env_overrides, seeded_config
from sim2d3d.gym.spaces import AnyText
from sim2d3d.pipeline.record import rounded_list
from sim2d3d.pipeline.rounds import EpisodeSession, RoundObservation
from sim2d3d.policies import ModelError, PolicyRequest
from sim2d3d.prompts import get_preset
from sim2d3d.results import Geometry2D, json_safe, round_finite
from sim2d3d.results.round import RoundResult

REWARDS = ("progress", "success")
"""`reward=`: task progress gained this round, or 1 for the round that finished the task."""

INSTRUCTION_MAX_CHARS = 4096
"""Longest instruction the observation holds [characters] (the scenes' are under 100; a longer one is clipped)."""

ENDS = ("success", "rounds", "affordance_not_visible")
"""`info["end"]` of an episode's last step: the task is done (terminated), round K was played, or the
object to act on is out of view so no further round can start (both truncated)."""

SEED_LIMIT = 2**31 - 1
"""`reset()` without a seed draws the episode seed from [0, SEED_LIMIT) with the env's generator."""


def prompt_info(prompt) -> dict:
    """A prompt as plain data: its chat messages (image parts are placeholders) and how it is read."""
    return {"preset": prompt.preset, "asks": prompt.asks, "convention": prompt.convention,
            "messages": prompt.to_dicts(), "generation_suffix": prompt.generation_suffix}


def round_info(obs: RoundObservation) -> dict:
    """What round `obs.index` asks: the prompts and the ground truth (norm1000 box and trace)."""
    gt = obs.ground_truth
    return {"round": int(obs.index), "prompts": [prompt_info(p) for p in obs.prompts],
            "ground_truth": Geometry2D(rounded_list(gt.box), rounded_list(gt.trace))._asdict()}


class Sim2D3DEnv(gymnasium.Env):
    """Scene `scene`, up to `rounds` rounds per episode. `overrides` (`["key=value"]` or a dict) and the
    typed keyword arguments (`preset`, `history`, `max_answer_chars`, `assist`, `width`, `height`) set
    the run config (sim2d3d.gym.config)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1}  # a frame per round

    def __init__(self, scene: str = "wipe_table", rounds: int = 3, reward: str = "progress", overrides=None,
                 render_mode: str | None = None, **typed: Any):
        if reward not in REWARDS:
            raise ValueError(f"reward: expected one of {', '.join(REWARDS)}, got {reward!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            modes = ", ".join(self.metadata["render_modes"])
            raise ValueError(f"render_mode: expected None or one of {modes}, got {render_mode!r}")
        self.reward_mode, self.render_mode = reward, render_mode
        self._overrides = env_overrides(scene, rounds, overrides, **typed)
        cfg = seeded_config(self._overrides, 0)
        self.scene, self.max_rounds = str(cfg.scene), int(cfg.rounds)
        preset = get_preset(cfg.policy.preset)
        self.calls, self.asks = preset.calls, tuple(preset.asks)
        text = [AnyText(int(cfg.policy.max_answer_chars)) for _ in range(self.calls)]
        self.action_space = text[0] if self.calls == 1 else spaces.Tuple(text)
        H, W = int(cfg.render.height), int(cfg.render.width)
        self.observation_space = spaces.Dict({
            "image": spaces.Box(0, 255, (H, W, 3), np.uint8),
            "instruction": AnyText(INSTRUCTION_MAX_CHARS),  # "" too: `scene.instruction=` may set it
        })
        self._session: EpisodeSession | None = None
        self._frame: np.ndarray | None = None
        self._progress = 0.0
        self.episode_result = None
        """The finished episode's EpisodeResult (what result.json holds), None while it runs."""

    # ---- gymnasium API -------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"reset(options=...): no options are read (got {sorted(options)}); "
                             "the scene's config is make()'s")
        episode_seed = int(seed) if seed is not None else int(self.np_random.integers(0, SEED_LIMIT))
        self._end_session()
        cfg = seeded_config(self._overrides, episode_seed)
        self._session = EpisodeSession(cfg, config_dict=to_dict(cfg))
        self.episode_result = None
        obs = self._session.observe()
        self._progress = round_finite(self._session.progress, 6)
        self._frame = obs.rgb
        info = {"scene": self.scene, "seed": episode_seed, "instruction": self._session.episode.instruction,
                "progress": self._progress, **round_info(obs)}
        return self._observation(), json_safe(info)

    def step(self, action):
        session = self._live_session()
        record = session.step(self._answer_texts(action))
        reward = self._reward(record)
        self._progress = record.progress
        nxt = None
        if session.done:
            out = session.finish(pictures=True)
            self.episode_result, self._frame = out.result, out.final_rgb
            end = ENDS[0] if record.success else ENDS[1] if record.index >= self.max_rounds else ENDS[2]
        else:
            obs = session.observe()
            self._frame, end, nxt = obs.rgb, None, round_info(obs)
        info = {**record.as_raw(), "end": end, "next": nxt}
        terminated = bool(record.success)
        return self._observation(), reward, terminated, end is not None and not terminated, json_safe(info)

    def render(self) -> np.ndarray | None:
        """The current frame, (H, W, 3) uint8 (render_mode="rgb_array"); None before a reset."""
        if self.render_mode is None:
            gymnasium.logger.warn('render() with render_mode=None: make the env with render_mode="rgb_array"')
            return None
        return None if self._frame is None else self._frame.copy()

    def close(self) -> None:
        """Releases the running episode's renderer (idempotent)."""
        self._end_session()

    # ---- for agents ------------------------------------------------------------------------------
    @property
    def round_observation(self) -> RoundObservation:
        """The round about to be played: image, sim2d3d Prompt objects, ground truth."""
        return self._live_session().observe()

    def requests(self) -> list[PolicyRequest]:
        """The round's prompts as sim2d3d PolicyRequests: any sim2d3d policy (`oracle`, `hf`, `openai`)
        can answer them; `policy.respond(env.unwrapped.requests())` is one answer per prompt."""
        session = self._live_session()
        obs = session.observe()
        return [PolicyRequest(p, obs.ground_truth, session.episode_id, obs.index) for p in obs.prompts]

    # ---- internals -------------------------------------------------------------------------------
    def _observation(self) -> dict:
        instruction = str(self._session.episode.instruction)[:INSTRUCTION_MAX_CHARS]
        return {"image": self._frame.copy(), "instruction": instruction}

    def _live_session(self) -> EpisodeSession:
        if self._session is None:
            raise RuntimeError("call reset() first")
        if self._session.done:
            raise RuntimeError("the episode is over (terminated or truncated): call reset()")
        return self._session

    def _answer_texts(self, action) -> list:
        """The action as one answer per prompt: a str (or None, ModelError: no answer) for one prompt,
        a tuple or list of them for any preset (bytes are not a sequence of answers: an error)."""
        texts = [action] if isinstance(action, (str, ModelError)) or action is None else action
        if not isinstance(texts, (tuple, list)):
            hint = " (decode bytes first: action.decode('utf-8', 'replace'))" if isinstance(
                action, (bytes, bytearray, memoryview)) else ""
            raise TypeError(f"action: expected the answer text (str) or a tuple of one per prompt, got "
                            f"{type(action).__name__}{hint}")
        texts = list(texts)
        if len(texts) != self.calls:
            raise ValueError(f"action: preset asks {self.calls} prompt(s) ({', '.join(self.asks)}); "
                             f"got {len(texts)} answer(s)")
        bad = [type(t).__name__ for t in texts if not (t is None or isinstance(t, (str, ModelError)))]
        if bad:
            raise TypeError(f"action: each answer must be a str (None: no answer), got {', '.join(bad)}")
        return texts

    def _reward(self, record: RoundResult) -> float:
        if self.reward_mode == "success":
            return 1.0 if record.success else 0.0
        return round_finite(float(record.progress) - self._progress, 6)

    def _end_session(self) -> None:
        if self._session is not None:
            self._session.close()
            self._session = None

