"""The contacts of a state as geom-id pairs: what the tasks' contact tests (stain, subgoals, release) read."""

from __future__ import annotations

import mujoco


def contact_geoms(data: mujoco.MjData) -> list[tuple[int, int]]:
    """(geom1, geom2) of every active contact in `data`, in MuJoCo's order (read as whole arrays:
    a loop over `data.contact[k]` costs about a microsecond per contact)."""
    n = data.ncon
    if n == 0:
        return []
    return list(zip(data.contact.geom1[:n].tolist(), data.contact.geom2[:n].tolist()))
