"""The stack family: put a block (or another stackable library object) on top of a base block. A task
of it is data (scenes/<task>/task.yaml): the fields of `StackConfig`, the pick_place family's with the
relation fixed to `on` and the references read as bases.

Roles: the `item` (the block moved) and the `reference` (the base, standing on the table). It is
pick_place's `on` (same layout, expert, `on` region: the base's top shrunk by `supports.FLAT_MARGIN_M`,
at most `supports.FLAT_MAX_HEIGHT_M` tall) with two changes: any item may go on any base (the item's
footprint centre must lie on the base's top, so a block as wide as its base still stacks), and success
also needs the base still standing (tilted at most `base_upright_deg`, on the table).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.families.pick_place import PickPlaceConfig, PickPlaceTask
from sim2d3d.tasks.base import Episode
from sim2d3d.tasks.contacts import contact_geoms
from sim2d3d.tasks.subgoals import body_geoms


@dataclass(frozen=True)
class StackConfig(PickPlaceConfig):
    """A stack task: pick_place's config with `relations` = ("on",), the bases as `references`, and
    the base's upright band [deg]."""

    instruction: str = "Stack the {item} on the {reference}"
    relations: tuple[str, ...] = ("on",)
    items: tuple[str, ...] = ("block_red",)
    references: tuple[str, ...] = ("block_blue",)
    distractor_objects: tuple[str, ...] = ("banana", "carrot", "apple", "orange", "sponge", "lemon")  # no blocks:
    # the instruction's block stays the only one so called
    base_upright_deg: float = 10.0

    def __post_init__(self):
        if tuple(self.relations) != ("on",):
            raise ValueError(f"relations: a stack task puts the item on its base, relations must be ['on'], "
                             f"got {self.relations}")
        if not 0 < self.base_upright_deg < 90:
            raise ValueError(f"base_upright_deg must be in (0, 90), got {self.base_upright_deg}")
        super().__post_init__()

    def item_fits(self, item: str, reference: str, relation: str) -> bool:
        """Any item stacks on any base: its footprint centre, not its whole footprint, is on the top."""
        return True


class StackTask(PickPlaceTask, config=StackConfig):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "stack"

    def _base_standing(self, episode: Episode) -> tuple[bool, float]:
        """The base upright (within `base_upright_deg`) and touching the table; with its tilt [deg]."""
        m, d = episode.model, episode.data
        R = d.xmat[m.body(self.body("reference")).id].reshape(3, 3)
        tilt = float(np.degrees(np.arccos(np.clip(R[2, 2], -1.0, 1.0))))
        base, table = set(body_geoms(episode, self.body("reference"))), m.geom("table_top").id
        on_table = any((g1 in base and g2 == table) or (g2 in base and g1 == table) for g1, g2 in contact_geoms(d))
        return bool(tilt <= self.config.base_upright_deg and on_table), tilt

    def _placed(self, episode: Episode) -> tuple[bool, dict]:
        """pick_place's `on`, and the base still standing."""
        placed, details = super()._placed(episode)
        standing, tilt = self._base_standing(episode)
        return bool(placed and standing), {**details, "base_standing": standing, "base_tilt_deg": round(tilt, 2)}
