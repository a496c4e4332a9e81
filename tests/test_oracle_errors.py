"""The oracle's error families (policy.error / policy.error_px): each changes the answer as documented
in sim2d3d.policies.errors, checked against independent geometry; seeded; validated by the config."""

import subprocess
import sys

import numpy as np
import pytest

from sim2d3d.config import ORACLE_ERRORS, ConfigError, load_config, to_dict
from sim2d3d.parsing.coords import canonical_to_pixels, pixels_to_canonical
from sim2d3d.policies import ModelError, PolicyRequest, make_policy
from sim2d3d.policies.errors import FAMILIES, Answer2D, ErrorContext, NoDistractor, apply_error, family
from sim2d3d.prompts import get_preset
from sim2d3d.results.episode_id import EpisodeId
from sim2d3d.tasks.groundtruth import GroundTruth

SIZE = (640, 480)
BOX = np.array([[80.0, 90.0], [130.0, 140.0]])
TRACE = np.array([[100.0, 100.0], [150.0, 120.0], [200.0, 180.0], [260.0, 190.0], [300.0, 250.0]])
DISTRACTOR = np.array([[400.0, 300.0], [440.0, 350.0]])
USES_PX = [n for n, f in FAMILIES.items() if f.uses_px]


def _answer(name, m, seed=0, trace=TRACE, min_points=3, distractors=(DISTRACTOR,)) -> Answer2D:
    """The family's function itself, on pixel geometry."""
    rng = np.random.default_rng(seed)
    return family(name).apply(Answer2D(BOX.copy(), trace.copy()), float(m), rng, ErrorContext(min_points, distractors))


def _seg_dist(p, a, b) -> float:
    """Distance of point p to segment a-b (independent of the module under test)."""
    ab, ap = b - a, p - a
    t = 0.0 if not ab.any() else min(1.0, max(0.0, float(ap @ ab) / float(ab @ ab)))
    return float(np.linalg.norm(p - (a + t * ab)))


def _length(trace) -> float:
    return float(sum(np.hypot(*(b - a)) for a, b in zip(trace[:-1], trace[1:])))


def test_families_are_the_config_names():
    assert tuple(FAMILIES) == ORACLE_ERRORS


def test_offset_moves_box_and_trace_by_one_vector_of_length_m():
    out = _answer("offset", 7.5)
    moves = np.vstack([out.box - BOX, out.trace - TRACE])
    assert np.allclose(moves, moves[0]) and np.isclose(np.hypot(*moves[0]), 7.5)


def test_shift_box_moves_the_box_alone():
    out = _answer("shift_box", 12.0)
    move = out.box - BOX
    assert np.allclose(move, move[0]) and np.isclose(np.hypot(*move[0]), 12.0)
    assert np.array_equal(out.trace, TRACE)


def test_endpoint_moves_only_the_last_point_by_m():
    out = _answer("endpoint", 9.0)
    assert np.array_equal(out.trace[:-1], TRACE[:-1]) and np.array_equal(out.box, BOX)
    assert np.isclose(np.hypot(*(out.trace[-1] - TRACE[-1])), 9.0)


@pytest.mark.parametrize("seed", range(4))
def test_scale_keeps_the_pivot_and_rays_and_moves_the_farthest_point_by_m(seed):
    out = _answer("scale", 20.0, seed)
    pivot = TRACE[0]
    assert np.array_equal(out.trace[0], pivot) and np.array_equal(out.box, BOX)
    before, after = TRACE[1:] - pivot, out.trace[1:] - pivot
    ratio = np.linalg.norm(after, axis=1) / np.linalg.norm(before, axis=1)
    assert np.allclose(ratio, ratio[0])  # one factor
    assert np.allclose(before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0], 0, atol=1e-9)  # on their rays
    far = np.argmax(np.linalg.norm(before, axis=1))
    assert np.isclose(np.linalg.norm(out.trace[1:][far] - TRACE[1:][far]), 20.0)


def test_scale_grows_or_shrinks_and_a_shrink_past_the_pivot_collapses_onto_it():
    r = np.linalg.norm(TRACE - TRACE[0], axis=1).max()
    kinds = set()
    for seed in range(20):
        out = _answer("scale", 1e4, seed)
        if np.allclose(out.trace, TRACE[0]):
            kinds.add("collapsed")
        else:
            assert np.allclose(out.trace - TRACE[0], (TRACE - TRACE[0]) * (1 + 1e4 / r))
            kinds.add("grown")
    assert kinds == {"collapsed", "grown"}


@pytest.mark.parametrize("seed", range(4))
def test_rotation_keeps_distances_to_the_pivot_and_the_farthest_arc_is_m(seed):
    out = _answer("rotation", 15.0, seed)
    pivot = TRACE[0]
    before, after = TRACE[1:] - pivot, out.trace[1:] - pivot
    r_before, r_after = np.linalg.norm(before, axis=1), np.linalg.norm(after, axis=1)
    assert np.allclose(r_before, r_after) and np.array_equal(out.trace[0], pivot)
    angles = np.arctan2(after[:, 1], after[:, 0]) - np.arctan2(before[:, 1], before[:, 0])
    angles = (angles + np.pi) % (2 * np.pi) - np.pi
    assert np.allclose(angles, angles[0])  # one rotation
    assert np.isclose(abs(angles[0]) * r_before.max(), 15.0)  # the arc of the farthest point


def test_reverse_reverses_the_order():
    out = _answer("reverse", 0.0)
    assert np.array_equal(out.trace, TRACE[::-1]) and np.array_equal(out.box, BOX)


@pytest.mark.parametrize("m", [0.5, 10.0, 30.0, 1e4])
def test_drop_points_keeps_ends_and_every_dropped_point_within_m(m):
    out = _answer("drop_points", m, min_points=2)
    idx = [int(np.flatnonzero((TRACE == p).all(axis=1))[0]) for p in out.trace]  # a subsequence of the original
    assert idx == sorted(idx) and idx[0] == 0 and idx[-1] == len(TRACE) - 1
    for p in TRACE:
        assert min(_seg_dist(p, a, b) for a, b in zip(out.trace[:-1], out.trace[1:])) <= m + 1e-9
    if m == 0.5:
        assert len(out.trace) == len(TRACE)  # every interior point is farther than 0.5 px from its chord
    if m == 1e4:
        assert len(out.trace) == 2


def test_drop_points_keeps_the_presets_fewest_points():
    out = _answer("drop_points", 1e4, min_points=3)  # the tolerance halves until 3 points or more remain
    assert 3 <= len(out.trace) < len(TRACE)
    collinear = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])  # dropping any point is no change at all
    assert np.array_equal(_answer("drop_points", 5.0, trace=collinear, min_points=3).trace, collinear)


@pytest.mark.parametrize("m", [5.0, 60.0, 150.0])
def test_truncate_keeps_a_prefix_shorter_by_m(m):
    out = _answer("truncate", m)
    k = len(out.trace) - 1
    assert np.array_equal(out.trace[:k], TRACE[:k])  # the points before the cut, unchanged
    assert np.isclose(_length(out.trace), _length(TRACE) - m)
    end = out.trace[-1]  # the cut lies on the original path, on the segment after the last point kept
    assert np.isclose(_seg_dist(end, TRACE[k - 1], TRACE[k]), 0.0, atol=1e-9)


def test_truncate_to_nothing_keeps_min_points_at_the_start():
    out = _answer("truncate", 1e4, min_points=3)
    assert out.trace.shape == (3, 2) and np.allclose(out.trace, TRACE[0])
    short = _answer("truncate", _length(TRACE) - 10.0, min_points=3)  # the cut inside the first segment
    assert len(short.trace) == 3 and np.isclose(_length(short.trace), 10.0)
    assert all(_seg_dist(p, TRACE[0], TRACE[1]) < 1e-9 for p in short.trace)


def test_wrong_object_answers_the_distractor():
    out = _answer("wrong_object", 0.0)
    assert np.array_equal(out.box, DISTRACTOR)
    move = out.trace - TRACE
    assert np.allclose(move, DISTRACTOR.mean(axis=0) - BOX.mean(axis=0))
    with pytest.raises(NoDistractor, match="n_distractors"):
        _answer("wrong_object", 0.0, distractors=())


def test_gaussian_moves_every_point():
    out = _answer("gaussian", 5.0)
    assert (np.linalg.norm(out.trace - TRACE, axis=1) > 0).all() and (np.linalg.norm(out.box - BOX, axis=1) > 0).all()


@pytest.mark.parametrize("name", USES_PX)
def test_zero_magnitude_is_the_ground_truth_bitwise(name):
    box_c = pixels_to_canonical(BOX, SIZE).ravel()
    trace_c = pixels_to_canonical(TRACE, SIZE)
    box, trace = apply_error(name, 0.0, box_c, trace_c, SIZE, np.random.default_rng(0))
    assert box is box_c and trace is trace_c


def test_changed_parts_are_clipped_to_the_image_untouched_parts_kept():
    box_c = pixels_to_canonical(BOX, SIZE).ravel()
    trace_c = pixels_to_canonical(TRACE, SIZE)
    box, trace = apply_error("shift_box", 500.0, box_c, trace_c, SIZE, np.random.default_rng(1))
    assert trace is trace_c
    assert (box >= 0).all() and (box <= 1000).all()
    assert np.allclose(canonical_to_pixels(box.reshape(2, 2), SIZE), np.clip(_answer("shift_box", 500.0, 1).box,
                                                                              0, [[640, 480]]))


# --- through the policy: prompts, seeds, noise_px ------------------------------------------------

def _gt(distractors=(DISTRACTOR,)):
    return GroundTruth(pixels_to_canonical(BOX, SIZE).ravel(), pixels_to_canonical(TRACE, SIZE), SIZE,
                       tuple(pixels_to_canonical(d, SIZE).ravel() for d in distractors))


def _texts(overrides, seed=0, preset="default", gt=None):
    policy = make_policy(load_config(["policy=oracle", f"policy.preset={preset}", *overrides]).policy)
    prompts = get_preset(preset).build("Pick up the block", np.zeros((SIZE[1], SIZE[0], 3), np.uint8))
    return policy.respond([PolicyRequest(p, gt or _gt(), EpisodeId("put_in_bowl", seed)) for p in prompts])


@pytest.mark.parametrize("name", USES_PX)
def test_zero_magnitude_answers_as_the_plain_oracle(name):
    assert _texts([f"policy.error={name}", "policy.error_px=0", "policy.noise_px=3"]) == _texts(["policy.noise_px=3"])


@pytest.mark.parametrize("seed", [0, 7])
def test_gaussian_is_noise_px(seed):
    assert _texts(["policy.error=gaussian", "policy.error_px=8"], seed) == _texts(["policy.noise_px=8"], seed)


@pytest.mark.parametrize("name", ["gaussian", "offset", "shift_box", "endpoint", "scale", "rotation", "wrong_object"])
def test_seeded_same_seed_same_answer_other_seeds_differ(name):
    gt = _gt((DISTRACTOR, DISTRACTOR + [200.0, -150.0]))
    args = [f"policy.error={name}", "policy.error_px=10"]
    assert _texts(args, 3, gt=gt) == _texts(args, 3, gt=gt)
    answers = {tuple(_texts(args, s, gt=gt)) for s in range(8)}
    assert len(answers) > 1


def test_a_two_call_preset_gets_one_systematic_error_in_both_prompts():
    texts = _texts(["policy.error=offset", "policy.error_px=40"], preset="qwen2_5_vl")
    assert len(texts) == 2
    parsed = get_preset("qwen2_5_vl").parse(texts, SIZE)
    box, trace = parsed.box, parsed.trace
    move_box = canonical_to_pixels(box.reshape(2, 2), SIZE) - BOX
    move_trace = canonical_to_pixels(trace, SIZE) - TRACE
    assert np.allclose(move_box, move_trace[0], atol=1.0) and np.allclose(move_trace, move_trace[0], atol=1.0)


def test_wrong_object_without_a_distractor_is_a_model_error():
    (answer,) = _texts(["policy.error=wrong_object"], gt=_gt(()))
    assert isinstance(answer, ModelError) and answer.kind == "no_distractor"


# --- config, CLI, sweep --------------------------------------------------------------------------

@pytest.mark.parametrize("bad, named", [("policy.error=gausian", "wrong_object, truncate"),
                                        ("policy.error_px=-1", ">= 0"), ("policy.error_px=nan", ">= 0")])
def test_bad_values_are_config_errors_naming_the_valid_ones(bad, named):
    with pytest.raises(ConfigError, match=named):
        load_config([bad])


def test_cli_bad_family_exits_2_with_the_families():
    r = subprocess.run([sys.executable, "-m", "sim2d3d.run", "policy.error=offst"], capture_output=True, text=True)
    assert r.returncode == 2 and ", ".join(ORACLE_ERRORS) in r.stderr


def test_sweep_over_families_and_magnitudes(tmp_path):
    from sim2d3d.sweep.config import make_plan

    plan = make_plan(["scenes=[wipe_table]", "seeds=0:2", "policy.error=[offset,rotation]",
                      "policy.error_px=[0,5,10]", f"out={tmp_path}"])
    assert plan.swept_keys == ("policy.error", "policy.error_px") and len(plan.specs) == 12
    assert "wipe_table/seed=1/policy.error=rotation/policy.error_px=5.0" in {s.key for s in plan.specs}
    with pytest.raises(ConfigError, match="drop_points"):
        make_plan(["scenes=[wipe_table]", "seeds=0:2", "policy.error=[offset,rotaton]", f"out={tmp_path}"])


# --- full episodes (a few) -----------------------------------------------------------------------

def test_distractor_boxes_hold_the_distractors_projection():
    from sim2d3d.camera import project
    from sim2d3d.pipeline.observe import prepare

    prep = prepare(load_config(["scene=put_in_bowl", "seed=0"]))
    prep.renderer.close()
    placed = prep.episode.state.distractors
    boxes = prep.ground_truth.distractor_boxes
    assert len(placed) >= 1 and len(boxes) == len(placed)
    for d, box in zip(placed, boxes):  # the distractor's centre on the table projects inside its box
        px, _ = project(np.array([[d.xy[0], d.xy[1], 0.01]]), prep.K, prep.T_world_cam)
        x0, y0, x1, y1 = canonical_to_pixels(box.reshape(2, 2), prep.image_size).ravel()
        assert x0 <= px[0, 0] <= x1 and y0 <= px[0, 1] <= y1


def test_episodes_record_the_error_and_answer_with_it():
    from sim2d3d.pipeline import run_episode

    cfg = load_config(["scene=put_in_bowl", "seed=1", "policy.error=offset", "policy.error_px=6"])
    rec = run_episode(cfg, config_dict=to_dict(cfg), pictures=False).result
    assert rec.config["policy"]["error"] == "offset" and rec.config["policy"]["error_px"] == 6.0
    size = rec.image_size
    move = canonical_to_pixels(np.asarray(rec.prediction.trace), size) - canonical_to_pixels(
        np.asarray(rec.ground_truth.trace), size)
    assert np.allclose(np.linalg.norm(move, axis=1), 6.0, atol=1.0)  # the answer's integers round by < 1 px
    peg = load_config(["scene=insert_round_peg", "seed=0", "scene.n_distractors=0", "policy.error=wrong_object"])  # no clutter
    rec = run_episode(peg, config_dict=to_dict(peg), pictures=False).result
    assert rec.failure == "model_error" and "no_distractor" in rec.failure_detail and not rec.success
