"""Compiled scene models kept for rebuilding the same episode: copies instead of composing and compiling again.

A task's build is deterministic: the same task (name and config), seed and robot give the same MJCF and so
the same compiled model, the robot at home. `ModelCache` keeps, per such key, a copy of the model and the
data `compose` made (taken before the episode runs, so nothing it writes, e.g. a wiped stain cell's alpha,
reaches a later build); a later build of the key gets fresh copies of both, bitwise what compiling again
gives, in a fraction of the time. `Task.build(..., models=cache)` uses it; SimReward's workers do, as they
run many completions of one prompt.
"""

from __future__ import annotations

import copy
from collections import OrderedDict
from typing import Callable, Hashable

import mujoco


def copied(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """An independent copy of `model` and a data of the copy with the contents of `data`."""
    model2 = copy.copy(model)  # mj_copyModel
    data2 = mujoco.MjData(model2)
    mujoco.mj_copyData(data2, model2, data)
    return model2, data2


class ModelCache:
    """(model, data, robot info) as composed by key, the `size` keys used last."""

    def __init__(self, size: int = 16):
        if size < 1:
            raise ValueError(f"ModelCache size must be >= 1, got {size}")
        self.size = size
        self.items: OrderedDict = OrderedDict()
        self.hits = self.misses = 0

    def compose(self, key: Hashable, make: Callable[[], tuple]) -> tuple:
        """`make()` -> (model, data, info) the first time for `key` (a copy kept), copies of that afterwards."""
        kept = self.items.pop(key, None)
        if kept is None:
            self.misses += 1
            model, data, info = make()
            kept = (*copied(model, data), info)
            out = (model, data, info)
        else:
            self.hits += 1
            out = (*copied(kept[0], kept[1]), kept[2])
        self.items[key] = kept
        while len(self.items) > self.size:
            self.items.popitem(last=False)
        return out
