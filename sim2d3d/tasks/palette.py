"""Named colours for randomized objects: the instruction names the colour the scene shows."""

from __future__ import annotations

import numpy as np

COLORS: dict[str, tuple[float, float, float]] = {
    "yellow": (0.95, 0.82, 0.12),
    "blue": (0.15, 0.35, 0.85),
    "green": (0.2, 0.65, 0.25),
    "red": (0.85, 0.15, 0.12),
    "orange": (0.95, 0.5, 0.1),
    "purple": (0.55, 0.25, 0.7),
    "pink": (0.95, 0.5, 0.7),
    "cyan": (0.1, 0.75, 0.8),
}


def rgba(name: str, alpha: float = 1.0) -> list[float]:
    """RGBA of a palette colour; raises with the valid names on an unknown one."""
    if name not in COLORS:
        raise ValueError(f"colour {name!r} not one of {tuple(COLORS)}")
    return [*COLORS[name], alpha]


def pick(rng: np.random.Generator, names: tuple[str, ...] | None = None, k: int = 1) -> list[str]:
    """k distinct colour names drawn from `names` (default: the whole palette)."""
    pool = list(names or COLORS)
    idx = rng.choice(len(pool), size=k, replace=False)
    return [pool[i] for i in idx]
