"""What a reference offers an item put `in` or `on` it, read from the library (`sim2d3d.library`).

- a revolved container (a bowl, a plate: `bowl_shape`): the disc of its inside `INSIDE_AT_M` above its
  floor, resting on the floor, up to the rim;
- another container (a basket, a tray: the library's `container`): the inside floor's rectangle;
- a flat support (a coaster, a mat, a low box's top: no container, at most `FLAT_MAX_HEIGHT_M` tall):
  its footprint rectangle shrunk by `FLAT_MARGIN_M`, resting on its top.
`in` needs a container; `on` a plate or tray (a container at most `FLAT_MAX_HEIGHT_M` tall) or a flat support.
"""

from __future__ import annotations

import functools

import numpy as np

from sim2d3d.families.relations import Region
from sim2d3d.library import catalog
from sim2d3d.tasks.library_objects import bowl_shape, foot_box

FLAT_MAX_HEIGHT_M = 0.06
"""The tallest reference an item is put `on` (a plate, a coaster, the tea box's top) [m]."""
FLAT_MARGIN_M = 0.005
"""A flat support's region: its top shrunk by this margin on each side [m]."""


@functools.lru_cache(maxsize=None)
def region_of(obj: str) -> Region:
    """The `in` / `on` region of library object `obj` in its own frame."""
    d = catalog.load(obj)
    top = float(foot_box(obj).height)
    if d.container is not None:
        try:
            shape = bowl_shape(obj)
            return Region(np.zeros(2), np.zeros(2), shape.inner_radius, shape.floor_height, shape.rim_height)
        except ValueError:  # not revolved: the library's inside-floor rectangle
            floor = np.asarray(d.container.floor, float)
            return Region(floor[:2], np.asarray(d.container.half, float), 0.0, float(floor[2]), top)
    box = foot_box(obj)
    return Region(np.asarray(box.centre, float), np.maximum(box.half - FLAT_MARGIN_M, 0.0), 0.0, top, top)


def check_reference(obj: str, relation: str) -> None:
    """ValueError unless library object `obj` can be the reference of `relation` (`in`: a container;
    `on`: a container or flat support at most FLAT_MAX_HEIGHT_M tall; the others: anything)."""
    d = catalog.load(obj)
    if relation == "in" and d.container is None:
        containers = [n for n in catalog.names() if catalog.load(n).container is not None]
        raise ValueError(f"relation 'in' needs a library container ({', '.join(containers)}), got {obj!r}")
    if relation == "on" and foot_box(obj).height > FLAT_MAX_HEIGHT_M:
        raise ValueError(f"relation 'on' needs a support at most {FLAT_MAX_HEIGHT_M} m tall, got {obj!r} "
                         f"({foot_box(obj).height:.3f} m)")
