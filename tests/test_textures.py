"""Procedural textures (sim2d3d.library.textures): deterministic, validated, and each looks like what it names."""

import time

import mujoco
import numpy as np
import pytest

from sim2d3d.library.textures import (
    MATERIAL_DEFAULTS,
    PARAMS,
    TEXTURE_KINDS,
    add_texture,
    make_texture,
    texture_params,
)


def _gray(img):
    return img.astype(np.float64).mean(axis=2)


def _autocorr(g, shift, axis):
    """Correlation of the image with itself moved `shift` px along `axis` (periodic: textures tile)."""
    a = g - g.mean()
    b = np.roll(a, shift, axis=axis)
    return float((a * b).sum() / (a * a).sum())


@pytest.mark.parametrize("kind", TEXTURE_KINDS)
def test_deterministic_shape_and_seeded(kind):
    a = make_texture(kind, seed=5, size=128)
    assert a.shape == (128, 128, 3) and a.dtype == np.uint8
    assert a.tobytes() == make_texture(kind, seed=5, size=128).tobytes()
    assert a.tobytes() != make_texture(kind, seed=6, size=128).tobytes()
    a[:] = 0  # a caller's copy: the next call is not affected
    assert make_texture(kind, seed=5, size=128).any()
    assert make_texture(kind, seed=5, size=96).shape == (96, 96, 3)


def test_generation_time_bounded():
    """Each kind at 512 px well under a second (~15-150 ms on a loaded 2-core machine)."""
    for kind in TEXTURE_KINDS:
        t0 = time.perf_counter()
        make_texture(kind, seed=101, size=512)
        assert time.perf_counter() - t0 < 2.0, kind


def test_kinds_differ_for_the_same_seed():
    imgs = {k: make_texture(k, seed=0, size=64).tobytes() for k in TEXTURE_KINDS}
    assert len(set(imgs.values())) == len(TEXTURE_KINDS)


@pytest.mark.parametrize(
    "args, message",
    [
        (("marble",), "not one of"),
        ((["wood"],), "not one of"),
        (("wood",), None),
        (("wood", 0, 8), "size must be in"),
        (("wood", 0, 4096), "size must be in"),
        (("wood", 0, 256.0), "size must be an int"),
        (("wood", 0, True), "size must be an int"),
        (("wood", -1), "seed must be in"),
        (("wood", 2**64), "seed must be in"),
        (("wood", "1"), "seed must be an int"),
    ],
)
def test_bad_arguments(args, message):
    if message is None:
        make_texture(*args, size=16)
        return
    with pytest.raises(ValueError, match=message):
        make_texture(*args)


@pytest.mark.parametrize(
    "kind, params, message",
    [
        ("wood", {"grain": 2}, r"valid: \('color'"),
        ("wood", {"planks": 0}, "wood.planks must be in"),
        ("wood", {"planks": 2.5}, "wood.planks must be an int"),
        ("wood", {"joints": 1}, "wood.joints must be true or false"),
        ("wood", {"rings": float("nan")}, "wood.rings must be in"),
        ("wood", {"rings": "7"}, "wood.rings must be a number"),
        ("wood", {"color": (1, 0)}, r"wood.color must be 3 numbers"),
        ("wood", {"color": (1, 0, 2)}, r"wood.color must be 3 numbers"),
        ("wood", {"color": "red"}, r"wood.color must be 3 numbers"),
        ("cardboard", {"label": "x" * 33}, "at most 32 printable"),
        ("cardboard", {"label": "caf\u00e9"}, "printable ASCII"),
        ("cardboard", {"label": 7}, "must be a string"),
        ("fabric", {"threads": 10**30}, "must be in"),
    ],
)
def test_bad_params(kind, params, message):
    with pytest.raises(ValueError, match=message):
        make_texture(kind, size=16, **params)


def test_every_param_has_a_valid_default():
    for kind, params in PARAMS.items():
        full = texture_params(kind)
        assert set(full) == set(params)


def test_wood_grain_runs_along_x_with_plank_seams():
    size, planks = 256, 4
    img = make_texture("wood", seed=3, size=size, planks=planks)
    g = _gray(img)
    for shift in (2, 4, 8):
        assert _autocorr(g, shift, axis=1) > _autocorr(g, shift, axis=0) + 0.2
    rows = g.mean(axis=1)
    seams = [round(k * size / planks) for k in range(planks)]
    assert all(rows[s] < np.median(rows) - 25 for s in seams)  # a dark seam line where boards meet
    r, gr, b = img.reshape(-1, 3).mean(axis=0)
    assert r > gr > b  # brown


def test_wood_joints_switch_the_butt_joints():
    """joints=False: full-length boards, no dark line across one."""
    size = 256
    inner = slice(8, 56)  # inside the first board
    with_joints = _gray(make_texture("wood", seed=3, size=size, planks=4))[inner]
    without = _gray(make_texture("wood", seed=3, size=size, planks=4, joints=False))[inner]
    assert (with_joints.mean(axis=0) < 60).sum() >= 2  # two dark columns: the joints
    assert (without.mean(axis=0) < 60).sum() == 0


def test_wood_seam_darkness_follows_its_parameter():
    size, planks = 256, 4
    rows = [round(k * size / planks) for k in range(planks)]
    faint = _gray(make_texture("wood", seed=3, size=size, planks=planks, seam=0.0))[rows].mean()
    dark = _gray(make_texture("wood", seed=3, size=size, planks=planks, seam=0.8))[rows].mean()
    default_dark = _gray(np.array([[PARAMS["wood"]["dark"].default]]) * 255)[0, 0]
    assert abs(faint - default_dark) < 1.0 and dark < 0.3 * faint


def test_wood_rings_follow_their_parameter():
    """More rings per board: faster variation across the grain."""
    few = _gray(make_texture("wood", seed=3, size=256, rings=2.0, distortion=0.0))
    many = _gray(make_texture("wood", seed=3, size=256, rings=20.0, distortion=0.0))
    inner = slice(8, 56)  # rows inside the first board, away from the seams

    def across(g):
        return np.abs(np.diff(g[inner], axis=0)).mean()

    assert across(many) > 2 * across(few)


def test_floor_tiles_have_grout_at_the_period():
    size, tiles = 256, 4
    img = make_texture("floor_tiles", seed=1, size=size, tiles=tiles, grout_width=0.05)
    g = _gray(img)
    period = size // tiles
    grout = _gray(np.array([[PARAMS["floor_tiles"]["grout"].default]]) * 255)[0, 0]
    for axis in (0, 1):
        profile = g.mean(axis=1 - axis)
        lines = profile[::period]
        assert np.all(np.abs(lines - grout) < 12)  # grout colour on every tile boundary
        assert np.median(profile) > grout + 40
        spectrum = np.abs(np.fft.rfft(profile - profile.mean()))
        assert np.argmax(spectrum[1:]) + 1 in (tiles, 2 * tiles, 3 * tiles)
    means = [g[k * period + 5 : (k + 1) * period - 5, 5 : period - 5].mean() for k in range(tiles)]
    assert np.ptp(means) > 1.0  # tiles vary slightly
    assert np.ptp(means) < 60.0


def test_fabric_weave_period():
    size, threads = 256, 32
    g = _gray(make_texture("fabric", seed=2, size=size, threads=threads))
    spectrum = np.abs(np.fft.rfft(g - g.mean(), axis=1)).mean(axis=0)
    peak = int(np.argmax(spectrum[1:]) + 1)
    assert peak in (threads // 2, threads), peak  # the over/under period or the thread pitch


def test_brushed_metal_streaks_along_x():
    g = _gray(make_texture("brushed_metal", seed=4, size=256))
    assert _autocorr(g, 4, axis=1) > 0.8
    assert _autocorr(g, 4, axis=0) < 0.5
    assert g.std() < 20  # a uniform metal, not a pattern


def test_ceramic_is_smooth_and_speckle_adds_flecks():
    plain = _gray(make_texture("ceramic", seed=1, size=256))
    speckled = _gray(make_texture("ceramic", seed=1, size=256, speckle=0.3))
    assert plain.std() < 6
    dark = plain.mean() - 40
    assert (plain < dark).mean() == 0
    assert 0.002 < (speckled < dark).mean() < 0.2


def test_cardboard_is_kraft_with_a_printed_band_and_label():
    size = 256
    band = (0.1, 0.6, 0.2)
    img = make_texture("cardboard", seed=1, size=size, band=band, label="COCOA").astype(np.float64)
    top, mid, bot = img[: int(0.3 * size)], img[int(0.36 * size) : int(0.64 * size)], img[int(0.7 * size) :]
    kraft = top.reshape(-1, 3).mean(axis=0)
    assert kraft[0] > kraft[1] > kraft[2]  # brown
    counts = np.abs(mid - np.array(band) * 255).max(axis=2) < 20
    assert counts.mean() > 0.4  # the band's colour fills most of its rows
    assert (mid.min(axis=2) > 200).mean() > 0.05  # light printed ink on it
    assert (bot.max(axis=2) < 40).mean() > 0.005  # a black barcode below
    other = make_texture("cardboard", seed=1, size=size, band=band, label="TEA")
    blank = make_texture("cardboard", seed=1, size=size, band=band, label="")
    diff = np.abs(other.astype(int) - img).max(axis=2) > 60
    assert diff[: int(0.34 * size)].sum() == 0 and diff.sum() > 100  # only the printed label changes
    text = (slice(int(0.38 * size), int(0.62 * size)), slice(int(0.3 * size), size))  # where the label prints
    assert (blank[text].min(axis=2) > 200).mean() == 0
    assert (img[text].min(axis=2) > 200).mean() > 0.05


def test_textures_tile_without_seams():
    """The last column continues into the first: a repeated texture shows no edge."""
    for kind in ("plaster", "brushed_metal", "ceramic"):
        g = _gray(make_texture(kind, seed=9, size=256))
        wrap = np.abs(g[:, -1] - g[:, 0]).mean()
        inner = np.abs(np.diff(g, axis=1)).mean()
        assert wrap < 3 * inner + 1, kind


def test_add_texture_validates_material_fields():
    spec = mujoco.MjSpec()
    for bad, message in [
        ({"texrepeat": (1,)}, "texrepeat must be 2"),
        ({"texrepeat": (0, 1)}, "texrepeat must be 2"),
        ({"rgba": (1, 1, 1, 2)}, "rgba must be 4"),
        ({"specular": float("inf")}, "specular must be 1"),
        ({"specular": True}, "specular must be 1"),
        ({"texuniform": 1}, "texuniform must be a bool"),
        ({"grain": 1}, "unknown wood parameter"),
    ]:
        with pytest.raises(ValueError, match=message):
            add_texture(spec, "w", "wood", size=16, **bad)
    assert len(spec.textures) == 0 and len(spec.materials) == 0  # nothing half-added
    add_texture(spec, "w", "wood", size=16)
    with pytest.raises(ValueError, match="already has"):
        add_texture(spec, "w", "plaster", size=16)
    assert set(MATERIAL_DEFAULTS) == {"texrepeat", "texuniform", "specular", "shininess", "reflectance", "rgba"}


def test_add_texture_compiles_and_renders_a_textured_box():
    from sim2d3d.render import SceneRenderer
    from sim2d3d.render.context import get_gl_context
    from sim2d3d.render import gl

    try:
        get_gl_context()
    except gl.GLBackendError as exc:  # pragma: no cover - machines without EGL / OSMesa
        pytest.skip(f"no headless GL: {exc}")
    spec = mujoco.MjSpec()
    spec.visual.headlight.ambient = [0.6, 0.6, 0.6]
    spec.visual.headlight.diffuse = [0.4, 0.4, 0.4]
    name = add_texture(spec, "box_tiles", "floor_tiles", seed=2, size=128, tiles=4, grout_width=0.08,
                       grout=(0.0, 0.0, 0.0), color=(0.9, 0.9, 0.9), specular=0.0, shininess=0.0)
    assert name == "box_tiles"
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.05], material=name)
    spec.worldbody.add_camera(name="top", pos=[0, 0, 1.2])
    model = spec.compile()
    assert model.ntex == 1 and model.nmat == 1 and tuple(model.mat_texrepeat[0]) == (1.0, 1.0)
    tex = model.tex_data[model.tex_adr[0] : model.tex_adr[0] + 128 * 128 * 3]
    assert tex.tobytes() == make_texture("floor_tiles", seed=2, size=128, tiles=4, grout_width=0.08,
                                         grout=(0.0, 0.0, 0.0), color=(0.9, 0.9, 0.9)).tobytes()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    r = SceneRenderer(model, 160, 160)
    try:
        img = r.rgb(data, "top")
    finally:
        r.close()
    g = _gray(img)
    # the top face fills the view: light tiles with dark grout lines crossing it
    assert (g > 150).mean() > 0.5
    assert (g < 60).mean() > 0.03
    dark_cols = (g < 60).mean(axis=0) > 0.6  # whole columns of grout
    assert dark_cols.sum() >= 3
