"""Policy interface and registry: a batch of prompts in, one answer text per prompt out."""

from __future__ import annotations

import abc
import importlib
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple, Sequence, Union

from sim2d3d.prompts import Prompt


class PolicyRequest(NamedTuple):
    """One prompt of one episode. `ground_truth` is only for the oracle; models never see it."""

    prompt: Prompt
    ground_truth: Any  # sim2d3d.tasks.groundtruth.GroundTruth
    episode_key: str  # "scene/seed": stable identity of the episode
    seed: int


@dataclass(frozen=True)
class ModelError:
    """No answer could be had for a request (server down, timeout, load failure, missing replay line).

    Returned in place of the answer text; the pipeline classifies the episode as ``model_error``.
    ``message`` never holds a secret (adapters scrub it).
    """

    kind: str  # "connection", "timeout", "http_503", "http_400", "bad_response", "generation", "missing_answer", ...
    message: str = ""
    attempts: int = 1

    def __str__(self) -> str:
        tries = f" (after {self.attempts} attempts)" if self.attempts > 1 else ""
        return f"{self.kind}: {self.message}{tries}" if self.message else f"{self.kind}{tries}"

    def to_dict(self) -> dict:
        return {"kind": self.kind, "message": self.message, "attempts": self.attempts}


Answer = Union[str, ModelError]


class Policy(abc.ABC):
    """Answers prompts. Batched so adapters can pipeline or batch model calls."""

    name: str = ""
    parse_options: dict = {}
    """Extra keyword arguments for ``Preset.parse`` (e.g. the Qwen processor's min/max pixels)."""

    @abc.abstractmethod
    def respond(self, requests: Sequence[PolicyRequest]) -> list[Answer]:
        """One answer per request, in order: the text, or a :class:`ModelError` when none could be had.

        Must not raise for a bad model answer or an unreachable model.
        """

    def close(self) -> None:
        """Releases resources (servers, models)."""


POLICIES: dict[str, Callable[[Any], Policy]] = {}

BUILTIN = {
    "oracle": "sim2d3d.policies.oracle",
    "hf": "sim2d3d.policies.hf",
    "openai": "sim2d3d.policies.openai",
    "replay": "sim2d3d.policies.replay",
}
"""Built-in policies and the module that registers each (imported on demand: `hf` needs torch)."""


def register(name: str):
    """Class decorator: registers a policy factory taking the policy config."""

    def deco(cls):
        POLICIES[name] = cls
        cls.name = name
        return cls

    return deco


def make_policy(cfg) -> Policy:
    """The policy named `cfg.name`; the error names the valid choices."""
    if cfg.name not in POLICIES and cfg.name in BUILTIN:
        importlib.import_module(BUILTIN[cfg.name])
    if cfg.name not in POLICIES:
        raise ValueError(f"policy {cfg.name!r} not one of {tuple(sorted(set(POLICIES) | set(BUILTIN)))}")
    return POLICIES[cfg.name](cfg)
