"""SimReward's episode log: every call's records appended to ``log_dir/episodes.jsonl``.

One line per completion (``EpisodeResult.to_dict()``, as the sweep's store writes them), so the sweep
tools (``sim2d3d.compare``, ``sim2d3d.report``, ``sweep.store.iter_records``) read it. Each line's
key is unique (``scene/seed=N/reward.call=C/reward.row=R``) and its ``run`` holds the reward, the
call and row, whether it came from the cache, and the completion's digest. Lines are whole and
ASCII (:mod:`sim2d3d.rewards.jsonl`); a write that fails (disk full) is logged, the call's rewards
still returned.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Iterable

from sim2d3d.results import EpisodeResult
from sim2d3d.rewards import jsonl
from sim2d3d.sweep.store import EPISODES

log = logging.getLogger("sim2d3d.rewards.sim")


class EpisodeLog:
    """Appends records to `folder`/episodes.jsonl (flushed and fsync'd after each call)."""

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder).expanduser()
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f"SimReward: log_dir={str(self.folder)!r} is a file, not a folder")
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / EPISODES
        if self.path.exists() and not self.path.is_file():
            raise ValueError(f"SimReward: log_dir holds {EPISODES} that is not a file: {str(self.path)!r}")

    def append(self, records: Iterable[EpisodeResult]) -> None:
        try:
            jsonl.append(self.path, [r.to_dict() for r in records], fsync=True)
        except OSError as e:
            log.error("SimReward: episode log %s: cannot append (%s); this call's records are not logged", self.path, e)
