import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.metrics import conditions, contacts, motion, physical


def test_condition_errors():
    assert conditions.waypoint_xy_error(np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[3.0, 4.0], [1.0, 1.0]])) == 2.5
    assert conditions.final_target_error(np.array([1.0, 2.0, 2.0]), np.zeros(3)) == 3.0
    assert np.isnan(conditions.waypoint_xy_error(np.zeros((0, 2)), np.zeros((0, 2))))


def test_contact_prf():
    pred = np.array([1, 1, 0, 0, 1], dtype=bool)
    gt = np.array([1, 0, 0, 1, 1], dtype=bool)
    prf = contacts.contact_prf(pred, gt)
    assert np.isclose(prf["precision"], 2 / 3) and np.isclose(prf["recall"], 2 / 3)
    assert np.isclose(prf["f1"], 2 / 3)
    assert contacts.contact_prf(np.zeros(3, bool), np.zeros(3, bool)) == {
        "precision": 1.0,
        "recall": 1.0,
        "f1": 1.0,
    }


def test_mpjpe_and_pose_errors():
    gt = np.zeros((4, 2, 3))
    pred = gt.copy()
    pred[..., 0] = 0.01  # every joint 1 cm off
    assert np.isclose(motion.mpjpe_mm(pred, gt), 10.0)
    assert np.isclose(motion.position_error(pred[:, 0], gt[:, 0]), 0.01)
    assert np.isclose(motion.orientation_error(rot.rot_z(np.full(3, 0.3)), rot.rot_z(np.zeros(3))), 0.3)
    np.testing.assert_allclose(motion.time_aligned(np.array([0.0, 2.0]), np.array([0.0, 0.5, 1.0])), [0, 1, 2])


def test_foot_sliding_known_value():
    # A point on the floor (h = 0, weight 2 - 2^0 = 1) sliding 1 cm per frame for 10 frames.
    n = 11
    p = np.stack([np.arange(n) * 0.01, np.zeros(n), np.zeros(n)], axis=1)
    assert np.isclose(physical.foot_sliding({"a": p}, {"a": 0.08}), 10 * 0.01 / n * 1000)
    # At h = H/2 the weight is 2 - sqrt(2); above H nothing counts.
    half = p.copy()
    half[:, 2] = 0.04
    assert np.isclose(physical.foot_sliding({"a": half}, {"a": 0.08}), 0.1 * (2 - np.sqrt(2)) / n * 1000)
    high = p.copy()
    high[:, 2] = 0.09
    assert physical.foot_sliding({"a": high}, {"a": 0.08}) == 0.0


def test_foot_height_and_penetration():
    assert np.isclose(physical.foot_height(np.array([0.0, 0.02])), 10.0)
    sdf = np.array([[0.01, -0.002], [-0.01, 0.05], [0.1, 0.1], [0.0, 0.0]])
    pen = physical.penetration(sdf, threshold=0.005)
    assert np.isclose(pen["mean_depth_mm"], (2 + 10) / 4) and pen["frames_over"] == 0.25


def test_box_sdf_penetration_depth():
    from pipeline.hoi.geometry import ObjectShape, Primitive

    box = ObjectShape([Primitive("box", np.array([0.1, 0.1, 0.1]), np.zeros(3), np.eye(3))])
    d = box.sdf_world(np.array([[1.0, 0.0, 0.05], [1.3, 0.0, 0.0]]), np.array([1.0, 0.0, 0.0]), np.eye(3))
    np.testing.assert_allclose(d, [-0.05, 0.2])
