"""Answer parsing: every published answer shape, failure categories, conventions, speed."""

import math

import numpy as np
import pytest

from sim2d3d.parsing import (
    FORMATS,
    ParsedAnswer,
    canonical_to_pixels,
    combine,
    decide_convention,
    from_canonical,
    parse_answer,
    pixels_to_canonical,
    render_answer,
    smart_resize,
    to_canonical,
)
from sim2d3d.parsing import failures as F

SIZE = (640, 480)


def box_of(text, **kw):
    return parse_answer(text, want="box", **kw)


def trace_of(text, **kw):
    return parse_answer(text, want="trace", **kw)


# --- shapes from model_formats.md ------------------------------------------------------------
@pytest.mark.parametrize(
    "text,expected",
    [
        ('<think>the cup</think><answer>{"bbox_2d": [100, 200, 300, 400]}</answer>', [100, 200, 300, 400]),
        ('<think>x</think><answer>{"bbox_2d": [100.5, 200.25, 300, 400]}</answer>', [100.5, 200.25, 300, 400]),
        ("[577, 224, 638, 310]", [577, 224, 638, 310]),
        ('```json\n[{"bbox_2d": [10, 20, 30, 40], "label": "mug handle"}]\n```', [10, 20, 30, 40]),
        ("Sure! The affordance area is (12, 34, 56, 78). Hope it helps.", [12, 34, 56, 78]),
        ("box: 1e2, 2E2, 3.0e+2, 400", [100, 200, 300, 400]),
        ("{'bbox_2d': [1, 2, 3, 4]}", [1, 2, 3, 4]),
        ('{"bbox_2d": ["10", "20", "30", "40"]}', [10, 20, 30, 40]),
        ("[[100, 200], [300, 400]]", [100, 200, 300, 400]),  # two corners
        ("<answer>[300, 400, 100, 200]</answer>", [100, 200, 300, 400]),  # corners swapped -> sorted
    ],
)
def test_box_shapes(text, expected):
    p = box_of(text)
    assert p.ok, p
    np.testing.assert_allclose(p.box, expected)
    assert p.box.shape == (4,) and p.box.dtype == float


def test_robobrain1_normalized():
    p = box_of("[0.733, 0.158, 0.845, 0.263]", convention="norm1")
    np.testing.assert_allclose(p.box, [733, 158, 845, 263])
    t = trace_of("[[0.375, 0.297], [0.4, 0.5], [0.5, 0.6]]", convention="norm1")
    np.testing.assert_allclose(t.trace, [[375, 297], [400, 500], [500, 600]])


TRACE = [[137, 116], [169, 94], [200, 50]]


@pytest.mark.parametrize(
    "text",
    [
        "<think>go</think><answer>[[137, 116], [169, 94], [200, 50]]</answer>",
        "<answer>{[137, 116], [169, 94], [200, 50]}</answer>",  # ManipLVM-R1 brace list
        "[(137, 116), (169, 94), (200, 50)]",  # RoboBrain 2.0 tuples
        '{"trace": [[137, 116], [169, 94], [200, 50]]}',
        '```json\n[{"point_2d": [137, 116], "label": "1"}, {"point_2d": [169, 94]}, {"point_2d": [200, 50]}]\n```',
        "Step 1: move to (137, 116). Step 2: (169, 94). Step 3: (200, 50).",
        "[[137.0, 116.0], [1.69e2, 94], [200, 5e1]]",
        "[137, 116, 169, 94, 200, 50]",  # flat list of pairs
        "[[[137, 116], [169, 94], [200, 50]]]",  # extra nesting
        "<answer>[[137, 116], [169, 94], [200, 50]]",  # unclosed tag
    ],
)
def test_trace_shapes(text):
    p = trace_of(text)
    assert p.ok, p
    np.testing.assert_allclose(p.trace, TRACE)
    assert p.trace.shape == (3, 2)


def test_default_format_both():
    text = '<think>reach</think><answer>{"box": [10, 20, 30, 40], "trace": [[1, 2], [3, 4], [5, 6]]}</answer>'
    p = parse_answer(text)
    assert p.ok and p.has_think and p.has_answer
    np.testing.assert_allclose(p.box, [10, 20, 30, 40])
    np.testing.assert_allclose(p.trace, [[1, 2], [3, 4], [5, 6]])


def test_numbers_in_think_are_ignored():
    text = "<think>maybe [1, 2, 3, 4] or [[9, 9], [8, 8], [7, 7]]</think><answer>[10, 20, 30, 40]</answer>"
    np.testing.assert_allclose(box_of(text).box, [10, 20, 30, 40])
    assert trace_of(text).failure == F.WRONG_ARITY  # the think block's trace is not used
    assert box_of("<think>[1, 2, 3, 4]</think> I give up").failure == F.NO_NUMBERS


def test_several_candidates_rules():
    # latest answer block wins
    p = box_of("<answer>[1, 2, 3, 4]</answer> wait <answer>[5, 6, 7, 8]</answer>")
    np.testing.assert_allclose(p.box, [5, 6, 7, 8])
    # a keyed candidate beats a later unkeyed one
    p = box_of('{"bbox_2d": [1, 2, 3, 4]} and also [5, 6, 7, 8]')
    np.testing.assert_allclose(p.box, [1, 2, 3, 4])
    # without keys, the last one
    p = box_of("first [1, 2, 3, 4], then [5, 6, 7, 8]")
    np.testing.assert_allclose(p.box, [5, 6, 7, 8])
    assert "multiple_box_candidates" in p.notes
    # a whole list of acceptable length beats a later lone point
    p = trace_of("trajectory [[1, 2], [3, 4], [5, 6]], ending at (5, 6).")
    np.testing.assert_allclose(p.trace, [[1, 2], [3, 4], [5, 6]])
    # the latest block with a usable trace is used when the last block has none
    p = trace_of("<answer>[[1, 2], [3, 4], [5, 6]]</answer><answer>none</answer>")
    np.testing.assert_allclose(p.trace, [[1, 2], [3, 4], [5, 6]])


def test_tags_robobrain2_suffixes():
    p = box_of("<think></think><answer>" + "[577, 224, 638, 310]")
    assert p.ok and p.has_answer
    p = box_of("[577, 224, 638, 310]</answer>")  # opening tag was in the prompt suffix
    assert p.ok and p.has_answer
    np.testing.assert_allclose(p.box, [577, 224, 638, 310])


def test_words_with_digits_are_not_numbers():
    # "x1", "2D", "3-10" in echoed prompt text must not pollute a box
    p = box_of("Format [x1, y1, x2, y2] for the 2D image: [10, 20, 30, 40]")
    np.testing.assert_allclose(p.box, [10, 20, 30, 40])
    p = trace_of("3-10 points: [[-5, 10], [20, -3e0], [30, 40]]", range_tol=10)
    np.testing.assert_allclose(p.trace, [[0, 10], [20, 0], [30, 40]])  # -5, -3 clipped (within tolerance)
    assert "clipped" in p.notes


# --- failure categories ------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text,want,failure",
    [
        ("", "box", F.EMPTY),
        ("   \n", "trace", F.EMPTY),
        ("I cannot see the cup.", "box", F.NO_NUMBERS),
        ("<answer></answer>", "trace", F.NO_NUMBERS),
        ("[1, 2, 3]", "box", F.WRONG_ARITY),
        ("[1, 2, 3, 4, 5]", "box", F.WRONG_ARITY),
        ("[[1, 2, 3], [4, 5, 6], [7, 8, 9]]", "trace", F.WRONG_ARITY),
        ("[1, 2, 3, 4, 5, 6, 7]", "trace", F.WRONG_ARITY),
        ("[[1, 2], [3, 4]]", "trace", F.TOO_FEW_POINTS),
        ("[" + ", ".join(f"[{i}, {i}]" for i in range(11)) + "]", "trace", F.TOO_MANY_POINTS),
        ("[10, 20, 1500, 40]", "box", F.OUT_OF_RANGE),
        ("[[10, 20], [30, -200], [5, 5]]", "trace", F.OUT_OF_RANGE),
        ("[nan, 1, 2, 3]", "box", F.NON_FINITE),
        ("[[inf, 1], [2, 3], [4, 5]]", "trace", F.NON_FINITE),
        ("[1e999, 1, 2, 3]", "box", F.NON_FINITE),
    ],
)
def test_failure_categories(text, want, failure):
    p = parse_answer(text, want=want)
    assert p.failure == failure and failure in p.failures
    assert (p.box_failure if want == "box" else p.trace_failure) == failure
    arr = p.box if want == "box" else p.trace
    assert (arr is None) == (failure in F.STRUCTURAL)
    assert not p.ok


@pytest.mark.parametrize(
    "text,want",
    [
        ('{"box": [100, 200, 400, 5', "box"),  # cut inside a number: never the box [100, 200, 400, 5]
        ("[[137, 116], [169, 94], [200, 50]", "trace"),  # unclosed list
        ('<answer>{"box": [10, 20, 30, 40], "trace": [[1, 2], [3, 4], [5, 6]]', "both"),  # unclosed object
        ('<answer>{"box": [10, 20, 30, 40], "trace": [[1, 2], [3, 4], [5, 6]]', "box"),
        ("<answer>[1, 2, 3, 4]</answer><answer>[5, 6, 7", "box"),  # the older block is not used
    ],
)
def test_truncated_answers(text, want):
    p = parse_answer(text, want=want)
    assert p.failure == F.TRUNCATED and p.failures == (F.TRUNCATED,)
    assert p.box is None and p.trace is None


def test_unclosed_bracket_without_numbers_is_not_truncated():
    assert box_of("[10, 20, 30, 40] (hope this helps").ok
    assert box_of("<answer>[5, 6, 7</answer><answer>[1, 2, 3, 4]</answer>").ok  # latest block complete


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_prefix_fails_or_gives_the_full_answer(fmt):
    box, trace = np.array([100.0, 200.0, 300.0, 400.0]), np.array([[137.0, 116.0], [169.0, 94.0], [200.0, 50.0]])
    text = render_answer(box, trace, fmt=fmt, convention="norm1000", tags=True, think="reach (1, 2")
    for n in range(len(text)):
        for want, full in (("box", box), ("trace", trace)):
            p = parse_answer(text[:n], want=want)
            arr = p.box if want == "box" else p.trace
            assert not p.ok or np.array_equal(arr, full), (text[:n], p)


def test_value_failures_keep_arrays():
    p = trace_of("[[1, 2], [3, 4]]")
    np.testing.assert_allclose(p.trace, [[1, 2], [3, 4]])
    p = box_of("[10, 20, 1500, 40]")
    np.testing.assert_allclose(p.box, [10, 20, 1500, 40])  # kept unclipped: the episode is classified


def test_out_of_range_tolerance():
    assert box_of("[0, 0, 1005, 1000]").ok  # within 10 units: clipped
    np.testing.assert_allclose(box_of("[0, 0, 1005, 1000]").box, [0, 0, 1000, 1000])
    assert box_of("[0, 0, 1011, 1000]").failure == F.OUT_OF_RANGE
    assert box_of("[0, 0, 1005, 1000]", range_tol=0).failure == F.OUT_OF_RANGE


@pytest.mark.parametrize(
    "text,conv,size",
    [
        ("[[1000, 1000], [500, 1000], [1000, 0]]", "norm1000", (640, 480)),
        ("[[1003, 1000], [500, 1008], [1000, 0]]", "norm1000", (1920, 1080)),  # clipped from beyond
        ("[[640, 480], [320, 480], [640, 0]]", "pixels", (640, 480)),  # W, H in pixels
        ("[[1.0, 1.0], [0.5, 1.0], [1.0, 0.0]]", "norm1", (333, 777)),
        ("[[1000, 1000], [500, 1000], [1000, 0]]", "norm1000", (999_999, 3)),
    ],
)
def test_point_at_the_far_edge_is_inside_for_the_lift(text, conv, size):
    """Trace points at exactly 1000 / W are clipped into [0, 1000): the lift sees them in the image."""
    from sim2d3d.lift.depth import CameraView, lift_answer

    p = trace_of(text, convention=conv, image_size=size)
    assert p.ok and "clipped" in p.notes and np.all(p.trace < 1000)
    np.testing.assert_allclose(p.trace.max(axis=0), [1000, 1000], atol=1e-5)
    w, h = size
    view = CameraView(np.ones((h, w)), np.array([[100.0, 0, w / 2], [0, 100.0, h / 2], [0, 0, 1]]), np.eye(4))
    lift = lift_answer(view, None, p.trace)
    assert not [f for f in lift.flags if f.startswith("trace_out_of_image")], lift.flags
    assert np.all(np.isfinite(lift.trace_surface_world))
    # the box keeps its far edge at the border (an edge, not a point), and the lift keeps it inside
    b = box_of("[500, 500, 1000, 1000]")
    assert b.ok and b.box.tolist() == [500, 500, 1000, 1000]
    assert "box_out_of_image" not in lift_answer(view, b.box, None).flags


def test_point_limits_configurable():
    assert trace_of("[[1, 2], [3, 4]]", min_points=2).ok
    many = "[" + ", ".join(f"[{i}, {i}]" for i in range(50)) + "]"
    assert trace_of(many, max_points=None).ok


def test_require_tags():
    p = box_of("[1, 2, 3, 4]", require_tags=True)
    assert p.failure == F.NO_ANSWER_TAG and p.box is not None
    assert box_of("<answer>[1, 2, 3, 4]</answer>", require_tags=True).ok


@pytest.mark.parametrize("bad", [None, 12, b"[1, 2, 3, 4]", ["[1,2,3,4]"], {"a": 1}, 3.5, object()])
def test_non_string_input(bad):
    p = parse_answer(bad)
    assert isinstance(p, ParsedAnswer) and p.failure == F.NOT_A_STRING and p.box is None and p.trace is None
    assert isinstance(p.raw, str)


def test_partial_failure_both():
    p = parse_answer('{"box": [10, 20, 30, 40], "trace": [[1, 2]]}')
    assert p.box_failure == F.NONE and p.trace_failure == F.TOO_FEW_POINTS and p.failure == F.TOO_FEW_POINTS
    np.testing.assert_allclose(p.box, [10, 20, 30, 40])


def test_bad_settings_raise():
    with pytest.raises(ValueError, match="convention"):
        parse_answer("[1,2,3,4]", convention="permille")  # ("percent" is a convention since issue 11 §4)
    with pytest.raises(ValueError, match="image_size"):
        parse_answer("[1,2,3,4]", convention="pixels")
    with pytest.raises(ValueError):
        parse_answer("[1,2,3,4]", want="boxes")
    for bad, match in ((dict(axes="xz"), "axes"), (dict(box_from="corners"), "box_from"), (dict(reader="svg"), "reader")):
        with pytest.raises(ValueError, match=match):
            parse_answer("[1,2,3,4]", **bad)


def test_combine_two_calls():
    b = parse_answer("[64, 96, 192, 192]", want="box", convention="pixels", image_size=SIZE)
    t = parse_answer("[[1, 2]]", want="trace", convention="norm1000")
    c = combine(b, t)
    np.testing.assert_allclose(c.box, [100, 200, 300, 400])
    assert c.trace_failure == F.TOO_FEW_POINTS and c.box_failure == F.NONE and c.failure == F.TOO_FEW_POINTS
    assert c.convention == "pixels+norm1000"
    assert combine(b, parse_answer("[[1, 2], [3, 4], [5, 6]]", want="trace", convention="pixels", image_size=SIZE)).ok


# --- coordinates -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "hw,expected",
    [
        ((480, 640), (476, 644)),  # 17.14 -> 17, 22.86 -> 23 multiples of 28
        ((28, 28), (56, 56)),  # below min_pixels 3136: scaled up (beta = 2)
        ((1000, 1000), (1008, 1008)),
        ((10, 1000), (28, 1008)),  # each side at least one factor
    ],
)
def test_smart_resize_known(hw, expected):
    assert smart_resize(*hw) == expected


def test_smart_resize_clamps_pixels():
    h, w = smart_resize(4000, 6000)  # 24 M pixels > 12845056
    assert h % 28 == 0 and w % 28 == 0 and h * w <= 12845056
    beta = math.sqrt(4000 * 6000 / 12845056)
    assert (h, w) == (math.floor(4000 / beta / 28) * 28, math.floor(6000 / beta / 28) * 28)
    h, w = smart_resize(480, 640, max_pixels=1280 * 28 * 28)
    assert h * w <= 1280 * 28 * 28 and h % 28 == 0
    with pytest.raises(ValueError):
        smart_resize(1, 500)  # aspect ratio > 200


@pytest.mark.parametrize("conv", ["pixels", "norm1", "norm1000", "qwen_resized"])
def test_conversion_roundtrip(conv):
    pts = np.array([[0.0, 0.0], [123.4, 567.8], [999.0, 1.0]])
    back = to_canonical(from_canonical(pts, conv, SIZE), conv, SIZE)
    np.testing.assert_allclose(back, pts)


def test_conversion_values():
    np.testing.assert_allclose(pixels_to_canonical([[320, 240]], SIZE), [[500, 500]])
    np.testing.assert_allclose(canonical_to_pixels([1000, 1000, 0, 500], SIZE), [640, 480, 0, 240])
    np.testing.assert_allclose(to_canonical([[0.5, 0.25]], "norm1"), [[500, 250]])
    # Qwen: 640x480 is resized to 644x476
    np.testing.assert_allclose(to_canonical([[644, 476]], "qwen_resized", SIZE), [[1000, 1000]])


@pytest.mark.parametrize(
    "values,size,expected",
    [
        ([[0.1, 0.2], [0.9, 1.0]], SIZE, "norm1"),
        ([[100, 200], [900, 999]], SIZE, "norm1000"),
        ([[100, 200], [1800, 1000]], (1920, 1080), "pixels"),
        ([[100, 200], [1930, 1000]], (1920, 1080), "qwen_resized"),  # beyond 1920, fits 1932x1092
        ([[100, 200], [5000, 1000]], (1920, 1080), "pixels"),
        ([[100, 200], [5000, 1000]], None, "norm1000"),
    ],
)
def test_auto_rules(values, size, expected):
    conv, reason = decide_convention(values, size)
    assert conv == expected and reason


def test_auto_in_parse_reports_decision():
    p = box_of("[0.733, 0.158, 0.845, 0.263]", convention="auto", image_size=SIZE)
    assert p.convention == "norm1" and any(n.startswith("auto:norm1") for n in p.notes)
    np.testing.assert_allclose(p.box, [733, 158, 845, 263])
    p = box_of("[100, 200, 1800, 1000]", convention="auto", image_size=(1920, 1080))
    assert p.convention == "pixels" and p.ok
    p = box_of("[100, 200, 5000, 1000]", convention="auto", image_size=(1920, 1080))
    assert p.failure == F.OUT_OF_RANGE  # decided pixels, still beyond the image


# --- huge and adversarial input (speed is measured by scripts/bench_parse.py; the timeout only
# catches a pathological, super-linear parse) ----------------------------------------------------
@pytest.mark.timeout(60)
def test_ten_thousand_points():
    text = "<answer>[" + ", ".join(f"[{i % 1000}, {(7 * i) % 1000}]" for i in range(10_000)) + "]</answer>"
    assert trace_of(text, max_points=None).failure == F.TOO_LONG  # ~120,000 characters
    p = trace_of(text, max_points=None, max_chars=None)
    assert p.ok and p.trace.shape == (10_000, 2)
    assert p.trace[1234].tolist() == [234, (7 * 1234) % 1000]


def test_too_long_answers():
    box = "[100, 200, 300, 400]"
    assert box_of(box + " " * 99_980).ok  # exactly 100,000 characters
    p = box_of(box + " " * 99_981)
    assert p.failure == F.TOO_LONG and p.box is None and p.raw.startswith(box)
    assert box_of(box + " " * 50, max_chars=50).failure == F.TOO_LONG
    assert box_of(box + " " * 200_000, max_chars=None).ok
    for text in ("[" * 33 + "1", "[" * 100_000 + "1" + "]" * 100_000):  # deeper than MAX_DEPTH
        p = parse_answer(text)
        assert p.failures == (F.TOO_LONG,) and p.box is None and p.trace is None
    assert box_of("[" * 31 + "1, 2, 3, 4" + "]" * 31).ok  # 31 levels are fine
    for bad in (0, -5, 1.5, True, "100"):
        with pytest.raises(ValueError, match="max_chars"):
            box_of(box, max_chars=bad)


@pytest.mark.parametrize(
    "text",
    [
        "[" * 50_000,
        "(" * 20_000 + "1" + ")" * 20_000,
        "1" * 50_000,
        '"' * 50_000,
        '"a"' + " " * 50_000,
        "1." * 20_000,
        "-" * 50_000 + "1",
        "<answer>" * 10_000,
        "</think>" * 10_000 + "[1,2,3,4]",
        "9e" * 20_000,
        "nan" * 20_000,
        "[1, 2]," * 20_000,
    ],
)
@pytest.mark.timeout(60)
def test_adversarial_inputs_never_raise(text):
    for want in ("box", "trace", "both"):
        p = parse_answer(text, want=want)
        assert isinstance(p, ParsedAnswer)
        assert (p.failure == "none") == (p.failures == ())


# --- Unicode signs and digits (issue 10) ------------------------------------------------------
@pytest.mark.parametrize("minus", ["\u2212", "\u2013", "\u2014", "\u2010", "\ufe63", "\uff0d"])
def test_unicode_minus_is_a_minus(minus):
    text = f'{{"box": [{minus}300, 100, 200, 400], "trace": [[1, 2], [3, 4], [5, 6]]}}'
    p = parse_answer(text)
    assert p.box_failure == F.OUT_OF_RANGE  # -300, never the swapped [200, 100, 300, 400]
    np.testing.assert_allclose(p.box, [-300, 100, 200, 400])
    t = trace_of(f"[[0.5, 0.5], [0.2, {minus}0.3], [0.1, 0.1]]", convention="norm1")
    assert t.failure == F.OUT_OF_RANGE and t.trace[1, 1] == pytest.approx(-300)
    assert box_of(f"[{minus}5, 0, 100, 100]").ok  # within the tolerance: clipped like ASCII "-5"
    np.testing.assert_allclose(box_of(f"[{minus}5, 0, 100, 100]").box, box_of("[-5, 0, 100, 100]").box)


@pytest.mark.parametrize(
    "digits",
    [
        "\uff11\uff10\uff10",  # full-width 100
        "\u0661\u0660\u0660",  # Arabic-Indic 100
        "\u0967\u0966\u0966",  # Devanagari 100
        "\U0001d7cf\U0001d7ce\U0001d7ce",  # mathematical bold 100
    ],
)
def test_unicode_digits_parse(digits):
    p = box_of(f"[{digits}, 200, 300, 400]")
    assert p.ok, p
    np.testing.assert_allclose(p.box, [100, 200, 300, 400])


def test_full_width_punctuation_parses():
    p = box_of("\uff3b\uff11\uff10\uff0c\u3000\uff12\uff10\uff0c 30\uff0e5\uff0c 40\uff3d")
    assert p.ok, p
    np.testing.assert_allclose(p.box, [10, 20, 30.5, 40])
    assert p.raw.startswith("\uff3b")  # raw keeps the original text


def test_documented_points_match_presets():
    """The failure-category sentence of docs/running.md names each preset's min_points-max_points."""
    import pathlib
    import re

    from sim2d3d.prompts.presets import PRESETS

    readme = (pathlib.Path(__file__).resolve().parents[1] / "docs" / "running.md").read_text(encoding="utf-8")
    said = {}
    for lo, hi, names in re.findall(r"(\d+)–(\d+) for ((?:`\w+`(?:, | and )?)+)", readme):
        for name in re.findall(r"`(\w+)`", names):
            said[name] = (int(lo), int(hi))
    assert said == {n: (p.min_points, p.max_points) for n, p in PRESETS.items()}


@pytest.mark.parametrize("text", [
    "[400, 300, 400, 500]",  # zero width
    "[300, 450, 600, 450]",  # zero height
    "[1004, 300, 1008, 500]",  # both x edges clipped to the border 1000
    "[-3, 300, -1, 500]",  # both x edges clipped to 0
])
def test_empty_box_is_a_value_failure(text):
    p = box_of(text)
    assert p.failure == F.EMPTY_BOX and p.box_failure == F.EMPTY_BOX and F.EMPTY_BOX in F.ALL
    assert p.box is not None and (p.box[0] == p.box[2] or p.box[1] == p.box[3])  # kept, as out_of_range keeps it


def test_thin_box_is_not_empty():
    assert box_of("[400, 300, 400.001, 500]").ok
    assert box_of("[1500, 300, 1500, 500]").failure == F.OUT_OF_RANGE  # out of range first


def test_empty_box_keeps_the_format_reward():
    from sim2d3d.rewards.rlvr import format_reward, spatial_terms

    text = "<think>x</think><answer>[400, 300, 400, 500]</answer>"
    assert format_reward(text, "affordance") == 1.0  # the structure is right, the coordinates are not
    assert spatial_terms(text, [100, 100, 200, 200], image_size=(1000, 1000))["r_aff"] == 0.0


@pytest.mark.parametrize("text, values", [("[1-2]", (1.0, 2.0)), ("[-1-2]", (-1.0, 2.0)), ("[1e5-2]", (1e5, 2.0)),
                                          ("[1.5-2]", (1.5, 2.0)), ("[1--2]", (1.0, -2.0)), ("[1e-2-3]", (0.01, 3.0)),
                                          ("[[1-2], [3-4], [5-6]]", (1.0, 2.0))])
def test_a_dash_between_digits_reads_as_the_tokens_read_it(text, values, monkeypatch):
    """The leaf fast path ("[1-2]" one token) gives what the bracket and number tokens alone give."""
    import re

    from sim2d3d.parsing import extract

    fast = extract.find_candidates(text)
    assert fast.boxes[0][0] == values
    token_by_token = "(?P<open>" + extract._TOKEN.pattern.split("|(?P<open>", 1)[1]  # without parent / leaves
    monkeypatch.setattr(extract, "_TOKEN", re.compile(token_by_token, re.IGNORECASE))
    slow = extract.find_candidates(text)
    assert (fast.boxes, fast.traces, fast.flats, fast.n_numbers) == (slow.boxes, slow.traces, slow.flats, slow.n_numbers)
