import numpy as np
import pytest

from sim2d3d.tasks.groundtruth import box_from_segmentation, densify, keypoints, rdp


def _point_segment_distance(p, a, b):
    ab = b - a
    t = 0.0 if not ab.any() else np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0, 1)
    return np.linalg.norm(p - (a + t * ab))


def test_box_from_segmentation_is_tight_in_continuous_pixels():
    seg = -np.ones((48, 64), dtype=np.int32)
    seg[10:20, 30:41] = 7
    seg[5, 5] = 3
    assert box_from_segmentation(seg, [7]).tolist() == [30, 10, 41, 20]
    assert box_from_segmentation(seg, [7, 3]).tolist() == [5, 5, 41, 20]
    assert box_from_segmentation(seg, [99]) is None


def test_rdp_keeps_corners_and_bounds_the_error():
    rng = np.random.default_rng(0)
    corners = np.array([[0, 0], [100, 0], [100, 50], [0, 50], [0, 100]], float)
    dense = densify(np.column_stack([corners, np.zeros(len(corners))]), 1.0)[:, :2]
    dense += rng.normal(0, 0.2, dense.shape)
    eps = 2.0
    kept = rdp(dense, eps)
    # every dense point is within eps of the simplified polyline (the RDP guarantee), brute force
    for p in dense:
        d = min(_point_segment_distance(p, a, b) for a, b in zip(kept[:-1], kept[1:]))
        assert d <= eps + 1e-9
    # greedy RDP may keep one noisy extra point next to a corner, but every corner survives
    assert 5 <= len(kept) <= 6
    for c in corners:
        assert np.min(np.linalg.norm(kept - c, axis=1)) < 1.0


@pytest.mark.parametrize("n", [2, 5, 40])
def test_keypoints_count_is_within_the_seed_format(n):
    rng = np.random.default_rng(n)
    path = np.cumsum(rng.normal(0, 10, (n * 10, 2)), axis=0)
    kp = keypoints(path)
    assert 3 <= len(kp) <= 10
    assert np.allclose(kp[0], path[0]) and np.allclose(kp[-1], path[-1])
