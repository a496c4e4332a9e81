"""The settings of :class:`sim2d3d.rewards.SimReward`: the reward mix and where episodes run.

The reward of an episode that ran is the weighted mean of success (0 / 1), the task's progress
([0, 1]: the record's `progress`, derived from the subgoals, 1 on success else k / (n + 1) for k of
its n subgoals reached; not the task's physical `measure`) and the fraction of its subgoals reached
([0, 1]), so it lies in [0, 1]. An answer the parser
cannot read gets `invalid_reward` (below every episode that ran: garbage ranks lowest), and an
episode the simulator could not finish (its worker crashed or hung past `timeout_s`, or the stage
raised) gets `error_reward` (None: TRL's "not applicable", left out of its sum).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, fields

from sim2d3d.results.fields import FLOAT_MAX, got

BACKENDS = ("local", "ray")
START_METHODS = ("spawn", "forkserver")
MAX_WORKERS = 1024
"""Most simulation workers (local processes, each with a GL context, or Ray tasks in flight)."""


def _finite(name: str, value, *, at_least: float | None = None) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not abs(value) <= FLOAT_MAX:
        raise ValueError(f"SimRewardConfig.{name} must be a finite number, got {got(value)}")  # 10**400: no float
    if at_least is not None and value < at_least:
        raise ValueError(f"SimRewardConfig.{name} must be >= {at_least}, got {value!r}")


def _count(name: str, value, most: int | None = None) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1 or (most is not None and value > most):
        bound = f" and <= {most}" if most is not None else ""
        raise ValueError(f"SimRewardConfig.{name} must be an integer >= 1{bound}, got {got(value)}")


def _path(name: str, value) -> str | None:
    """None, or a non-empty path (str or os.PathLike) as a str."""
    if value is None:
        return None
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str) or not value or "\0" in value:
        raise ValueError(f"SimRewardConfig.{name} must be a path (str) or None, got {value!r}")
    return value


def _choice(name: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"SimRewardConfig.{name}={value!r}; valid: {', '.join(choices)}")


@dataclass(frozen=True)
class SimRewardConfig:
    """Reward mix, failure values, workers, cache and log of a SimReward."""

    success: float = 1.0  # weight of success (0 / 1)
    progress: float = 0.5  # weight of the task's progress in [0, 1] (from its subgoals: EpisodeResult.progress)
    subgoals: float = 0.0  # weight of the fraction of the task's subgoals reached
    invalid_reward: float = -1.0  # an answer the parser cannot read (no physics run)
    error_reward: float | None = 0.0  # a crashed / hung episode (None: not applicable for TRL)
    workers: int = 2  # simulation workers (local processes, or Ray tasks in flight)
    backend: str = "local"  # local | ray
    timeout_s: float = 120.0  # wall clock per episode [s]; beyond it the worker is killed and replaced
    overrides: tuple = ()  # RunConfig `key=value` items for every episode (e.g. "execution.assist=refined")
    reuse_scenes: bool = True  # a worker renders each (scene, seed) once for all its completions
    cache: bool = True  # in-memory cache of episode records
    cache_path: str | None = None  # also on disk (JSONL, read back at start)
    log_dir: str | None = None  # every call's records appended to log_dir/episodes.jsonl (sweep tools read it)
    ray_address: str | None = None  # None: a local Ray instance; "auto": the running cluster
    ray_num_cpus: int | None = None  # CPUs of a local Ray instance (None: all)
    start_method: str = "spawn"  # spawn | forkserver (never fork: GL contexts)
    imports: tuple = ()  # modules every worker imports (custom scenes / policies)
    name: str = "sim_reward"  # the __name__ TRL logs the reward under

    def __post_init__(self):
        for k in ("success", "progress", "subgoals"):
            _finite(k, getattr(self, k), at_least=0.0)
        if self.success + self.progress + self.subgoals <= 0:
            raise ValueError("SimRewardConfig: success, progress and subgoals weights are all 0")
        _finite("invalid_reward", self.invalid_reward)
        if self.error_reward is not None:
            _finite("error_reward", self.error_reward)
        _count("workers", self.workers, MAX_WORKERS)
        if self.ray_num_cpus is not None:
            _count("ray_num_cpus", self.ray_num_cpus)
        if self.ray_address is not None and not isinstance(self.ray_address, str):
            raise ValueError(f"SimRewardConfig.ray_address must be an address (str) or None, got {self.ray_address!r}")
        for k in ("cache_path", "log_dir"):
            object.__setattr__(self, k, _path(k, getattr(self, k)))
        _finite("timeout_s", self.timeout_s)
        if self.timeout_s <= 0:
            raise ValueError(f"SimRewardConfig.timeout_s must be > 0 [s], got {self.timeout_s!r}")
        for k in ("reuse_scenes", "cache"):
            if not isinstance(getattr(self, k), bool):
                raise ValueError(f"SimRewardConfig.{k} must be true or false, got {getattr(self, k)!r}")
        _choice("backend", self.backend, BACKENDS)
        _choice("start_method", self.start_method, START_METHODS)
        for k in ("overrides", "imports"):
            v = getattr(self, k)
            if isinstance(v, str) or not all(isinstance(x, str) for x in v):
                raise ValueError(f"SimRewardConfig.{k} must be a list of strings, got {v!r}")
            object.__setattr__(self, k, tuple(v))
        bad = [o for o in self.overrides if "=" not in o]
        if bad:
            raise ValueError(f"SimRewardConfig.overrides: {bad} not key=value")
        if not (isinstance(self.name, str) and self.name.isidentifier()):
            raise ValueError(f"SimRewardConfig.name must be an identifier (TRL logs it), got {self.name!r}")

    @classmethod
    def from_kwargs(cls, **kw) -> "SimRewardConfig":
        """The config from keyword arguments; an unknown one is an error naming the valid fields."""
        valid = [f.name for f in fields(cls)]
        unknown = sorted(set(kw) - set(valid))
        if unknown:
            raise TypeError(f"SimReward: unknown setting(s) {unknown}; valid: {', '.join(valid)}")
        return cls(**kw)

    def mix(self, success: bool, progress: float, subgoal_fraction: float) -> float:
        """The reward of an episode that ran: weighted mean of its success, progress and subgoals."""
        total = self.success + self.progress + self.subgoals
        value = self.success * float(success) + self.progress * float(progress)
        return (value + self.subgoals * float(subgoal_fraction)) / total
