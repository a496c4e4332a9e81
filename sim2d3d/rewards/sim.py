"""SimReward: a TRL reward function that runs every completion in its scene and seed.

    reward = SimReward(workers=2, success=1.0, progress=0.5)
    trainer = GRPOTrainer(..., reward_funcs=[reward, format_reward, path_reward])

TRL calls ``reward(prompts=..., completions=..., scene=[...], seed=[...], preset=[...], ...)`` (the
dataset columns, see :mod:`sim2d3d.rewards.sim_rows`) and gets one float per completion (settings and
the reward mix: :class:`~sim2d3d.rewards.sim_config.SimRewardConfig`). Per completion: the parser
checks it in this process (garbage gets `invalid_reward`, no physics); the cache answers what ran
before; the rest run in parallel on a persistent pool of simulation workers
(:mod:`sim2d3d.rewards.sim_pool`), each the pipeline's episode with the completion as the answer.
Same inputs, same rewards, whatever the worker count or backend. ``close()`` (or ``with``, or exit)
stops the workers. A completion of any shape or text (:mod:`sim2d3d.rewards.text`: a lone surrogate
is scored as U+FFFD) is one row with a reward; only a column that cannot be read fails the call; a
parser that raises on a completion costs that row `error_reward`, like an episode that raises.
"""

from __future__ import annotations

import atexit
import hashlib
import logging
import math
import numbers
import time
from dataclasses import dataclass

from sim2d3d.results import EpisodeResult, Failure
from sim2d3d.results.record import ParseInfo
from sim2d3d.rewards.sim_cache import RecordCache, cache_key
from sim2d3d.rewards.sim_config import SimRewardConfig
from sim2d3d.rewards.sim_job import RewardJob
from sim2d3d.rewards.sim_log import EpisodeLog
from sim2d3d.rewards.sim_pool import EpisodeRunner, JobOutcome, first_line
from sim2d3d.rewards.sim_rows import Row, Settings, parse_failure, rows
from sim2d3d.rewards.trl import completion_text
from sim2d3d.sweep.config import EpisodeSpec, episode_key

log = logging.getLogger("sim2d3d.rewards.sim")


@dataclass
class SimRewardStats:
    """Counters over the reward's life (the benchmark and the tests read them)."""

    calls: int = 0
    completions: int = 0
    episodes_run: int = 0  # physics calls: episodes handed to a worker
    cache_hits: int = 0
    cache_skipped: int = 0  # lines of the disk cache that were not a usable entry (read at start)
    invalid: int = 0  # rejected by the parser, no physics
    errors: int = 0  # crashed / hung / raising episodes (error_reward)
    sim_wait_s: float = 0.0  # wall time the caller waited on the simulator [s]
    total_s: float = 0.0  # wall time inside __call__ [s]


class _Item:
    """One completion on its way: its row, settings, cache key, and (once known) its record."""

    def __init__(self, row: Row, settings, key: str):
        self.row, self.settings, self.key = row, settings, key
        self.record: EpisodeResult | None = None
        self.cached = False

    def spec(self) -> EpisodeSpec:
        r = self.row
        swept = (("reward.completion", self.key[:12]),)
        items = self.settings.overrides + (f"seed={r.seed}",)
        return EpisodeSpec(episode_key(r.scene, r.seed, swept), r.scene, r.seed, items, swept)

    def job(self, reuse_scene: bool) -> RewardJob:
        return RewardJob(self.spec(), self.settings.settings_hash, self.row.text, self.row.asks, self.key, reuse_scene)


def unparsed(record: EpisodeResult) -> bool:
    """The answer did not parse (an `invalid_output` the skill found, e.g. a box on nothing, did)."""
    return record.failure == Failure.INVALID_OUTPUT and (record.parse is None or record.parse.failure != "none")


class SimReward:
    """`reward(prompts, completions, **columns) -> list[float]`, simulation-verified (see module doc)."""

    def __init__(self, config: SimRewardConfig | None = None, *, start: bool = True, **settings):
        if config is not None and settings:
            raise TypeError("SimReward: give a SimRewardConfig or keyword settings, not both")
        self.config = config if config is not None else SimRewardConfig.from_kwargs(**settings)
        self.__name__ = self.config.name
        self.stats = SimRewardStats()
        self._settings = Settings(self.config.overrides)
        self._cache = RecordCache(self.config.cache_path) if self.config.cache else None
        self.stats.cache_skipped = self._cache.skipped if self._cache is not None else 0
        self._log = EpisodeLog(self.config.log_dir) if self.config.log_dir else None
        self._runner = EpisodeRunner(self.config)
        self._closed = False
        atexit.register(self.close)
        if start:
            self._runner.start()

    def __call__(self, prompts=None, completions=None, **kwargs) -> list:
        if completions is None:
            raise TypeError("SimReward needs completions (TRL passes completions=[...])")
        t0 = time.perf_counter()
        if self._closed:
            raise RuntimeError("SimReward is closed")
        items = [self._item(r) for r in rows(completions, kwargs, completion_text)]
        self._run(items)
        rewards = [self.reward_of(it.record) for it in items]
        st = self.stats
        st.calls += 1
        st.completions += len(items)
        if self._log is not None:
            self._log.append(self._logged(it, i, r) for i, (it, r) in enumerate(zip(items, rewards)))
        st.total_s += time.perf_counter() - t0
        return rewards

    def _item(self, row: Row) -> _Item:
        st = self._settings.get(row.scene, row.preset, row.overrides)
        text = row.text if isinstance(row.text, str) else ""
        item = _Item(row, st, cache_key(row.scene, row.seed, row.preset, row.asks, text, st.settings_hash))
        try:
            why = parse_failure(row.text, row.preset, row.asks, st)
        except Exception as e:  # noqa: BLE001 - the parser raised on this text: this row's error, not the batch's
            self.stats.errors += 1
            log.warning("SimReward: the parser raised on a completion for %s/%d (asks=%s): %s: %s; it gets the error "
                        "reward", row.scene, row.seed, row.asks, type(e).__name__, first_line(e))
            item.record = EpisodeResult(row.scene, row.seed, failure=Failure.ERROR, answers=(row.text,),
                                        failure_detail=f"parse raised {type(e).__name__}: {first_line(e)}",
                                        key=item.spec().key, config_hash=st.settings_hash)
            return item
        if why is not None:
            self.stats.invalid += 1
            item.record = EpisodeResult(row.scene, row.seed, failure=Failure.INVALID_OUTPUT, failure_detail=why,
                                        answers=(row.text,), parse=ParseInfo(why, (why,)), key=item.spec().key,
                                        config_hash=st.settings_hash)
        return item

    def _run(self, items: list[_Item]) -> None:
        todo: dict[str, _Item] = {}
        waiting = [it for it in items if it.record is None]
        for it in waiting:
            hit = self._cache.get(it.key) if self._cache is not None else None
            if hit is not None and (hit.scene, hit.seed, hit.config_hash) == (it.row.scene, it.row.seed,
                                                                             it.settings.settings_hash):
                it.record, it.cached = hit, True
                self.stats.cache_hits += 1
            else:
                todo.setdefault(it.key, it)
        if todo:
            t0 = time.perf_counter()
            before = self._runner.submitted
            outcomes = self._runner.run([it.job(self.config.reuse_scenes) for it in todo.values()])
            self.stats.episodes_run += self._runner.submitted - before
            self.stats.sim_wait_s += time.perf_counter() - t0
            for key, it in todo.items():
                self._finish(it, outcomes[key])
        for it in waiting:
            if it.record is None:  # a duplicate in this batch: the first one's record
                it.record = todo[it.key].record

    def _finish(self, it: _Item, out: JobOutcome) -> None:
        if out.record is not None:
            it.record = out.record
            if out.record.failure != Failure.ERROR:
                if self._cache is not None:
                    self._cache.put(it.key, out.record)
                return
            self.stats.errors += 1  # the stage raised: not cached (tried again), error_reward
            log.warning("SimReward: episode %s/%d (asks=%s) raised: %s; it gets the error reward", it.row.scene,
                        it.row.seed, it.row.asks, first_line(out.record.failure_detail))
            return
        self.stats.errors += 1
        lost = "hung" if out.kind == "timeout" else "died"
        failure = Failure.TIMEOUT if out.kind == "timeout" else Failure.ERROR
        it.record = EpisodeResult(it.row.scene, it.row.seed, failure=failure, failure_detail=out.message,
                                  answers=(it.row.text,), key=it.spec().key, config_hash=it.settings.settings_hash,
                                  run={"lost": lost, "worker": out.worker})

    def reward_of(self, record: EpisodeResult):
        """The reward of one episode record (see SimRewardConfig for the mix and the failure values)."""
        cfg = self.config
        if record.run.get("lost") or record.failure in (Failure.ERROR, Failure.MODEL_ERROR):
            return cfg.error_reward
        if unparsed(record):
            return cfg.invalid_reward
        progress = float(record.progress) if isinstance(record.progress, numbers.Real) else math.nan
        progress = progress if math.isfinite(progress) else 0.0
        reached = list(record.subgoals.values())
        fraction = sum(bool(v) for v in reached) / len(reached) if reached else 0.0
        return cfg.mix(bool(record.success), min(max(progress, 0.0), 1.0), fraction)

    def _logged(self, it: _Item, i: int, reward) -> EpisodeResult:
        r = it.row
        key = episode_key(r.scene, r.seed, (("reward.call", self.stats.calls), ("reward.row", i)))
        digest = hashlib.sha256((r.text or "").encode("utf-8")).hexdigest()[:16]
        run = {**it.record.run, "reward": reward, "reward_call": self.stats.calls, "reward_row": i,
               "cached": it.cached, "completion_sha": digest, "preset": r.preset, "asks": r.asks}
        return it.record.replace(key=key, run=run)

    def close(self) -> None:
        """Stops the workers (idempotent; also at exit)."""
        if self._closed:
            return
        self._closed = True
        self._runner.close()
        try:
            atexit.unregister(self.close)
        except Exception:  # noqa: BLE001
            pass

    def __enter__(self) -> "SimReward":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        c = self.config
        return f"SimReward(name={c.name!r}, backend={c.backend!r}, workers={c.workers})"
