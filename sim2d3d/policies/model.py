"""Shared part of the model adapters (hf, openai): generation settings, response cache, counters."""

from __future__ import annotations

import abc
import logging
from collections import Counter
from typing import Sequence

from sim2d3d.policies.base import Answer, ModelError, Policy, PolicyRequest
from sim2d3d.policies.cache import MODES, ResponseCache, cache_key, default_cache_dir
from sim2d3d.prompts import Prompt

log = logging.getLogger(__name__)


_ON_OFF = {"true": "on", "false": "off", "yes": "on", "no": "off", "1": "on", "0": "off", "on": "on", "off": "off"}
# (`policy.cache=off` arrives as the bool False through OmegaConf's YAML parsing of overrides)


def generation_settings(cfg) -> dict:
    """The generation settings that decide an answer (greedy drops the sampling knobs)."""
    g = {"max_new_tokens": int(cfg.max_new_tokens), "temperature": float(cfg.temperature)}
    if g["max_new_tokens"] < 1:
        raise ValueError(f"policy.max_new_tokens must be >= 1, got {g['max_new_tokens']}")
    if g["temperature"] < 0:
        raise ValueError(f"policy.temperature must be >= 0, got {g['temperature']}")
    if g["temperature"] > 0:
        g.update(top_p=float(cfg.top_p), top_k=int(cfg.top_k), sample_seed=int(cfg.sample_seed))
    return g


class ModelPolicy(Policy):
    """A policy backed by a model: answers come from :meth:`generate`, through the response cache.

    ``stats`` counts ``model_calls`` (prompts sent to the model), ``cache_hits`` and ``errors``.
    """

    def __init__(self, cfg):  # cfg: a config.ModelPolicyConfig (HFConfig, OpenAIConfig)
        self.cfg = cfg
        self.model_id = str(cfg.model)
        if not self.model_id:
            raise ValueError(f"policy={self.name} needs policy.model=<{self.model_hint}>")
        self.generation = generation_settings(cfg)
        self.generation.update(self.extra_generation_settings())
        mode = _ON_OFF.get(str(cfg.cache).lower(), str(cfg.cache))
        if mode not in MODES:
            raise ValueError(f"policy.cache must be one of {MODES}, got {mode!r}")
        on = mode == "on" or (mode == "auto" and self.deterministic)
        self.cache = ResponseCache(cfg.cache_dir or default_cache_dir()) if on else None
        self.stats: Counter = Counter()

    model_hint = "model"

    @property
    def deterministic(self) -> bool:
        return self.generation["temperature"] == 0

    def extra_generation_settings(self) -> dict:
        """Adapter-specific settings that change answers (part of the cache key)."""
        return {}

    def cache_model_id(self) -> str:
        return self.model_id

    @abc.abstractmethod
    def generate(self, prompts: Sequence[Prompt], seeds: Sequence[int]) -> list[Answer]:
        """One answer (or ModelError) per prompt; must not raise."""

    def respond(self, requests: Sequence[PolicyRequest]) -> list[Answer]:
        out: list = [None] * len(requests)
        keys: list = [None] * len(requests)
        todo = []
        for i, req in enumerate(requests):
            if self.cache is not None:
                keys[i] = cache_key(self.name, self.cache_model_id(), req.prompt, self.generation)
                hit = self.cache.get(keys[i])
                if hit is not None:
                    out[i] = hit
                    self.stats["cache_hits"] += 1
                    continue
            todo.append(i)
        if todo:
            self.stats["model_calls"] += len(todo)
            try:
                got = self.generate([requests[i].prompt for i in todo], [int(requests[i].seed) for i in todo])
            except Exception as e:  # an adapter bug must not end the run either
                log.exception("policy %s failed", self.name)
                got = [ModelError(type(e).__name__, str(e)[:500])] * len(todo)
            for i, ans in zip(todo, got):
                out[i] = ans
                if isinstance(ans, ModelError):
                    self.stats["errors"] += 1
                elif self.cache is not None:
                    self.cache.put(keys[i], ans, {"adapter": self.name, "model": self.cache_model_id(),
                                                  "episode": str(requests[i].episode)})
        return out
