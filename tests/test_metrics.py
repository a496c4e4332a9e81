"""Metrics against independent computations: brute force, scipy, rasterization, hand cases."""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import directed_hausdorff as scipy_directed

from sim2d3d.metrics import (
    METRICS,
    PENALTY_CANONICAL,
    Metric,
    aggregate,
    box_from_xywh,
    dfd,
    directed_hausdorff,
    endpoint_error,
    episode_metrics,
    format_table,
    hausdorff,
    iou,
    register,
    registered,
    resample_arclength,
    result_score,
    rmse,
    score_answer,
    trace_metrics,
    unregister,
)
from sim2d3d.metrics.registry import BETTER, CANONICAL, DIAGONAL_CANONICAL
from sim2d3d.parsing import parse_answer
from sim2d3d.results import EpisodeResult, Geometry2D, ParseInfo

PROP = settings(max_examples=200, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])

small = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
curve = st.lists(st.tuples(small, small), min_size=1, max_size=5).map(lambda p: np.array(p, dtype=float))


def brute_force_dfd(p, q):
    """min over all monotone couplings (steps (1,0), (0,1), (1,1)) of the max coupled distance."""
    n, m = len(p), len(q)
    best = math.inf

    def walk(i, j, worst):
        nonlocal best
        worst = max(worst, float(np.linalg.norm(p[i] - q[j])))
        if worst >= best:
            return
        if i == n - 1 and j == m - 1:
            best = worst
            return
        for di, dj in ((1, 0), (0, 1), (1, 1)):
            if i + di < n and j + dj < m:
                walk(i + di, j + dj, worst)

    walk(0, 0, 0.0)
    return best


# --- DFD --------------------------------------------------------------------------------------
@PROP
@given(curve, curve)
def test_dfd_matches_brute_force(p, q):
    assert dfd(p, q) == pytest.approx(brute_force_dfd(p, q), abs=1e-9)


def test_dfd_hand_cases():
    p = np.array([[0, 0], [1, 0], [2, 0]], float)
    assert dfd(p, p) == 0.0
    assert dfd(p, p + [0, 3]) == pytest.approx(3.0)
    # reversed direction: the first points must be coupled -> distance 2
    assert dfd(p, p[::-1]) == pytest.approx(2.0)
    # the classic: a single point vs a curve -> farthest point
    assert dfd([[0, 0]], [[3, 4], [0, 1]]) == pytest.approx(5.0)
    # Fréchet sees order, Hausdorff does not
    q = np.array([[2, 0], [0, 0], [1, 0]], float)
    assert hausdorff(p, q) == 0.0 and dfd(p, q) > 0.0


@PROP
@given(curve, curve, curve, st.tuples(small, small))
def test_dfd_invariants(p, q, r, shift):
    d = dfd(p, q)
    assert d == pytest.approx(dfd(q, p))  # symmetry
    assert dfd(p, p) == 0.0
    assert dfd(p + shift, q + shift) == pytest.approx(d, abs=1e-6)  # translation invariance
    assert dfd(p, p + shift) == pytest.approx(math.hypot(*shift), abs=1e-6)
    assert dfd(p, r) <= dfd(p, q) + dfd(q, r) + 1e-9  # triangle inequality (a metric on sequences)
    assert hausdorff(p, q) <= d + 1e-9  # every coupling covers every point
    assert endpoint_error(p, q) <= d + 1e-9  # last points are coupled
    assert np.linalg.norm(p[0] - q[0]) <= d + 1e-9


# --- Hausdorff --------------------------------------------------------------------------------
@PROP
@given(curve, curve)
def test_hausdorff_matches_scipy(p, q):
    expected = max(scipy_directed(p, q)[0], scipy_directed(q, p)[0])
    assert hausdorff(p, q) == pytest.approx(expected, abs=1e-9)
    assert directed_hausdorff(p, q) == pytest.approx(scipy_directed(p, q)[0], abs=1e-9)
    assert hausdorff(p, q) == pytest.approx(hausdorff(q, p))


def test_hausdorff_hand_case():
    p = np.array([[0, 0], [10, 0]], float)
    q = np.array([[0, 1], [5, 0], [10, 2]], float)
    # p->q: (0,0)->1, (10,0)->2: 2 ; q->p: (5,0)->5
    assert directed_hausdorff(p, q) == pytest.approx(2.0)
    assert hausdorff(p, q) == pytest.approx(5.0)


# --- RMSE / resampling --------------------------------------------------------------------------
def _walk_resample(p, n):
    """Independent arc-length resampling: walk the segments with a cursor."""
    p = [np.array(x, float) for x in p]
    seg = [np.linalg.norm(b - a) for a, b in zip(p, p[1:])]
    total = sum(seg)
    out = []
    for k in range(n):
        target = total * k / (n - 1)
        acc = 0.0
        for a, b, s in zip(p, p[1:], seg):
            if s > 0 and acc + s >= target - 1e-12:
                out.append(a + (b - a) * min(1.0, max(0.0, (target - acc) / s)))
                break
            acc += s
        else:
            out.append(p[-1])
    return np.array(out)


@PROP
@given(st.lists(st.tuples(small, small), min_size=2, max_size=6).map(np.array), st.integers(2, 30))
def test_resample_matches_walk(p, n):
    if np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 1e-6:
        return
    np.testing.assert_allclose(resample_arclength(p, n), _walk_resample(p, n), atol=1e-6)


def test_resample_properties():
    p = np.array([[0, 0], [10, 0], [10, 10]], float)
    r = resample_arclength(p, 5)
    np.testing.assert_allclose(r, [[0, 0], [5, 0], [10, 0], [10, 5], [10, 10]])
    np.testing.assert_allclose(resample_arclength([[3, 4]], 4), [[3, 4]] * 4)
    np.testing.assert_allclose(resample_arclength([[1, 1], [1, 1]], 3), [[1, 1]] * 3)
    np.testing.assert_allclose(resample_arclength([[0, 0], [0, 0], [2, 0]], 3), [[0, 0], [1, 0], [2, 0]])


def test_rmse_hand_cases():
    p = np.array([[0, 0], [10, 0]], float)
    q = np.array([[0, 3], [5, 3], [10, 3]], float)  # same line shifted by 3, different point count
    assert rmse(p, q) == pytest.approx(3.0)  # arc length: both resampled to 20
    # truncate: first min(len) = 2 points: (0,0)-(0,3) = 3, (10,0)-(5,3) = sqrt(34)
    assert rmse(p, q, mode="truncate") == pytest.approx(math.sqrt((9 + 34) / 2))
    # arc length resampling compares by position along the curve, not by index
    dense = np.array([[0, 0], [1, 0], [2, 0], [10, 0]], float)
    assert rmse(dense, p) == pytest.approx(0.0, abs=1e-9)
    assert rmse(dense, p, mode="truncate") > 0
    with pytest.raises(ValueError):
        rmse(p, q, mode="dtw")


@PROP
@given(curve, curve, st.integers(2, 40))
def test_rmse_matches_independent(p, q, n):
    if min(len(p), len(q)) < 2:
        return
    if np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 1e-6 or np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1)) < 1e-6:
        return
    a, b = _walk_resample(p, n), _walk_resample(q, n)
    expected = math.sqrt(np.mean(np.sum((a - b) ** 2, axis=1)))
    assert rmse(p, q, n=n) == pytest.approx(expected, abs=1e-6)
    assert rmse(p, q, n=n) == pytest.approx(rmse(q, p, n=n))


def test_endpoint_error():
    assert endpoint_error([[0, 0], [3, 0]], [[9, 9], [0, 4]]) == pytest.approx(5.0)


def test_bad_shapes_raise():
    with pytest.raises(ValueError):
        dfd(np.zeros((0, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError):
        hausdorff(np.zeros((3, 3)), np.zeros((3, 2)))


# --- IoU --------------------------------------------------------------------------------------
def _raster_iou(a, b):
    grid = np.zeros((2, 40, 40), bool)
    for k, (x1, y1, x2, y2) in enumerate((a, b)):
        grid[k, min(y1, y2):max(y1, y2), min(x1, x2):max(x1, x2)] = True
    union = np.logical_or(*grid).sum()
    return np.logical_and(*grid).sum() / union if union else 0.0


@PROP
@given(st.lists(st.integers(0, 39), min_size=4, max_size=4), st.lists(st.integers(0, 39), min_size=4, max_size=4))
def test_iou_matches_rasterization(a, b):
    assert iou(a, b) == pytest.approx(_raster_iou(a, b), abs=1e-12)
    assert iou(a, b) == pytest.approx(iou(b, a))


def test_iou_hand_cases():
    assert iou([0, 0, 10, 10], [0, 0, 10, 10]) == 1.0
    assert iou([0, 0, 10, 10], [5, 0, 15, 10]) == pytest.approx(50 / 150)
    assert iou([0, 0, 10, 10], [20, 20, 30, 30]) == 0.0
    assert iou([0, 0, 10, 10], [10, 0, 20, 10]) == 0.0  # touching
    assert iou([10, 10, 0, 0], [0, 0, 10, 10]) == 1.0  # swapped corners mean the same region
    assert iou([5, 5, 5, 5], [5, 5, 5, 5]) == 0.0  # zero area: documented as no overlap
    assert iou([0, 0, 0, 10], [0, 0, 10, 10]) == 0.0
    assert iou([0, 0, np.nan, 10], [0, 0, 10, 10]) == 0.0
    assert iou([0, 0, np.inf, 10], [0, 0, 10, 10]) == 0.0
    np.testing.assert_allclose(box_from_xywh(10, 20, 30, 40), [10, 20, 40, 60])


# --- units & aggregation ----------------------------------------------------------------------
def test_trace_metrics_pixels_recomputed_anisotropic():
    size = (2000, 500)  # 2 px per unit in x, 0.5 px per unit in y
    pred = np.array([[100.0, 100.0], [200.0, 300.0], [400.0, 400.0]])
    gt = np.array([[100.0, 200.0], [250.0, 300.0], [400.0, 500.0]])
    m = trace_metrics(pred, gt, size)
    scale = np.array([2.0, 0.5])
    pp, gp = pred * scale, gt * scale
    assert m["hd_px"] == pytest.approx(max(scipy_directed(pp, gp)[0], scipy_directed(gp, pp)[0]))
    assert m["dfd_px"] == pytest.approx(brute_force_dfd(pp, gp))
    assert m["endpoint_px"] == pytest.approx(50.0) and m["endpoint"] == pytest.approx(100.0)
    assert m["dfd"] == pytest.approx(brute_force_dfd(pred, gt))
    # not a scaled number: the x-dominated and y-dominated errors scale differently
    assert m["hd_px"] / m["hd"] != pytest.approx(m["endpoint_px"] / m["endpoint"])
    assert set(m) == {"dfd", "hd", "rmse", "endpoint", "dfd_px", "hd_px", "rmse_px", "endpoint_px"}
    assert set(trace_metrics(pred, gt)) == {"dfd", "hd", "rmse", "endpoint"}


def _records():
    gt_box, gt_trace, size = [100, 100, 300, 300], [[100, 100], [200, 200], [300, 300]], (640, 480)
    answers = [
        ('{"box": [100, 100, 300, 300], "trace": [[100, 100], [200, 200], [300, 300]]}', "both"),  # perfect
        ('{"box": [200, 100, 400, 300], "trace": [[100, 130], [200, 230], [300, 330]]}', "both"),  # off
        ("no idea", "both"),  # both fail
    ]
    return [score_answer(parse_answer(a, want=w), gt_box, gt_trace, size) for a, w in answers]


def test_aggregate_counted_and_excluded():
    agg = aggregate(_records())
    box, tr = agg["box"], agg["trace"]
    assert box["n"] == 3 and box["failures"] == 1 and box["failure_rate"] == pytest.approx(1 / 3)
    iou_off = 100 * 200 / (300 * 200)
    assert box["counted"]["iou"] == pytest.approx((1 + iou_off + 0) / 3)
    assert box["excluded"]["iou"] == pytest.approx((1 + iou_off) / 2)
    assert box["counted"]["iou@0.5"] == pytest.approx(1 / 3)  # 1/3 is not > 0.5
    assert tr["counted"]["dfd"] == pytest.approx((0 + 30 + PENALTY_CANONICAL) / 3)
    assert tr["excluded"]["dfd"] == pytest.approx(15.0)
    assert tr["excluded"]["avg"] == pytest.approx((15 + 15 + 15) / 3)
    diag_px = math.hypot(640, 480)
    assert tr["counted"]["dfd_px"] == pytest.approx((0 + 30 * 0.48 + diag_px) / 3)
    assert agg["failure_categories"] == {"no_numbers": 2}
    text = format_table(agg)
    assert "counted" in text and "excluded" in text and "33.33" in text and "1414.2" in text


def test_aggregate_only_boxes_has_no_trace_numbers():
    s = score_answer(parse_answer("[1, 2, 3, 4]", want="box"), gt_box=[1, 2, 3, 4])
    agg = aggregate([s])
    assert agg["box"]["counted"]["iou"] == 1.0
    assert agg["trace"]["n"] == 0 and agg["trace"]["counted"]["dfd"] is None
    assert "n/a" in format_table(agg)


def test_value_failures_count_as_failures():
    s = score_answer(parse_answer("[[1, 2], [3, 4]]", want="trace"), gt_trace=[[1, 2], [3, 4], [5, 6]])
    assert s.trace_failure == "too_few_points" and s.trace is None
    assert aggregate([s])["trace"]["counted"]["dfd"] == pytest.approx(PENALTY_CANONICAL)


# --- registry ---------------------------------------------------------------------------------
DIRECT = {"iou": iou, "dfd": dfd, "hd": hausdorff, "rmse": rmse, "endpoint": endpoint_error}


def test_registry_invariants():
    assert [m.name for m in registered()] == list(DIRECT)  # a new metric needs its direct check here
    rng = np.random.default_rng(3)
    for m in registered():
        assert math.isfinite(m.penalty) and m.better in BETTER and m.needs in ("box", "trace")
        for _ in range(30):
            shape = (4,) if m.needs == "box" else (int(rng.integers(1, 6)), 2)
            p, q = rng.uniform(0, 1000, shape), rng.uniform(0, 1000, (4,) if m.needs == "box" else (3, 2))
            v = m(p, q)
            assert v == DIRECT[m.name](p, q)
            # a failure never scores better than a valid in-image answer
            assert v >= m.penalty if m.better == "higher" else v <= m.penalty
    assert METRICS["dfd"].penalty_px((640, 480)) == pytest.approx(800.0)  # the pixel diagonal
    assert METRICS["iou"].penalty_px((640, 480)) == 0.0 and not METRICS["iou"].pixels
    p, q = rng.uniform(0, 1000, (5, 2)), rng.uniform(0, 1000, (7, 2))
    assert METRICS["rmse"](p, q, rmse_mode="truncate", n=7) == rmse(p, q, "truncate")
    with pytest.raises(ValueError, match="already registered"):
        register(METRICS["dfd"])


@pytest.mark.parametrize("bad, match", [({"unit": "mm"}, "unit"), ({"better": "up"}, "better"),
                                        ({"penalty": math.inf}, "finite"), ({"needs": "mask"}, "needs"),
                                        ({"name": "dfd_px"}, "name"), ({"options": ("tol",)}, "options")])
def test_metric_validates(bad, match):
    kw = {"name": "x", "fn": dfd, "needs": "trace", "unit": CANONICAL, "better": "lower", "penalty": 1.0,
          "label": "x", **bad}
    with pytest.raises(ValueError, match=match):
        Metric(**kw)


def test_episode_metrics_as_the_record_holds_them():
    size = (640, 480)
    gt_box, gt_trace = [100, 100, 300, 300], [[100, 100], [200, 200], [300, 300]]
    pred_box, pred_trace = [200, 100, 400, 300], [[100, 130.123456], [200, 230], [300, 330]]
    m = episode_metrics(pred_box, pred_trace, gt_box, gt_trace, size)
    assert list(m) == ["iou", "dfd", "hd", "rmse", "endpoint", "dfd_px", "hd_px", "rmse_px", "endpoint_px"]
    p, g = np.array(pred_trace), np.array(gt_trace)
    assert m["iou"] == round(100 * 200 / (300 * 200), 4)
    assert m["hd"] == round(max(scipy_directed(p, g)[0], scipy_directed(g, p)[0]), 4) == 30.1235
    assert m["dfd"] == round(brute_force_dfd(p, g), 4) and m["endpoint"] == 30.0
    assert m["endpoint_px"] == round(30 * 0.48, 4)
    # a missing box scores the IoU penalty 0; a missing trace leaves the trace metrics out
    assert episode_metrics(None, pred_trace, gt_box, gt_trace, size) == {**m, "iou": 0.0}
    assert episode_metrics(pred_box, None, gt_box, gt_trace, size) == {"iou": m["iou"]}


def _start_error(p, q) -> float:
    return float(np.linalg.norm(np.asarray(p)[0] - np.asarray(q)[0]))


@pytest.fixture
def start_metric():
    """A throwaway metric (start point error), registered for one test and removed after it."""
    m = register(Metric("start", _start_error, needs="trace", unit=CANONICAL, better="lower",
                        penalty=DIAGONAL_CANONICAL, label="start"))
    try:
        yield m
    finally:
        unregister("start")
        assert "start" not in METRICS


def test_a_registered_metric_shows_up_everywhere(start_metric, tmp_path):
    from scipy.stats import pointbiserialr

    from sim2d3d.sweep.plots import success_vs_metrics_figure
    from sim2d3d.sweep.summary import correlations, summary_rows, write_summaries

    size = (640, 480)
    gt_box, gt_trace = [100, 100, 300, 300], [[100, 100], [200, 200], [300, 300]]
    pred = [[130, 140], [200, 200], [300, 300]]
    m = trace_metrics(pred, gt_trace, size)
    assert m["start"] == pytest.approx(50.0) and m["start_px"] == pytest.approx(math.hypot(30 * 0.64, 40 * 0.48))
    # score table: a failed trace scores the metric's penalty when counted
    scores = [score_answer(parse_answer(a, want="both"), gt_box, gt_trace, size)
              for a in (json.dumps({"box": gt_box, "trace": pred}), "no idea")]
    agg = aggregate(scores)
    assert agg["trace"]["counted"]["start"] == pytest.approx((50.0 + DIAGONAL_CANONICAL) / 2)
    assert agg["trace"]["excluded"]["start_px"] == pytest.approx(m["start_px"])
    assert format_table(agg).splitlines()[2].split()[-2:] == ["start", "trFail%"]
    # sweep summaries, correlations and plots of records made as the pipeline makes them
    traces = [[[100 + 10 * i, 100], [200, 200], [300, 300]] for i in range(6)]
    recs = [EpisodeResult(scene="a", seed=i, success=i < 3, key=f"a/{i}", image_size=size,
                          metrics=episode_metrics(gt_box, t, gt_box, gt_trace, size),
                          prediction=Geometry2D(gt_box, t), parse=ParseInfo("none", (), "norm1000"))
            for i, t in enumerate(traces)]
    rows = summary_rows(recs)
    assert rows[-1]["start"] == pytest.approx(np.mean([10.0 * i for i in range(6)]))
    assert summary_rows([r.to_dict() for r in recs]) == rows
    corr = next(c for c in correlations(recs) if c["metric"] == "start")
    assert corr["n"] == 6 and corr["point_biserial_r"] == pytest.approx(
        pointbiserialr([i < 3 for i in range(6)], [10.0 * i for i in range(6)]).statistic)
    paths = write_summaries(tmp_path, recs, plots=False)
    header = paths["summary_csv"].read_text().splitlines()[0].split(",")
    assert header[header.index("endpoint") + 1] == "start"
    assert "| start |" in paths["summary_md"].read_text() and ",start," in paths["correlations"].read_text()
    titles = [ax.get_title() for ax in success_vs_metrics_figure(recs).axes]
    assert len(titles) == 6 and titles[-1].startswith("start [0,1000)")


def test_result_score_reads_the_record():
    size = (640, 480)
    gt_box, gt_trace = [100, 100, 300, 300], [[100, 100], [200, 200], [300, 300]]
    ok = EpisodeResult(scene="a", seed=0, image_size=size, prediction=Geometry2D(gt_box, gt_trace),
                       metrics=episode_metrics(gt_box, gt_trace, gt_box, gt_trace, size),
                       parse=ParseInfo("none", (), "norm1000"))
    s = result_score(ok)
    assert s.iou == 1.0 and s.trace["dfd_px"] == 0.0 and s.box_failure == s.trace_failure == "none"
    bad = ok.replace(prediction=Geometry2D(None, None), metrics=episode_metrics(None, None, gt_box, gt_trace, size),
                     parse=ParseInfo("no_numbers", ("no_numbers",), "norm1000"), failure="invalid_output")
    s = result_score(bad)
    assert s.box is None and s.trace is None and s.box_failure == s.trace_failure == "no_numbers"
    crashed = EpisodeResult(scene="a", seed=1, failure="error")  # a sweep worker crashed: no parse, no metrics
    assert result_score(crashed).trace_failure == "error"
    agg = aggregate(result_score(r) for r in (ok, bad, crashed))
    assert agg["trace"]["counted"]["dfd"] == pytest.approx(2 * PENALTY_CANONICAL / 3)
    assert agg["trace"]["counted"]["dfd_px"] is None  # the crashed record has no image size
