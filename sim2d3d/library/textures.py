"""Procedural textures generated in numpy: wood, plaster, floor tiles, fabric, ceramic, brushed metal,
cardboard with a printed label. Bit-for-bit deterministic for the same arguments, tileable (a texture
repeats on a surface without seams), no image files.

    rgb = make_texture("wood", seed=3, size=512, planks=5)   # (512, 512, 3) uint8
    material = add_texture(spec, "table_wood", "wood", seed=3, texrepeat=(2, 1), specular=0.3)

Grain, weave and streaks run along the image's x axis (its columns, MuJoCo's texture u).
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import cv2
import numpy as np

from sim2d3d.library.noise import fbm, shade, value_noise

MIN_SIZE, MAX_SIZE = 16, 2048
"""Bounds of `size` [px]: the texture is size x size."""

MAX_SEED = 2**63 - 1
MAX_LABEL = 32
"""Longest printed label [characters]."""


class Param(NamedTuple):
    """One texture parameter: its default and its type ("rgb", "int", "float", "bool", "str") with bounds."""

    default: Any
    type: str
    lo: float = 0.0
    hi: float = 1.0


_P = Param
PARAMS: dict[str, dict[str, Param]] = {
    "wood": {
        "color": _P((0.66, 0.45, 0.26), "rgb"),  # earlywood
        "dark": _P((0.40, 0.23, 0.11), "rgb"),  # latewood rings and seams
        "planks": _P(4, "int", 1, 32),  # boards across the image
        "rings": _P(7.0, "float", 0.5, 64.0),  # growth rings across one board
        "distortion": _P(1.0, "float", 0.0, 4.0),  # how much noise bends the rings
        "joints": _P(True, "bool"),  # butt joints along the boards (a floor); False: full-length boards
        "seam": _P(0.45, "float", 0.0, 1.0),  # how much darker than `dark` the seams are (0: as dark)
    },
    "plaster": {
        "color": _P((0.86, 0.84, 0.80), "rgb"),
        "roughness": _P(1.0, "float", 0.0, 4.0),
    },
    "floor_tiles": {
        "color": _P((0.80, 0.78, 0.74), "rgb"),
        "grout": _P((0.50, 0.49, 0.46), "rgb"),
        "tiles": _P(4, "int", 1, 64),  # tiles along each side
        "grout_width": _P(0.04, "float", 0.0, 0.4),  # fraction of a tile
        "variation": _P(0.05, "float", 0.0, 0.5),  # per-tile brightness spread
    },
    "fabric": {
        "color": _P((0.70, 0.22, 0.20), "rgb"),  # warp
        "weft": _P((0.85, 0.80, 0.72), "rgb"),
        "threads": _P(48, "int", 2, 512),  # threads along each side (even: tileable)
    },
    "ceramic": {
        "color": _P((0.93, 0.92, 0.88), "rgb"),
        "speckle": _P(0.0, "float", 0.0, 1.0),  # density of dark iron speckles
    },
    "brushed_metal": {
        "color": _P((0.72, 0.73, 0.75), "rgb"),
        "streaks": _P(1.0, "float", 0.0, 4.0),
    },
    "cardboard": {
        "color": _P((0.66, 0.50, 0.33), "rgb"),  # kraft
        "band": _P((0.12, 0.33, 0.75), "rgb"),  # the label's band
        "ink": _P((0.97, 0.97, 0.95), "rgb"),  # its printed text
        "label": _P("SIM2D3D", "str", 0, MAX_LABEL),
    },
}
TEXTURE_KINDS: tuple[str, ...] = tuple(PARAMS)
"""The valid `kind=` names."""


def _check_int(name: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an int, got {type(value).__name__}")
    if not lo <= value <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {int(value) if abs(value) < 10**12 else '(huge)'}")
    return int(value)


def _check(kind: str, key: str, spec: Param, value: Any) -> Any:
    """The validated value of one parameter; ValueError naming it and its bounds otherwise."""
    name = f"{kind}.{key}"
    if spec.type == "int":
        return _check_int(name, value, int(spec.lo), int(spec.hi))
    if spec.type == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ValueError(f"{name} must be a number, got {type(value).__name__}")
        v = float(value)
        if not (math.isfinite(v) and spec.lo <= v <= spec.hi):
            raise ValueError(f"{name} must be in [{spec.lo}, {spec.hi}], got {v}")
        return v
    if spec.type == "bool":
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"{name} must be true or false, got {type(value).__name__}")
        return bool(value)
    if spec.type == "str":
        if not isinstance(value, str):
            raise ValueError(f"{name} must be a string, got {type(value).__name__}")
        if len(value) > spec.hi or not all(" " <= c <= "~" for c in value):
            raise ValueError(f"{name} must be at most {int(spec.hi)} printable ASCII characters")
        return value
    try:
        rgb = tuple(float(c) for c in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 numbers in [0, 1] (r, g, b)") from None
    if len(rgb) != 3 or not all(math.isfinite(c) and 0.0 <= c <= 1.0 for c in rgb):
        raise ValueError(f"{name} must be 3 numbers in [0, 1] (r, g, b)")
    return rgb


def texture_params(kind: str, **params: Any) -> dict[str, Any]:
    """The full validated parameter set of `kind` (defaults filled in); ValueError names valid choices."""
    if not isinstance(kind, str) or kind not in PARAMS:
        raise ValueError(f"texture kind {kind!r} not one of {TEXTURE_KINDS}")
    valid = PARAMS[kind]
    unknown = sorted(set(params) - set(valid))
    if unknown:
        raise ValueError(f"unknown {kind} parameter(s) {unknown}; valid: {tuple(valid)}")
    return {k: _check(kind, k, p, params.get(k, p.default)) for k, p in valid.items()}


def make_texture(kind: str, seed: int = 0, size: int = 256, **params: Any) -> np.ndarray:
    """(size, size, 3) uint8 RGB texture of `kind` (TEXTURE_KINDS), the same bytes for the same args."""
    return _kept_texture(kind, seed, size, **params).copy()


def _kept_texture(kind: str, seed: int, size: int, **params: Any) -> np.ndarray:
    """`make_texture`'s texture as this process keeps it (read-only, not copied)."""
    p = texture_params(kind, **params)
    seed = _check_int("seed", seed, 0, MAX_SEED)
    size = _check_int("size", size, MIN_SIZE, MAX_SIZE)
    key = tuple((k, p[k]) for k in sorted(p))
    return _cached(kind, seed, size, key)


TEXTURE_CACHE_SIZE = 128
"""Textures a process keeps (0.2 MB at 256 px, 0.8 MB at 512 px each). The studio look and the library's
objects use ~75 different ones over 30 seeds of the ten scenes (colours vary per seed); 32 thrashed: 7 of
10 builds regenerated one (50-200 ms each)."""


@functools.lru_cache(maxsize=TEXTURE_CACHE_SIZE)
def _cached(kind: str, seed: int, size: int, key: tuple) -> np.ndarray:
    rng = np.random.default_rng(np.random.SeedSequence([seed, TEXTURE_KINDS.index(kind)]))
    rgb = _MAKERS[kind](rng, size, **dict(key))
    out = np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)
    out.flags.writeable = False
    return out


MATERIAL_DEFAULTS: dict[str, Any] = {
    "texrepeat": (1.0, 1.0),  # texture repeats per unit (texuniform) or per face
    "texuniform": False,
    "specular": 0.3,
    "shininess": 0.3,
    "reflectance": 0.0,
    "rgba": (1.0, 1.0, 1.0, 1.0),  # multiplies the texture
}
"""The material keywords `add_texture` takes, with their defaults."""


def _material_fields(**material: Any) -> dict[str, Any]:
    """Validated material fields (MATERIAL_DEFAULTS filled in); ValueError naming the bad one."""
    out = {}
    for key, default in MATERIAL_DEFAULTS.items():
        value = material.get(key, default)
        if key == "texuniform":
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"texuniform must be a bool, got {type(value).__name__}")
            out[key] = bool(value)
            continue
        n = {"texrepeat": 2, "rgba": 4}.get(key, 1)
        try:
            vals = [float(v) for v in (value if n > 1 else [value])]
            if any(isinstance(v, (bool, str)) for v in (value if n > 1 else [value])):
                raise TypeError
        except (TypeError, ValueError):
            vals = []
        lo, hi = (1e-6, 1e6) if key == "texrepeat" else (0.0, 1.0)
        if len(vals) != n or not all(math.isfinite(v) and lo <= v <= hi for v in vals):
            raise ValueError(f"{key} must be {n} number(s) in [{lo:g}, {hi:g}]")
        out[key] = vals if n > 1 else vals[0]
    return out


def add_texture(spec, name: str, kind: str, seed: int = 0, size: int = 256, **params: Any) -> str:
    """Add a 2D texture `name` of `kind` and a material `name` that uses it to an mujoco.MjSpec; return
    the material's name. `params` are the kind's (PARAMS[kind]) and the material's (MATERIAL_DEFAULTS)."""
    import mujoco

    if not isinstance(name, str) or not name:
        raise ValueError("texture name must be a non-empty string")
    if spec.texture(name) is not None or spec.material(name) is not None:
        raise ValueError(f"the spec already has a texture or material named {name!r}")
    material = {k: params.pop(k) for k in list(params) if k in MATERIAL_DEFAULTS}
    fields = _material_fields(**material)
    rgb = _kept_texture(kind, seed, size, **params)  # its bytes copied once, into the spec
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=rgb.shape[1],
                           height=rgb.shape[0], nchannel=3)
    tex.data = rgb.tobytes()
    mat = spec.add_material(name=name)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name
    for key, value in fields.items():
        setattr(mat, key, value)
    return name


def _mix(a: tuple, b: tuple, t: np.ndarray) -> np.ndarray:
    """(H, W, 3) colour a where t=0 to b where t=1."""
    a3, b3 = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return a3 + (b3 - a3) * t[..., None]


def _wood(rng, s, color, dark, planks, rings, distortion, joints, seam):
    y = (np.arange(s, dtype=np.float64) + 0.5)[:, None] * planks / s
    x = (np.arange(s, dtype=np.float64) + 0.5)[None, :] / s  # [0, 1) along the grain
    plank = np.floor(y).astype(np.int64) % planks
    across = y - np.floor(y)  # position across the board
    # two butt joints per plank split it into two boards (one wraps around the tile edge)
    j0 = rng.random(planks)
    j1 = (j0 + 0.35 + 0.3 * rng.random(planks)) % 1.0  # boards at least 0.35 of the tile long
    j0, j1 = j0[plank], j1[plank]
    inside = np.where(j0 < j1, (x >= j0) & (x < j1), (x >= j0) | (x < j1))
    board = (np.where(inside, 0, 1) if joints else np.zeros_like(x, dtype=np.int64)) + 2 * plank
    phase = rng.random(2 * planks)[board]
    tone = (rng.random(2 * planks) - 0.5)[board] * 0.14
    arch = (0.08 + 0.3 * rng.random(2 * planks))[board]
    arch_phase = rng.random(2 * planks)[board]
    bend = fbm(rng, (s, s), (2 * planks, 3), octaves=3) - 0.5
    r = rings * (across + arch * np.cos(np.pi * (x + arch_phase)) ** 2) + phase * rings
    r = r + distortion * 1.5 * bend
    f = r - np.floor(r)
    late = f**4  # earlywood ramps into a thin dark latewood ring
    fibre = value_noise(rng, (s, s), (max(4, s // 3), 6))
    t = np.clip(0.62 * late + 0.28 * fibre + 0.1 * fbm(rng, (s, s), (8, 2), octaves=3), 0.0, 1.0)
    rgb = _mix(color, dark, t) * (1.0 + tone)[..., None]
    seam_px = max(1.0, s / 320.0)
    py = (np.arange(s, dtype=np.float64) + 0.5)[:, None] - np.round(np.floor(y) * s / planks)
    line = py < seam_px
    if joints:
        line = line | (np.abs(x - j0) * s < seam_px * 0.5) | (np.abs(x - j1) * s < seam_px * 0.5)
    rgb = np.where(line[..., None], np.asarray(dark) * (1.0 - seam), rgb)
    return rgb


def _plaster(rng, s, color, roughness):
    mottle = fbm(rng, (s, s), (3, 3), octaves=4) - 0.5
    relief = fbm(rng, (s, s), (24, 24), octaves=3)
    light = shade(relief, 0.004 * roughness) * (1.0 + 0.07 * mottle)
    grain = 1.0 + 0.012 * roughness * rng.standard_normal((s, s))
    return np.asarray(color) * (light * grain)[..., None]


def _floor_tiles(rng, s, color, grout, tiles, grout_width, variation):
    idx = (np.arange(s, dtype=np.float64) + 0.5) * tiles / s
    cell, frac = np.floor(idx).astype(np.int64), idx - np.floor(idx)
    half = grout_width / 2.0
    line = (frac < half) | (frac >= 1 - half)  # grout centred on every tile boundary
    is_grout = line[:, None] | line[None, :]
    tone = 1.0 + variation * (2.0 * rng.random((tiles, tiles)) - 1.0)
    tint = 0.015 * (rng.random((tiles, tiles, 3)) - 0.5)
    body = fbm(rng, (s, s), (4 * tiles, 4 * tiles), octaves=3) - 0.5
    edge = np.minimum(np.minimum(frac, 1 - frac)[:, None], np.minimum(frac, 1 - frac)[None, :])
    bevel = 1.0 - 0.08 * np.exp(-np.maximum(edge - half, 0.0) / 0.03)  # tile rims a shade darker
    tile_rgb = (np.asarray(color) + tint[cell[:, None], cell[None, :]]) * (
        tone[cell[:, None], cell[None, :]] * (1.0 + 0.05 * body) * bevel
    )[..., None]
    grout_rgb = np.asarray(grout) * (1.0 + 0.08 * (value_noise(rng, (s, s), (s // 4, s // 4)) - 0.5))[..., None]
    return np.where(is_grout[..., None], grout_rgb, tile_rgb)


def _fabric(rng, s, color, weft, threads):
    u = (np.arange(s, dtype=np.float64) + 0.5) * threads / s
    i, fu = np.floor(u).astype(np.int64), u - np.floor(u)
    warp_up = ((i[:, None] + i[None, :]) % 2) == 0  # plain weave: warp over, weft over, alternating
    round_x = np.sin(np.pi * fu)  # a thread's round section
    warp_tone = 1.0 + 0.08 * (rng.random(threads) - 0.5)
    weft_tone = 1.0 + 0.08 * (rng.random(threads) - 0.5)
    # warp threads run along x (rows of the image), weft along y
    warp_l = (0.55 + 0.45 * round_x[:, None] * (0.75 + 0.25 * round_x[None, :])) * warp_tone[i][:, None]
    weft_l = (0.55 + 0.45 * round_x[None, :] * (0.75 + 0.25 * round_x[:, None])) * weft_tone[i][None, :]
    fuzz = 1.0 + 0.06 * (value_noise(rng, (s, s), (s // 2, s // 2)) - 0.5)
    rgb = np.where(warp_up[..., None], np.asarray(color) * warp_l[..., None], np.asarray(weft) * weft_l[..., None])
    return rgb * fuzz[..., None]


def _ceramic(rng, s, color, speckle):
    pool = fbm(rng, (s, s), (2, 2), octaves=3) - 0.5
    rgb = np.asarray(color) * (1.0 + 0.05 * pool + 0.004 * rng.standard_normal((s, s)))[..., None]
    n = int(round(speckle * s * s / 300.0))
    if n:
        pts = np.rint(rng.random((n, 2)) * s * 16).astype(np.int64)
        radius = np.maximum(1, np.rint((0.4 + rng.random(n)) * s / 256.0 * 16)).astype(np.int64)

        def draw(mask):
            for (px, py), rad in zip(pts, radius):
                cv2.circle(mask, (int(px), int(py)), int(rad), 255, -1, cv2.LINE_AA, 4)

        rgb = _stamp(rgb, draw, (0.35, 0.25, 0.17), 0.8)  # iron-brown flecks
    return rgb


def _brushed_metal(rng, s, color, streaks):
    fine = value_noise(rng, (s, s), (max(2, s // 2), 2))
    coarse = value_noise(rng, (s, s), (max(2, s // 16), 1))
    sheen = fbm(rng, (s, s), (2, 2), octaves=2) - 0.5
    light = 1.0 + streaks * (0.09 * (fine - 0.5) + 0.06 * (coarse - 0.5)) + 0.08 * sheen
    return np.asarray(color) * light[..., None]


def _cardboard(rng, s, color, band, ink, label):
    fibres = value_noise(rng, (s, s), (max(2, s // 2), max(2, s // 24)))
    mottle = fbm(rng, (s, s), (4, 4), octaves=4) - 0.5
    rgb = np.asarray(color) * (1.0 + 0.10 * mottle + 0.06 * (fibres - 0.5))[..., None]
    top, bot = int(round(0.34 * s)), int(round(0.66 * s))
    rgb[top:bot] = np.asarray(band) * (1.0 + 0.03 * mottle[top:bot])[..., None]
    line = max(1, s // 128)
    rgb[top + 2 * line : top + 3 * line] = ink
    rgb[bot - 3 * line : bot - 2 * line] = ink
    mid, r = (top + bot) // 2, int((bot - top) * 0.3)
    rgb = _stamp(rgb, lambda m: cv2.circle(m, (int(0.12 * s), mid), r, 255, -1, cv2.LINE_AA), ink)
    rgb = _stamp(rgb, lambda m: cv2.circle(m, (int(0.12 * s), mid), r // 2, 255, -1, cv2.LINE_AA), band)
    if label:
        font, thick = cv2.FONT_HERSHEY_DUPLEX, max(1, s // 128)
        (tw, th), _ = cv2.getTextSize(label, font, 1.0, thick)
        scale = min(0.66 * s / tw, 0.45 * (bot - top) / th)
        (tw, th), _ = cv2.getTextSize(label, font, scale, thick)
        org = (int(0.6 * s - tw / 2), int(mid + th / 2))
        rgb = _stamp(rgb, lambda m: cv2.putText(m, label, org, font, scale, 255, thick, cv2.LINE_AA), ink)
    # a printed barcode on the kraft below the band
    bars = rng.integers(1, 4, size=24) * max(1, s // 256)
    x0, y0, y1 = int(0.62 * s), int(0.74 * s), int(0.86 * s)
    for k, w in enumerate(bars):
        if k % 2 == 0 and x0 + w < s:
            rgb[y0:y1, x0 : x0 + w] = 0.08
        x0 += int(w)
    return rgb


def _stamp(rgb: np.ndarray, draw, color: tuple, opacity: float = 1.0) -> np.ndarray:
    """rgb with `color` blended where `draw(mask)` paints an antialiased uint8 (H, W) mask with cv2."""
    mask = np.zeros(rgb.shape[:2], np.uint8)
    draw(mask)
    a = (mask.astype(np.float64) * (opacity / 255.0))[..., None]
    return rgb * (1.0 - a) + np.asarray(color, np.float64) * a


_MAKERS = {
    "wood": _wood,
    "plaster": _plaster,
    "floor_tiles": _floor_tiles,
    "fabric": _fabric,
    "ceramic": _ceramic,
    "brushed_metal": _brushed_metal,
    "cardboard": _cardboard,
}
assert tuple(_MAKERS) == TEXTURE_KINDS
