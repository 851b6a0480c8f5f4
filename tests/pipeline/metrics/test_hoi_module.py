"""The HOI metrics module on MuJoCo states: exact signed distances on a small model, and on the
real G1 box_lift scene a box placed on the left palm, a shifted copy, a turned box, a sliding
robot."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pipeline.metrics import hoi
from pipeline.spatial import yaw_quat

TWO_SPHERES = """
<mujoco><worldbody>
  <body name="box"><geom name="box" type="box" size=".1 .1 .1"/></body>
  <body name="lh"><joint name="lx" type="slide" axis="1 0 0"/><geom name="lh" type="sphere" size=".05"/></body>
  <body name="rh" pos="0 1 0"><joint name="rx" type="slide" axis="1 0 0"/>
    <geom name="rh" type="sphere" size=".05"/></body>
</worldbody></mujoco>"""


def test_probe_measures_signed_hand_object_distances():
    m = mujoco.MjModel.from_xml_string(TWO_SPHERES)
    probe = hoi.MotionProbe(m, {}, [1, 2], 1, {"left_hand": [1], "right_hand": [2]}, [0], cap=0.3)
    # left sphere's centre 2 cm inside the box's face (x = 0.1): 7 cm deep; 20 cm outside: 15 cm away
    motion = probe.motion(np.arange(2.0), np.array([[0.08, 0.0], [0.3, 0.0]]))
    np.testing.assert_allclose(motion.hand_dist[:, 0], [-0.07, 0.15], atol=1e-6)
    np.testing.assert_allclose(motion.hand_dist[:, 1], [0.3, 0.3])  # 0.85 m: capped
    th = hoi.Thresholds(hand_contact_m=0.02, ankle_height_m=0.08, toe_height_m=0.04, penetration_m=0.005)
    np.testing.assert_array_equal(motion.contact_labels(th), [[True, False], [False, False]])
    with pytest.raises(ValueError, match="qpos of shape"):
        probe.motion(np.arange(2.0), np.zeros((2, 3)))


@pytest.fixture(scope="module")
def g1(scenes):
    from pipeline.hoi.episode_io import HoiBodies
    from pipeline.hoi.evaluate import scene_probe
    from pipeline.hoi.kinematics import Kinematics

    cfg, scene = scenes("box_lift")
    kin = Kinematics(scene, None, "box")
    probe = scene_probe(kin, HoiBodies.from_scene(scene, "box"))
    e = cfg.train_dit
    th = hoi.Thresholds(e.data.hand_contact_m, e.eval.ankle_height_m, e.eval.toe_height_m, e.eval.penetration_m)
    return scene, kin, probe, th


def _states(kin, n: int = 5) -> np.ndarray:
    return np.tile(kin.base_qpos, (n, 1))


def test_a_box_placed_on_the_left_palm_penetrates_it(g1):
    scene, kin, probe, th = g1
    q = _states(kin, 2)
    apart = probe.motion(np.arange(2.0), q)
    assert (apart.hand_dist > 0.3 - 1e-9).all()  # the box on the table, 2 m ahead: out of reach
    assert hoi.physical_metrics(apart, th)["penetration_mm"] == 0.0
    adr = scene.entities["box"].free_qpos_adr
    q[1, adr : adr + 3] = apart.keypoints["left_hand"][1]  # the box's centre on the left palm
    placed = probe.motion(np.arange(2.0), q)
    left, right = placed.hand_dist[1]
    assert left < -0.05 and right > 0.0, placed.hand_dist[1]
    pen = hoi.physical_metrics(placed, th)
    assert pen["penetration_mm"] == pytest.approx(-left * 1000 / 2)  # the deepest hand, averaged over 2 frames
    assert pen["penetration_frames"] == 0.5
    np.testing.assert_array_equal(placed.contact_labels(th), [[False, False], [True, False]])
    # one predicted contact the reference does not have (no true contact: recall 0, pipeline.metrics.contacts)
    prf = hoi.compare(placed, apart, th)
    assert prf["contact_precision"] == prf["contact_recall"] == prf["contact_f1"] == 0.0
    assert hoi.compare(placed, placed, th)["contact_f1"] == 1.0


def test_a_shifted_copy_is_off_by_the_shift_and_a_turned_box_by_the_turn(g1):
    scene, kin, probe, th = g1
    q = _states(kin)
    ref = probe.motion(np.arange(5.0), q)
    same = hoi.compare(ref, ref, th)
    assert same["mpjpe_mm"] == same["mpkpe_mm"] == same["obj_pos_error_m"] == 0.0
    assert same["contact_f1"] == 1.0
    shifted = q.copy()
    a = scene.robot.base_qpos_adr
    shifted[:, a] += 0.1
    m = hoi.compare(probe.motion(np.arange(5.0), shifted), ref, th)
    assert m["mpjpe_mm"] == pytest.approx(100.0) and m["mpkpe_mm"] == pytest.approx(100.0)
    assert m["obj_pos_error_m"] == 0.0 and m["obj_rot_error_rad"] == pytest.approx(0.0, abs=1e-7)
    adr = scene.entities["box"].free_qpos_adr
    turned = q.copy()
    turned[:, adr : adr + 3] += [0.0, 0.03, 0.04]
    turned[:, adr + 3 : adr + 7] = [_times(yaw_quat(0.3), qq) for qq in q[:, adr + 3 : adr + 7]]
    m = hoi.compare(probe.motion(np.arange(5.0), turned), ref, th)
    assert m["obj_pos_error_m"] == pytest.approx(0.05) and m["obj_rot_error_rad"] == pytest.approx(0.3)
    assert m["mpjpe_mm"] == 0.0
    with pytest.raises(ValueError, match="resample"):
        hoi.compare(probe.motion(np.arange(2.0), q[:2]), ref, th)


def _times(a, b):
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    return out


def test_a_robot_sliding_on_the_floor_slides_its_feet(g1):
    _, kin, probe, th = g1
    q = _states(kin, 11)
    still = hoi.physical_metrics(probe.motion(np.arange(11.0), q), th)
    assert still["foot_sliding"] == 0.0 and abs(still["foot_height_mm"]) < 5.0  # standing on the floor
    q[:, kin.scene.robot.base_qpos_adr] += np.arange(11) * 0.01  # 1 cm per frame, feet on the floor
    slid = probe.motion(np.arange(11.0), q)
    # 4 points (ankles, toes) x 10 moves of 1 cm / 11 frames, each weighted 2 - 2^(h/H) (about 1
    # for the toes on the floor, less or nothing for the ankles above it)
    heights = {k: th.ankle_height_m if "ankle" in k else th.toe_height_m for k in hoi.SLIDING_POINTS}
    h = {k: slid.keypoints[k][0, 2] for k in hoi.SLIDING_POINTS}
    weights = sum(2 - 2 ** (h[k] / heights[k]) for k in hoi.SLIDING_POINTS if h[k] < heights[k])
    assert hoi.physical_metrics(slid, th)["foot_sliding"] == pytest.approx(weights * 10 * 0.01 / 11 * 1000)
    assert hoi.physical_metrics(slid, th)["foot_sliding"] > 15.0
