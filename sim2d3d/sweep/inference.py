"""Main-process inference for two-phase episodes: many policy calls in flight, prompts batched.

Episodes whose prompts are ready (phase A done) are queued; a call is made when `batch_size`
prompts are queued (episodes are never split across calls) or when `flush` is asked for (no more
prompts will come soon). Up to `concurrency` calls run at once in a thread pool (an HTTP adapter
should be thread-safe; a local model uses concurrency 1 and a batch size > 1). The policy is built
once per distinct policy config (a swept policy setting gives one policy per value).

The scheduling attributes declared on `Policy` that it honours when the sweep does not set them:
``batch_size`` (prompts per call; the hf adapter's) and ``concurrency`` (calls in flight; the openai
adapter's).
Answers may be texts or the adapters' ``ModelError`` objects (passed on: phase B's pipeline makes
the episode a ``model_error``); a policy that raises makes its episodes ``model_error`` records here.
"""

from __future__ import annotations

import json
import time
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import Any, Callable


class Pending:
    __slots__ = ("job", "requests", "queued_at")

    def __init__(self, job, requests, queued_at):
        self.job, self.requests, self.queued_at = job, requests, queued_at


class InferenceQueue:
    def __init__(self, make_policy: Callable[[Any], Any], batch_size: int = 0, concurrency: int = 0):
        self._make = make_policy
        self._policies: dict[str, Any] = {}
        self._batch_size = int(batch_size)
        self._concurrency = int(concurrency)
        self._queues: dict[str, list[Pending]] = {}
        self._running: dict[Future, tuple[list[Pending], float]] = {}
        self._pool: ThreadPoolExecutor | None = None
        self.max_in_flight_seen = 0
        self.batch_sizes: list[int] = []

    def parse_options(self, policy_cfg) -> dict:
        return dict(getattr(self.policy(policy_cfg)[1], "parse_options", {}) or {})

    def policy(self, policy_cfg) -> tuple[str, Any]:
        from omegaconf import OmegaConf

        pkey = json.dumps(OmegaConf.to_container(policy_cfg, resolve=True), sort_keys=True)
        if pkey not in self._policies:
            self._policies[pkey] = self._make(policy_cfg)
        return pkey, self._policies[pkey]

    @property
    def batch_size(self) -> int:
        if self._batch_size:
            return self._batch_size
        return max([int(getattr(p, "batch_size", 1) or 1) for p in self._policies.values()] or [1])

    @property
    def concurrency(self) -> int:
        if self._concurrency:
            return self._concurrency
        return max([int(getattr(p, "concurrency", 1) or 1)
                    for p in self._policies.values()] or [1])

    def in_flight(self) -> int:
        return len(self._running)

    def queued(self) -> int:
        return sum(len(q) for q in self._queues.values())

    def put(self, job, policy_cfg, requests: list) -> None:
        pkey, _ = self.policy(policy_cfg)
        self._queues.setdefault(pkey, []).append(Pending(job, requests, time.monotonic()))

    def _launch(self, pkey: str, items: list[Pending]) -> None:
        if self._pool is None:
            self._pool = ThreadPoolExecutor(max_workers=self.concurrency, thread_name_prefix="sim2d3d-infer")
        policy = self._policies[pkey]
        requests = [r for it in items for r in it.requests]
        self.batch_sizes.append(len(requests))
        fut = self._pool.submit(policy.respond, requests)
        self._running[fut] = (items, time.monotonic())
        self.max_in_flight_seen = max(self.max_in_flight_seen, len(self._running))

    def dispatch(self, flush: bool = False) -> None:
        """Starts calls while fewer than `concurrency` are running: full batches, or any with `flush`."""
        bs = self.batch_size
        for pkey, q in self._queues.items():
            while q and len(self._running) < self.concurrency:
                n_req, take = 0, 0
                while take < len(q) and (take == 0 or n_req + len(q[take].requests) <= bs):
                    n_req += len(q[take].requests)
                    take += 1
                if n_req < bs and not flush:
                    break
                items, self._queues[pkey] = q[:take], q[take:]
                q = self._queues[pkey]
                self._launch(pkey, items)

    def collect(self, timeout: float = 0.0) -> list[tuple[Any, list | None, str | None, float]]:
        """Finished calls: (job, answers or None, error message or None, seconds), one per episode."""
        if not self._running:
            return []
        done, _ = wait(list(self._running), timeout=timeout, return_when=FIRST_COMPLETED)
        out = []
        for fut in done:
            items, t0 = self._running.pop(fut)
            dt = time.monotonic() - t0
            try:
                answers = list(fut.result())
                if len(answers) != sum(len(it.requests) for it in items):
                    raise RuntimeError(f"policy returned {len(answers)} answers for "
                                       f"{sum(len(it.requests) for it in items)} prompts")
            except Exception as e:  # noqa: BLE001 - a model error is a record, never a stop
                for it in items:
                    out.append((it.job, None, f"{type(e).__name__}: {e}", dt))
                continue
            i = 0
            for it in items:
                out.append((it.job, answers[i : i + len(it.requests)], None, dt))
                i += len(it.requests)
        return out

    def close(self) -> None:
        """Stops the calls and closes the policies (a second call does nothing)."""
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None
        policies, self._policies = list(self._policies.values()), {}
        for p in policies:
            try:
                p.close()
            except Exception:  # noqa: BLE001
                pass
