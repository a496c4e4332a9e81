"""Episode stages, run in worker processes (local pool or Ray tasks); all results are picklable.

- :func:`run_full`: the whole episode in the worker; its policy answers there (the oracle needs
  the ground truth, which only the simulation has).
- :func:`run_prompts` (phase A): builds the scene and renders the prompts; returns them (image +
  messages) and the ground truth, so the main process can get answers with many requests in flight
  or batched.
- :func:`run_with_answers` (phase B): rebuilds the episode deterministically and runs it with the
  given answer texts (via :class:`GivenAnswers`); the prompt image is checked against phase A's.

Exceptions never escape as anything but a categorised record: a policy exception is
`model_error`, anything else `error` (with the traceback in `failure_detail`).
"""

from __future__ import annotations

import hashlib
import tempfile
import time
import traceback
from typing import Any, Sequence

from sim2d3d.sweep.config import VOLATILE_RUN_KEYS, EpisodeSpec

_POLICIES: dict[str, Any] = {}
_IMPORTED: set[str] = set()


def import_plugins(modules: Sequence[str]) -> None:
    import importlib

    for m in modules:
        if m not in _IMPORTED:
            importlib.import_module(m)
            _IMPORTED.add(m)


def warm_up() -> None:
    """Imports the pipeline and creates this process's GL context (once)."""
    import sim2d3d.pipeline  # noqa: F401
    from sim2d3d.render.renderer import get_gl_context

    try:
        get_gl_context()
    except Exception:  # noqa: BLE001 - reported by the first episode as a categorised error
        pass


def image_digest(image) -> str:
    import numpy as np

    a = np.ascontiguousarray(image)
    return hashlib.sha1(a.tobytes() + str(a.shape).encode()).hexdigest()


class PolicyFailed(Exception):
    """The policy raised: the episode is a `model_error`."""


class _Guarded:
    """The policy, with its exceptions turned into PolicyFailed (other attributes pass through)."""

    def __init__(self, policy):
        self.policy = policy

    def __getattr__(self, name):  # parse_options and the like
        return getattr(self.policy, name)

    def respond(self, requests):
        try:
            return self.policy.respond(requests)
        except Exception as e:  # noqa: BLE001
            raise PolicyFailed(f"{type(e).__name__}: {e}") from e


class GivenAnswers:
    """A policy that returns answers obtained elsewhere (phase B), checking the prompt images."""

    name = "given"

    def __init__(self, answers: Sequence[Any], digests: Sequence[str] | None = None, parse_options: dict | None = None):
        self.answers = list(answers)  # texts (or the adapters' ModelError objects)
        self.digests = None if digests is None else list(digests)
        self.parse_options = dict(parse_options or {})  # the answering policy's, for Preset.parse

    def respond(self, requests):
        if len(requests) != len(self.answers):
            raise RuntimeError(f"phase B asked {len(requests)} prompts, phase A gave {len(self.answers)} answers")
        if self.digests is not None:
            got = [image_digest(r.prompt.image) for r in requests]
            if got != self.digests:
                raise RuntimeError("prompt image differs between phase A and phase B (non-deterministic scene?)")
        return list(self.answers)

    def close(self):
        pass


def _cpu() -> float:
    import os

    t = os.times()
    return t.user + t.system


def _load(spec: EpisodeSpec):
    from sim2d3d.config import load_config, to_dict

    cfg = load_config(list(spec.overrides))
    cfg_dict = to_dict(cfg)
    for k in VOLATILE_RUN_KEYS:
        cfg_dict.pop(k, None)
    return cfg, cfg_dict


def _policy_for(cfg):
    import json

    from omegaconf import OmegaConf

    from sim2d3d.policies import make_policy

    pkey = json.dumps(OmegaConf.to_container(cfg.policy, resolve=True), sort_keys=True)
    if pkey not in _POLICIES:
        _POLICIES[pkey] = make_policy(cfg.policy)
    return _POLICIES[pkey]


def failure_record(spec: EpisodeSpec, failure: str, detail: str, config: dict | None = None,
                   instruction: str | None = None, image_size=None, ground_truth=None) -> dict:
    """A result record (same keys as pipeline's) for an episode that produced none."""
    return {
        "scene": spec.scene,
        "seed": int(spec.seed),
        "instruction": instruction,
        "attributes": {},
        "success": False,
        "progress": 0.0,
        "failure": failure,
        "failure_detail": detail,
        "metrics": {},
        "tracking_error_mean_m": None,
        "tracking_error_max_m": None,
        "ik_converged_fraction": None,
        "parse": None,
        "lift_flags": [],
        "skill_flags": [],
        "answers": [],
        "ground_truth": ground_truth,
        "prediction": None,
        "outcome": {},
        "execution": None,
        "image_size": image_size,
        "versions": {},
        "config": config or {},
        "timings_s": {},
    }


def finish_record(spec: EpisodeSpec, record: dict, config_hash: str) -> dict:
    """Adds the sweep's fields: key, swept values, base config hash (volatile ones go under `run`)."""
    out = {"key": spec.key, "sweep": {k: v for k, v in spec.swept}, "config_hash": config_hash}
    out.update(record)
    out.setdefault("run", {})
    return out


def _sample_files(output) -> dict[str, bytes]:
    from sim2d3d.report.result import write_episode

    with tempfile.TemporaryDirectory(prefix="sim2d3d-sample-") as d:
        paths = write_episode(d, output)
        return {p.name: p.read_bytes() for p in paths.values()}


def _episode(spec: EpisodeSpec, config_hash: str, policy_factory) -> dict:
    from sim2d3d.pipeline import run_episode

    t0, c0 = time.perf_counter(), _cpu()
    cfg, cfg_dict = _load(spec)
    files = {}
    try:
        output = run_episode(cfg, policy=policy_factory(cfg), config_dict=cfg_dict)
        record = output.result
        if spec.sample:
            files = _sample_files(output)
    except PolicyFailed as e:
        record = failure_record(spec, "model_error", str(e), cfg_dict)
    except Exception as e:  # noqa: BLE001 - a bad episode never stops a sweep
        record = failure_record(spec, "error", f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=8)}", cfg_dict)
    record = finish_record(spec, record, config_hash)
    record["run"]["worker_s"] = round(time.perf_counter() - t0, 4)
    record["run"]["cpu_s"] = round(_cpu() - c0, 4)
    return {"record": record, "files": files}


def run_full(spec: EpisodeSpec, config_hash: str) -> dict:
    """Phase A + policy + phase B in this process (the policy is built here, once per config)."""
    return _episode(spec, config_hash, lambda cfg: _Guarded(_policy_for(cfg)))


def run_with_answers(spec: EpisodeSpec, config_hash: str, answers: Sequence[Any], digests: Sequence[str],
                     parse_options: dict | None = None) -> dict:
    """Phase B: the episode with answers obtained by the main process (and that policy's parse options)."""
    return _episode(spec, config_hash, lambda cfg: GivenAnswers(answers, digests, parse_options))


def run_prompts(spec: EpisodeSpec, config_hash: str) -> dict:
    """Phase A: the prompts (and ground truth) of the episode, or a failure record."""
    t0 = time.perf_counter()
    cfg, cfg_dict = _load(spec)
    try:
        from sim2d3d.pipeline import prepare

        W, H = int(cfg.render.width), int(cfg.render.height)
        prep = prepare(cfg)
        prep.renderer.close()
        prompts, gt, ep = prep.prompts, prep.ground_truth, prep.episode
    except Exception as e:  # noqa: BLE001
        record = failure_record(spec, "error", f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=8)}", cfg_dict)
        record = finish_record(spec, record, config_hash)
        record["run"]["worker_s"] = round(time.perf_counter() - t0, 4)
        return {"record": record}
    return {
        "prompts": list(prompts),
        "ground_truth": gt,
        "digests": [image_digest(p.image) for p in prompts],
        "instruction": ep.instruction,
        "image_size": [W, H],
        "config": cfg_dict,
        "worker_s": round(time.perf_counter() - t0, 4),
    }


STAGES = {"full": run_full, "prompts": run_prompts, "answers": run_with_answers}


def run_stage(stage: str, args: tuple) -> dict:
    return STAGES[stage](*args)
