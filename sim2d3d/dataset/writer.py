"""The final files of a dataset split, written from its staged episodes (one `Writer` per format)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from pathlib import Path
from typing import Iterable

from sim2d3d.dataset.config import DatasetPlan, Episode
from sim2d3d.dataset.staging import Staging


class Writer(ABC):
    """Where an episode's image goes, which episodes the final files already hold, and writing them."""

    def __init__(self, plan: DatasetPlan, staging: Staging):
        self.plan, self.staging = plan, staging
        self.out, self.split = Path(plan.cfg.out), str(plan.cfg.split)

    @abstractmethod
    def image_path(self, ep: Episode) -> Path:
        """Where the episode's PNG is written when it is staged."""

    @abstractmethod
    def written(self) -> set[int]:
        """Indices of the episodes already in final files (a resumed run skips them)."""

    @abstractmethod
    def flush(self, staged: set[int], new: Iterable[int]) -> None:
        """Writes the final files that staging the episodes `new` completed (`staged`: all staged so far)."""

    def columns(self) -> list[str]:
        """The columns of a row of the split's files, as the manifest lists them ([]: a layout of its own)."""
        return []

    @abstractmethod
    def finish(self) -> list[str]:
        """Writes the rest once every episode is staged; the split's files, relative to out."""
