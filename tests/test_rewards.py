"""RLVR rewards: maxima, monotonicity, the seed's zero-reward bugs, TRL signature, advantages."""

import math

import numpy as np
import pytest

from sim2d3d.rewards import RewardConfig, format_ok, group_relative_advantages, spatial_terms, trajectory_terms
from sim2d3d.rewards import trl
from sim2d3d.rewards.rlvr import distance_score

GT_BOX = [300.0, 300.0, 700.0, 700.0]
GT_TRACE = [[100.0, 200.0], [300.0, 350.0], [500.0, 400.0], [700.0, 300.0]]


def box_answer(box, think="the handle"):
    return f'<think>{think}</think><answer>{{"bbox_2d": [{", ".join(f"{v:g}" for v in box)}]}}</answer>'


def trace_answer(points, think="move right"):
    pts = ", ".join(f"[{x:g}, {y:g}]" for x, y in points)
    return f"<think>{think}</think><answer>[{pts}]</answer>"


def shifted(points, dx, dy=0.0):
    return [[x + dx, y + dy] for x, y in points]


# --- maxima -----------------------------------------------------------------------------------
def test_perfect_answers_get_the_maximum():
    s = spatial_terms(box_answer(GT_BOX), GT_BOX)
    assert s == {"r_format": 1.0, "r_aff": 1.0, "total": 2.0}
    t = trajectory_terms(trace_answer(GT_TRACE), GT_TRACE)
    assert t["r_format"] == 1.0 and t["r_dfd"] == t["r_hd"] == t["r_rmse"] == t["r_end"] == 1.0
    assert t["r_path"] == 3.0 and t["total"] == 5.0
    cfg = RewardConfig(w_format=0.5, w_aff=2.0, w_dfd=0.2, w_hd=0.3, w_rmse=0.5, w_end=2.0)
    assert spatial_terms(box_answer(GT_BOX), GT_BOX, cfg)["total"] == pytest.approx(2.5)
    assert trajectory_terms(trace_answer(GT_TRACE), GT_TRACE, cfg)["total"] == pytest.approx(0.5 + 1.0 + 2.0)


# --- monotonicity -----------------------------------------------------------------------------
def test_spatial_reward_strictly_decreases_with_shift():
    shifts = [0, 5, 20, 50, 100, 200, 300, 390]  # the box is 400 wide: overlap until 400
    rewards = [spatial_terms(box_answer(np.add(GT_BOX, [d, 0, d, 0])), GT_BOX)["total"] for d in shifts]
    assert all(a > b for a, b in zip(rewards, rewards[1:])), rewards
    assert spatial_terms(box_answer(np.add(GT_BOX, [450, 0, 450, 0]) - [0, 0, 200, 0]), GT_BOX)["r_aff"] == 0.0


@pytest.mark.parametrize("direction", [(1, 0), (0, 1), (-0.6, 0.8)])
def test_trajectory_reward_strictly_decreases_with_shift(direction):
    shifts = [0, 2, 10, 30, 60, 100, 150, 200, 300, 450, 600]
    totals, terms = [], []
    for d in shifts:
        t = trajectory_terms(trace_answer(shifted(GT_TRACE, d * direction[0], d * direction[1])), GT_TRACE,
                             RewardConfig())
        totals.append(t["total"])
        terms.append(t)
    assert all(a > b for a, b in zip(totals, totals[1:])), totals
    for key in ("r_dfd", "r_hd", "r_rmse", "r_end"):
        vals = [t[key] for t in terms]
        assert all(a > b for a, b in zip(vals, vals[1:])), (key, vals)


def test_distance_rewards_separate_the_real_error_range():
    # published errors are tens to hundreds of units: rewards must still differ clearly there
    cfg = RewardConfig()
    for scale in (cfg.scale_dfd, cfg.scale_hd, cfg.scale_rmse):
        vals = [distance_score(d, scale) for d in (25, 50, 100, 150, 200, 300)]
        assert all(a - b > 0.03 for a, b in zip(vals, vals[1:])), vals
        assert 0.2 < distance_score(150, scale) < 0.6
    assert distance_score(200, 200) == pytest.approx(math.exp(-1))
    assert distance_score(math.inf, 200) == 0.0 and distance_score(-5, 200) == 1.0
    # R_end = exp(-k d^2) with d in [0,1000) units, k = 1/200^2
    t = trajectory_terms(trace_answer(GT_TRACE[:-1] + [[700, 400]]), GT_TRACE)
    assert t["r_end"] == pytest.approx(math.exp(-(100.0**2) / 200.0**2))
    assert t["r_end"] == pytest.approx(math.exp(-cfg.end_k * 100.0**2))


# --- the seed's bugs: keep these guards -------------------------------------------------------
def test_partial_box_gets_partial_iou_reward_seed_regression():
    """The seed's public IoU reward always returned 0 (a regex with no capture groups)."""
    pred = [500.0, 300.0, 900.0, 700.0]  # half overlapping
    r = spatial_terms(box_answer(pred), GT_BOX)
    assert 0.0 < r["r_aff"] < 1.0
    assert r["r_aff"] == pytest.approx(200 * 400 / (400 * 400 * 2 - 200 * 400))
    assert r["total"] == pytest.approx(1.0 + r["r_aff"])


def test_partly_right_trace_gets_nonzero_dfd_reward_seed_regression():
    """The seed's public DFD reward term always returned 0 (a scalar unpacked as a tuple)."""
    pred = GT_TRACE[:2] + [[520.0, 460.0], [760.0, 380.0]]
    t = trajectory_terms(trace_answer(pred), GT_TRACE)
    assert 0.0 < t["r_dfd"] < 1.0 and 0.0 < t["r_hd"] < 1.0 and 0.0 < t["r_rmse"] < 1.0
    assert t["r_dfd"] == pytest.approx(math.exp(-100.0 / 200.0))  # DFD = |(760,380)-(700,300)| = 100


def _path_sum(t) -> float:
    return t["r_dfd"] + t["r_hd"] + t["r_rmse"]


def test_repeated_first_point_gets_a_finite_low_reward_seed_regression():
    """The seed's RMSE was NaN for a repeated first point, and max(-1, min(1, nan)) gave it the top reward 1.

    Both traces are straight and parallel, 300 units apart, each ground-truth point straight above
    a predicted one, so DFD = HD = endpoint = 300 on the raw points and, after arc-length
    resampling, every point pair is 300 apart: RMSE = 300, whatever the repeated point does.
    """
    gt = [[100.0, 100.0], [300.0, 100.0], [500.0, 100.0], [700.0, 100.0]]
    pred = [[100.0, 400.0], [100.0, 400.0], [300.0, 400.0], [500.0, 400.0], [700.0, 400.0]]
    t = trajectory_terms(trace_answer(pred), gt)
    assert all(math.isfinite(v) for v in t.values())
    assert t["r_rmse"] == pytest.approx(math.exp(-300.0 / 150.0))
    assert t["r_dfd"] == pytest.approx(math.exp(-300.0 / 200.0))
    assert t["r_hd"] == pytest.approx(math.exp(-300.0 / 200.0))
    assert t["r_end"] == pytest.approx(math.exp(-(300.0**2) / 200.0**2))
    assert t["total"] < 1.0 + 1.0  # format 1 + a small path reward, far from the maximum 5
    # the same repeat on the ground-truth side, and in the truncating RMSE mode
    for cfg_gt, cfg in ((pred, RewardConfig()), (gt, RewardConfig(rmse_mode="truncate"))):
        other = gt if cfg_gt is pred else pred
        t2 = trajectory_terms(trace_answer(other), cfg_gt, cfg)
        assert all(math.isfinite(v) for v in t2.values()) and _path_sum(t2) < 0.8


@pytest.mark.parametrize(
    "points",
    [
        [[600.0, 800.0]] * 3,  # every point equal (a zero-length curve)
        [[600.0, 800.0]] * 10,
        [[600.0, 800.0], [600.0, 800.0], [900.0, 900.0]],
    ],
)
def test_degenerate_traces_get_finite_low_rewards(points):
    t = trajectory_terms(trace_answer(points), GT_TRACE)
    assert all(math.isfinite(v) for v in t.values())
    assert t["r_format"] == 1.0 and _path_sum(t) < 0.5 and t["total"] < 2.0
    # a constant trace is compared as its point: HD = the farthest ground-truth point from it
    far = max(math.dist(points[0], g) for g in GT_TRACE)
    if all(p == points[0] for p in points):
        assert t["r_hd"] == pytest.approx(math.exp(-far / 200.0))


def test_two_point_trace_is_a_format_failure_with_a_finite_distance_reward():
    t = trajectory_terms(trace_answer([[600.0, 800.0], [900.0, 900.0]]), GT_TRACE)
    assert t["r_format"] == 0.0 and all(math.isfinite(v) for v in t.values()) and t["total"] < 0.5


@pytest.mark.parametrize(
    "answer",
    [
        "<think>x</think><answer>[[100, 200], [nan, 350], [500, 400]]</answer>",
        "<think>x</think><answer>[[100, 200], [NaN, 350], [500, 400], [700, 300]]</answer>",
        "<think>x</think><answer>[[100, 200], [300, inf], [500, 400]]</answer>",
        "<think>x</think><answer>[[1e400, 200], [300, 350], [500, 400]]</answer>",
    ],
)
def test_nan_or_infinite_coordinates_get_no_reward(answer):
    """A non-finite coordinate is never a near-perfect answer (its other points are the ground truth's)."""
    t = trajectory_terms(answer, GT_TRACE)
    assert all(math.isfinite(v) for v in t.values())
    assert t["r_format"] == 0.0 and t["total"] == 0.0
    r = trl.trajectory_reward([answer], gt_trace=[GT_TRACE])
    assert r == [0.0]


def test_answer_identical_to_a_ground_truth_leaving_the_image_gets_the_maximum():
    """The parser clips an answer just beyond the border to the image; the ground truth is clipped the same way."""
    px = dict(image_size=(640, 480), convention="pixels", gt_convention="pixels")
    box = [600.0, 400.0, 645.0, 484.0]  # 5 px right of and 4 px below the 640x480 image (within the 1 % tolerance)
    r = spatial_terms(box_answer(box), box, **px)
    assert r["r_aff"] == 1.0 and r["total"] == 2.0
    trace = [[560.0, 300.0], [600.0, 470.0], [644.0, 483.0]]
    t = trajectory_terms(trace_answer(trace), trace, **px)
    assert t["total"] == pytest.approx(5.0) and t["r_end"] == pytest.approx(1.0)


def test_ambiguous_auto_completions_are_read_in_the_configured_convention():
    """A 640x480 pixel box fits [0,1000) too: ``auto`` reads it in the config's convention, not [0,1000)."""
    box = [577.0, 224.0, 638.0, 310.0]  # RoboBrain 2.0 style pixels
    px = dict(image_size=(640, 480), convention="auto", gt_convention="pixels")
    assert spatial_terms(box_answer(box), box, RewardConfig(convention="pixels"), **px)["r_aff"] == 1.0
    # read as [0,1000) it is the box [577, 224, 638, 310] units against [901.6, 466.7, 996.9, 645.8]: no overlap
    assert spatial_terms(box_answer(box), box, RewardConfig(), **px)["r_aff"] == 0.0


# --- format -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text,kind,ok",
    [
        (box_answer(GT_BOX), "affordance", True),
        ("  " + box_answer(GT_BOX) + "\n", "affordance", True),
        ('<answer>{"bbox_2d": [1, 2, 3, 4]}</answer>', "affordance", False),  # no think
        ("<think>x</think> [1, 2, 3, 4]", "affordance", False),  # no answer tags
        (box_answer(GT_BOX) + " trailing", "affordance", False),
        ("<think>x</think>between<answer>[1, 2, 3, 4]</answer>", "affordance", False),
        ("<think>x</think><answer>[1, 2, 3]</answer>", "affordance", False),
        ("<think>x</think><answer>no box</answer>", "affordance", False),
        (box_answer(GT_BOX) + box_answer(GT_BOX), "affordance", False),  # two blocks
        ("<think>x</think><answer>[1, 2, 3000, 4]</answer>", "affordance", True),  # structure fine, range is not format
        (trace_answer(GT_TRACE[:3]), "trajectory", True),
        (trace_answer([[i * 10, i * 10] for i in range(10)]), "trajectory", True),
        (trace_answer(GT_TRACE[:2]), "trajectory", False),  # 2 points
        (trace_answer([[i * 10, i * 10] for i in range(11)]), "trajectory", False),  # 11 points
        (box_answer(GT_BOX), "trajectory", False),
        ('<think>x</think><answer>{"box": [1, 2, 3, 4], "trace": [[1, 2], [3, 4], [5, 6]]}</answer>', "both", True),
        (None, "affordance", False),
    ],
)
def test_format(text, kind, ok):
    assert format_ok(text, kind) is ok


def test_format_point_limits_configurable():
    cfg = RewardConfig(min_points=2, max_points=4)
    assert format_ok(trace_answer(GT_TRACE[:2]), "trajectory", cfg)
    assert not format_ok(trace_answer(GT_TRACE + [[1, 1]]), "trajectory", cfg)


def test_garbage_gets_zero():
    assert spatial_terms("garbage", GT_BOX)["total"] == 0.0
    assert trajectory_terms("garbage", GT_TRACE)["total"] == 0.0
    assert trajectory_terms(None, GT_TRACE)["total"] == 0.0


# --- TRL callables ----------------------------------------------------------------------------
def test_trl_signature_strings_and_messages():
    good, half = box_answer(GT_BOX), box_answer([500, 300, 900, 700])
    cols = dict(gt_box=[GT_BOX, GT_BOX, GT_BOX], prompts=["p"] * 3, completion_ids=[[1]] * 3, trainer_state=None)
    as_str = trl.spatial_reward([good, half, "junk"], **cols)
    as_msgs = trl.spatial_reward(
        [[{"role": "assistant", "content": good}],
         [{"role": "assistant", "content": [{"type": "text", "text": half}]}],
         [{"role": "assistant", "content": "junk"}]],
        **cols,
    )
    assert as_str == as_msgs
    assert as_str[0] == 2.0 and 1.0 < as_str[1] < 2.0 and as_str[2] == 0.0
    assert all(isinstance(v, float) for v in as_str)
    assert trl.affordance_reward([good, half], gt_box=[GT_BOX, GT_BOX]) == [1.0, pytest.approx(as_str[1] - 1.0)]
    assert trl.spatial_reward.__name__ == "spatial_reward"


def test_trl_trajectory_terms_and_columns():
    comps = [trace_answer(GT_TRACE), trace_answer(shifted(GT_TRACE, 50))]
    cols = dict(gt_trace=[GT_TRACE, GT_TRACE])
    total = trl.trajectory_reward(comps, **cols)
    parts = [trl.trajectory_format_reward(comps, **cols), trl.path_reward(comps, **cols), trl.endpoint_reward(comps, **cols)]
    assert total == pytest.approx([sum(p[i] for p in parts) for i in range(2)])
    path = trl.path_reward(comps, **cols)
    assert path == pytest.approx([sum(f(comps, **cols)[i] for f in (trl.dfd_reward, trl.hd_reward, trl.rmse_reward))
                                  for i in range(2)])
    assert total[0] == 5.0 and total[1] < 5.0
    assert trl.dfd_reward(comps, **cols)[1] == pytest.approx(math.exp(-50 / 200))


def test_trl_pixel_ground_truth_and_sharerobot_boxes():
    size = [640, 480]
    gt_px = {"x": 192, "y": 144, "width": 256, "height": 192}  # = [300, 300, 700, 700] canonical
    r = trl.affordance_reward([box_answer(GT_BOX)], gt_box=[gt_px], image_size=[size], gt_convention=["pixels"])
    assert r == [pytest.approx(1.0)]
    ans_px = box_answer([192, 144, 448, 336])
    r = trl.affordance_reward([ans_px], gt_box=[GT_BOX], image_size=[size], convention=["pixels"])
    assert r == [pytest.approx(1.0)]


def test_trl_not_applicable_and_format_dispatch():
    comps = [box_answer(GT_BOX), trace_answer(GT_TRACE)]
    cols = dict(gt_box=[GT_BOX, None], gt_trace=[None, GT_TRACE])
    assert trl.spatial_reward(comps, **cols) == [2.0, None]
    assert trl.trajectory_reward(comps, **cols) == [None, 5.0]
    assert trl.format_reward(comps, **cols) == [1.0, 1.0]
    assert trl.format_reward(comps, task=["trajectory", "affordance"], **cols) == [0.0, 0.0]
    with pytest.raises(ValueError):
        trl.spatial_reward(comps, gt_box=[GT_BOX])  # wrong column length
    with pytest.raises(ValueError):
        trl.make_reward("nope")


def test_make_reward_uses_config():
    strict = trl.make_reward("trajectory_format_reward", RewardConfig(max_points=3))
    comps = [trace_answer(GT_TRACE)]  # 4 points
    assert strict(comps, gt_trace=[GT_TRACE]) == [0.0]
    assert trl.trajectory_format_reward(comps, gt_trace=[GT_TRACE]) == [1.0]


# --- advantages -------------------------------------------------------------------------------
def test_group_relative_advantages():
    r = [1.0, 2.0, 3.0, 4.0, 5.0, 5.0, 5.0, 5.0]
    a = group_relative_advantages(r, 4, eps=0.0 + 1e-12)
    g1 = np.array([1.0, 2.0, 3.0, 4.0])
    std1 = math.sqrt(sum((x - 2.5) ** 2 for x in g1) / 3)  # sample std, as TRL
    np.testing.assert_allclose(a[:4], (g1 - 2.5) / std1, rtol=1e-9)
    np.testing.assert_allclose(a[4:], 0.0)
    a0 = group_relative_advantages(r, 4, eps=0.0 + 1e-12, ddof=0)
    np.testing.assert_allclose(a0[:4], (g1 - 2.5) / math.sqrt(1.25), rtol=1e-9)
    assert abs(a[:4].sum()) < 1e-9
    np.testing.assert_allclose(group_relative_advantages([3.0], 1), [0.0])
    with pytest.raises(ValueError):
        group_relative_advantages(r, 3)


def test_advantages_leave_out_rewards_that_are_not_applicable():
    """None / NaN / inf (SimReward's error_reward=None) get advantage 0; the group's others are ranked among
    themselves as if it were not there; bad arguments are one error naming them."""
    a = group_relative_advantages([1.0, None, 3.0, float("nan"), 2.0, 2.0, float("inf"), None], 4)
    np.testing.assert_allclose(a[:4], np.r_[group_relative_advantages([1.0, 3.0], 2)[0], 0.0,
                                            group_relative_advantages([1.0, 3.0], 2)[1], 0.0])
    np.testing.assert_allclose(a[4:], 0.0)
    assert np.isfinite(group_relative_advantages([None, None], 2)).all()
    np.testing.assert_allclose(group_relative_advantages([5.0, None], 2), [0.0, 0.0])  # one known: no spread
    for bad in ({"group_size": 2.5}, {"group_size": True}, {"group_size": 0}, {"eps": 0.0}, {"eps": float("nan")},
                {"ddof": 2}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            group_relative_advantages([1.0, 2.0], **{"group_size": 2, **bad})
