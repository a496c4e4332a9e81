"""The sweep's ``imports=[...]``: modules (custom policies / scenes) imported once per process.

Imported by the main process before the plan is made (a plugin policy's fields belong to the base
config) and by every worker before its first episode (:mod:`sim2d3d.sweep.stages`).
"""

from __future__ import annotations

import importlib
from typing import Sequence

_IMPORTED: set[str] = set()


def import_plugins(modules: Sequence[str]) -> None:
    """Imports each of `modules` not imported by this function before (an ImportError propagates)."""
    for m in modules:
        if m not in _IMPORTED:
            importlib.import_module(m)
            _IMPORTED.add(m)
