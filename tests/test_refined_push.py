"""`execution.assist=refined` pushes: the contact point and direction come from the block the depth
shows, the target (the trace's last point) stays the answer's."""

import numpy as np
import pytest

from skill_lifts import ROBOT, synthetic_lift
from sim2d3d.config import load_config
from sim2d3d.lift import CameraView, lift_answer
from sim2d3d.lift.refine import refined_lift
from sim2d3d.parsing.coords import pixels_to_canonical
from sim2d3d.pipeline import run_episode
from sim2d3d.skills import get_skill
from sim2d3d.skills.push import PushParams

W, H, F, CAM_Z = 320, 240, 400.0, 1.0  # top-down camera 1 m over the table (z = 0): 2.5 mm per px there
P = PushParams()


def _view(block_px, height):
    """Depth of a block (x0, y0, x1, y1 [px], `height` [m]) on the table, seen straight from above."""
    K = np.array([[F, 0, W / 2], [0, F, H / 2], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # camera z down, image y along world -y
    T[2, 3] = CAM_Z
    depth = np.full((H, W), CAM_Z)
    x0, y0, x1, y1 = block_px
    depth[y0:y1, x0:x1] = CAM_Z - height
    return CameraView(depth, K, T)


def _world_xy(u, v, z):
    """Table point (x, y) [m] under pixel (u, v) at height z."""
    return np.array([(u - W / 2) / F * (CAM_Z - z), -(v - H / 2) / F * (CAM_Z - z)])


def _canon(points_px):
    return pixels_to_canonical(np.asarray(points_px, float).reshape(-1, 2), (W, H))


@pytest.mark.parametrize("target_px", [(250.0, 60.0), (60.0, 200.0), (260.0, 150.0)])
def test_a_noisy_box_pushes_from_behind_the_blocks_centre_towards_the_answers_target(target_px):
    block, height = (150, 110, 168, 128), 0.04  # 18 px: a 4.3 cm block top
    view = _view(block, height)
    noisy = _canon([[156, 117], [178, 135]]).ravel()  # 6-10 px off, a third of it beside the block
    trace = _canon([[140, 125], [200, 100], target_px])  # a sloppy start, a mid point, the model's target
    push = get_skill("push")
    lift = refined_lift(view, noisy, trace, min_height_m=push.refine_box_min_height_m)
    sp = push.plan(lift, {}, ROBOT, assist="refined")
    assert sp.failure == "none" and "refined_box" in lift.flags
    z = P.push_height_m
    centre = _world_xy((block[0] + block[2]) / 2, (block[1] + block[3]) / 2, height)
    target = _world_xy(*target_px, z)  # where the last pixel's ray meets the pushing plane
    d = (target - centre) / np.linalg.norm(target - centre)
    half = (block[2] - block[0]) / 2 * (CAM_Z - height) / F
    behind = half + P.finger_half_thickness_m + P.clearance_m
    start = centre - d * behind
    down, pushed = sp.plan[1].position, sp.plan[2].position
    off = down[:2] - centre
    assert abs(off[0] * d[1] - off[1] * d[0]) < 1e-3  # on the line through the block's centre to the target
    assert abs(-off @ d - behind) < 3e-3  # behind it by its half extent (less the px rim the depth edge takes)
    np.testing.assert_allclose(pushed[:2], target, atol=1e-6)  # the target is the answer's, untouched
    literal = push.plan(lift_answer(view, noisy, trace), {}, ROBOT)  # the box as given: started beside the line
    assert np.linalg.norm(literal.plan[1].position[:2] - start) > 4e-3


def test_the_refined_push_centres_on_the_top_face_not_the_upper_side_wall():
    """A block's top face (centre (0.5, 0.05), 4.5 cm high) and the upper part of its side wall facing the
    camera (+x), 3.45-3.95 cm high, pushed along +y: the literal top face (above 75 % of the height) takes
    the wall in and pushes along a line beside the centre; refined (above 90 %, as a refined grasp) through it."""
    z = P.push_height_m
    trace = [[0.5, -0.01, z], [0.5, 0.08, z], [0.5, 0.17, z]]
    lift = synthetic_lift((0.5, 0.05), 0.045, (0.0225, 0.0225), trace)
    top = lift.box_points_world[lift.box_points_world[:, 2] == 0.045]
    zs, ys = np.meshgrid(np.arange(0.0345, 0.0396, 0.0015), np.arange(-0.0225, 0.0226, 0.003))
    wall = np.column_stack([np.full(zs.size, 0.5225), 0.05 + ys.ravel(), zs.ravel()])
    lift = lift._replace(box_points_world=np.vstack([lift.box_points_world, wall]), flags=("refined_box",))
    push = get_skill("push")
    literal, refined = push.plan(lift, {}, ROBOT), push.plan(lift, {}, ROBOT, assist="refined")
    centre = top[:, :2].mean(axis=0)
    assert literal.plan[1].position[0] > centre[0] + 0.002  # the push line pulled towards the wall
    np.testing.assert_allclose(refined.plan[1].position[0], centre[0], atol=1e-9)  # through the top face's centre
    assert refined.plan[1].position[1] < centre[1] - 0.0225 - P.finger_half_thickness_m  # behind it
    np.testing.assert_allclose(refined.plan[2].position[:2], [0.5, 0.17], atol=1e-6)  # the answer's target


SHIFTED = ["policy=oracle", "policy.error=shift_box", "policy.error_px=20"]


def _succeeded(seed, assist):
    # the 20 px shift was calibrated on front's pixel scale (from near, ~1.6x finer, it is ~12 mm: too little to miss)
    cfg = load_config(["scene=push_to_target", f"seed={seed}", "camera=front", *SHIFTED, f"execution.assist={assist}"])
    return run_episode(cfg, pictures=False).result.success


def test_a_box_shifted_20_px_off_the_block_still_pushes_it_to_the_target_when_refined():
    # seeds where the literal push (the box's points as given) misses: 11 of 20 dev seeds (5000:5020) at 20 px;
    # the refined one missed none of them
    seeds = (5005, 5007, 5013, 5016)
    refined = sum(_succeeded(s, "refined") for s in seeds)
    literal = sum(_succeeded(s, "literal") for s in seeds)
    assert refined >= 3 and literal <= 2, (refined, literal)


def test_at_10_px_gaussian_error_the_refined_push_puts_the_block_where_the_answer_says():
    """Success at 10 px is bounded by the answer's own target (its last point, ~3-4 cm off on the table
    per 10 px); what refinement owns is the rest: the block ends where the plan, from the depth-found
    block to the answer's target, sends it (TCP stop + the block's half size and the fingers' along the push)."""
    from sim2d3d.pipeline.rounds import EpisodeSession

    near = 0
    seeds = range(5000, 5006)
    for seed in seeds:
        cfg = load_config(["scene=push_to_target", f"seed={seed}", "policy=oracle", "policy.error=gaussian",
                           "policy.error_px=10", "execution.assist=refined"])
        with EpisodeSession(cfg) as s:
            while not s.done:
                s.step()
            path, st = s.played[0].steps.plan.path_world, s.episode.state
            d = (path[-1, :2] - path[0, :2]) / np.linalg.norm(path[-1, :2] - path[0, :2])
            sent = path[-1, :2] + d * (st.block_size[0] / 2 + P.finger_half_thickness_m)
            near += np.linalg.norm(s.episode.data.xpos[st.block_body, :2] - sent) <= 0.015
            s.finish(False)
    assert near >= 5, near
