import numpy as np
from hoi_synth import piecewise_linear
from scipy.spatial.transform import Rotation

from pipeline.hoi import rotation as rot
from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global, velocities


def test_6d_round_trip():
    q = Rotation.random(500, random_state=1).as_quat()[:, [3, 0, 1, 2]]
    q *= np.sign(q[:, :1])
    np.testing.assert_allclose(rot.sixd_to_quat(rot.quat_to_6d(q)), q, atol=1e-12)
    m = rot.quat_to_matrix(q)
    np.testing.assert_allclose(rot.sixd_to_matrix(rot.matrix_to_6d(m)), m, atol=1e-12)


def test_slerp_endpoints_and_midpoint():
    a, b = rot.rot_z(0.0), rot.rot_z(1.0)
    mid = rot.slerp_6d(rot.matrix_to_6d(a), rot.matrix_to_6d(b), np.array(0.5))
    np.testing.assert_allclose(rot.sixd_to_matrix(mid), rot.rot_z(0.5), atol=1e-12)


def test_canonical_round_trip_and_features():
    seq = piecewise_linear([20])
    frame = PlanarFrame.of_root(seq, 0)
    canon = to_canonical(seq, frame)
    np.testing.assert_allclose(canon.root_pos[0, :2], 0.0, atol=1e-12)
    assert abs(rot.yaw_of(rot.sixd_to_matrix(canon.root_rot[0]))) < 1e-12
    back = to_global(canon, frame)
    np.testing.assert_allclose(back.features(), seq.features(), atol=1e-12)
    again = HoiSequence.from_features(seq.t, seq.features(), seq.joint_names, seq.keypoint_names)
    np.testing.assert_allclose(again.features(), seq.features(), atol=1e-12)


def test_velocities_of_constant_motion():
    seq = piecewise_linear([])
    t = seq.t
    seq.root_pos = np.stack([0.5 * t, 0 * t, 0 * t], axis=1)
    seq.obj_rot = rot.matrix_to_6d(rot.rot_z(2.0 * t))
    v = velocities(seq)
    np.testing.assert_allclose(v["root_lin"], [[0.5, 0.0, 0.0]] * len(t), atol=1e-9)
    np.testing.assert_allclose(v["obj_ang"][:, 2], 2.0, atol=1e-9)
