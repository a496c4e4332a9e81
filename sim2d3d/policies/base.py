"""Policy interface and registry: a batch of prompts in, one answer text per prompt out."""

from __future__ import annotations

import abc
from typing import Any, Callable, NamedTuple, Sequence

from sim2d3d.prompts import Prompt


class PolicyRequest(NamedTuple):
    """One prompt of one episode. `ground_truth` is only for the oracle; models never see it."""

    prompt: Prompt
    ground_truth: Any  # sim2d3d.tasks.groundtruth.GroundTruth
    episode_key: str  # "scene/seed": stable identity of the episode
    seed: int


class Policy(abc.ABC):
    """Answers prompts. Batched so adapters can pipeline or batch model calls."""

    name: str = ""

    @abc.abstractmethod
    def respond(self, requests: Sequence[PolicyRequest]) -> list[str]:
        """One answer text per request, in order. Must not raise for a bad model answer."""

    def close(self) -> None:
        """Releases resources (servers, models)."""


POLICIES: dict[str, Callable[[Any], Policy]] = {}


def register(name: str):
    """Class decorator: registers a policy factory taking the policy config."""

    def deco(cls):
        POLICIES[name] = cls
        cls.name = name
        return cls

    return deco


def make_policy(cfg) -> Policy:
    """The policy named `cfg.name`; the error names the valid choices."""
    import sim2d3d.policies.oracle  # noqa: F401  (registers)

    if cfg.name not in POLICIES:
        raise ValueError(f"policy {cfg.name!r} not one of {tuple(sorted(POLICIES))}")
    return POLICIES[cfg.name](cfg)
