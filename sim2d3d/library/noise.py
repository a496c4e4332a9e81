"""Tileable value noise for procedural textures: seeded, float64, bit-for-bit deterministic.

Every field is periodic over the image (its last row/column continues into its first), so a texture made
from it repeats on a surface (`texrepeat`) without visible seams.
"""

from __future__ import annotations

import numpy as np


def _smooth(t: np.ndarray) -> np.ndarray:
    """Quintic fade 6t^5 - 15t^4 + 10t^3: continuous slope and curvature at the lattice points."""
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def value_noise(rng: np.random.Generator, shape: tuple[int, int], cells: tuple[int, int]) -> np.ndarray:
    """(H, W) noise in [0, 1], smooth over a periodic lattice of `cells` = (rows, cols) random values."""
    h, w = shape
    cy, cx = max(1, int(cells[0])), max(1, int(cells[1]))
    lattice = rng.random((cy, cx))
    y = np.arange(h, dtype=np.float64) * (cy / h)
    x = np.arange(w, dtype=np.float64) * (cx / w)
    y0, x0 = np.floor(y).astype(np.int64), np.floor(x).astype(np.int64)
    ty, tx = _smooth(y - y0)[:, None], _smooth(x - x0)[None, :]
    y0, x0 = y0 % cy, x0 % cx
    y1, x1 = (y0 + 1) % cy, (x0 + 1) % cx
    top = lattice[y0][:, x0] * (1.0 - tx) + lattice[y0][:, x1] * tx
    bottom = lattice[y1][:, x0] * (1.0 - tx) + lattice[y1][:, x1] * tx
    return top * (1.0 - ty) + bottom * ty


def fbm(
    rng: np.random.Generator,
    shape: tuple[int, int],
    cells: tuple[int, int],
    octaves: int = 4,
    gain: float = 0.5,
) -> np.ndarray:
    """Fractal sum of `octaves` noise layers, each with twice the cells and `gain` times the amplitude;
    normalised to [0, 1]."""
    total = np.zeros(shape, dtype=np.float64)
    amp, norm = 1.0, 0.0
    for k in range(octaves):
        scale = 2**k
        total += amp * value_noise(rng, shape, (cells[0] * scale, cells[1] * scale))
        norm += amp
        amp *= gain
    return total / norm


def shade(height: np.ndarray, strength: float) -> np.ndarray:
    """Lambert-like brightness factor (mean ~1) of a height field lit from the top left: relief."""
    gy = np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)
    gx = np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)
    return 1.0 - strength * (gx + gy) * height.shape[0] / 4.0
