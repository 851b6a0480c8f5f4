"""The two baselines of issue 6: nearest-neighbour retrieval by the conditioning, re-anchored
at the query's initial pelvis frame, and the mean time-normalised canonical trajectory."""

import numpy as np

from pipeline.hoi.evaluate import conditioning, mean_trajectory, nearest_neighbour
from pipeline.hoi.representation import PlanarFrame, to_canonical, to_global
from tests.pipeline.hoi.hoi_synth import piecewise_linear


def _moved(seq, frame: PlanarFrame):
    """``seq`` replayed from another initial pelvis frame (same motion relative to the robot)."""
    return to_global(to_canonical(seq, PlanarFrame.of_root(seq, 0)), frame)


def test_nearest_neighbour_retrieves_by_conditioning_and_re_anchors():
    train = [piecewise_linear([20, 40], seed=s) for s in range(4)]
    query = _moved(train[2], PlanarFrame(3.0, -1.0, 0.7))
    wp_t = query.t[[15, 30, 45]]
    out = nearest_neighbour(train, query, wp_t)
    np.testing.assert_allclose(out.t, query.t)
    np.testing.assert_allclose(out.keypoints, query.keypoints, atol=1e-9)
    np.testing.assert_allclose(out.obj_pos, query.obj_pos, atol=1e-9)
    # Without waypoints the initial state and the target still select it.
    np.testing.assert_allclose(nearest_neighbour(train, query).root_pos, query.root_pos, atol=1e-9)


def test_nearest_neighbour_uses_the_waypoints():
    """Two training motions with the same start and end differ only mid-way; the query's
    waypoints pick the one it follows."""
    a = piecewise_linear([30], seed=0)
    b = piecewise_linear([30], seed=0)
    b.obj_pos = b.obj_pos.copy()
    b.obj_pos[25:36, :2] += 0.5  # a detour between the same initial state and target
    c_a, c_b = conditioning(a, np.array([0.5])), conditioning(b, np.array([0.5]))
    assert np.allclose(c_a["initial"], c_b["initial"]) and np.allclose(c_a["target"], c_b["target"])
    assert not np.allclose(c_a["waypoints"], c_b["waypoints"])
    assert np.allclose(nearest_neighbour([a, b], b, b.t[[30]]).obj_pos, b.obj_pos)
    assert np.allclose(nearest_neighbour([b, a], a, a.t[[30]]).obj_pos, a.obj_pos)


def test_mean_trajectory_is_time_normalised_and_anchored():
    seq = piecewise_linear([20, 40], seed=1)
    slow = _moved(seq, PlanarFrame(1.0, 2.0, -0.4))
    slow.t = slow.t * 2.0  # the same motion at half speed
    query = _moved(seq, PlanarFrame(-2.0, 0.5, 1.2))
    out = mean_trajectory([seq, slow], query, samples=len(seq))
    np.testing.assert_allclose(out.t, query.t)
    np.testing.assert_allclose(out.keypoints, query.keypoints, atol=1e-9)
    np.testing.assert_allclose(out.joints, query.joints, atol=1e-9)
