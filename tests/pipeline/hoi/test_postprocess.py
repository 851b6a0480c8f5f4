"""Post-processing of generated keys: object at rest before the first hand contact, stance
feet locked by leg IK on the G1, key points from forward kinematics."""

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.config import PostprocessConfig
from pipeline.hoi.episode_io import HoiBodies
from pipeline.hoi.footlock import stance_runs
from pipeline.hoi.geometry import object_body_of
from pipeline.hoi.kinematics import Kinematics
from pipeline.hoi.postprocess import KeyPostprocess, object_at_rest
from pipeline.hoi.representation import HoiSequence
from tests.pipeline.hoi.hoi_synth import piecewise_linear


def test_stance_runs_are_runs_of_two_or_more_keys():
    c = np.array([0.9, 0.8, 0.1, 0.7, 0.2, 0.6, 0.6, 0.6])
    assert stance_runs(c, 0.5) == [(0, 2), (5, 8)]
    assert stance_runs(np.zeros(4), 0.5) == []


def test_object_stays_at_its_initial_pose_until_a_hand_touches_it():
    seq = piecewise_linear([0, 20, 40, 60])
    seq.contacts[:] = 0.0
    seq.contacts[30:, 1] = 1.0  # right hand from frame 30
    out = object_at_rest(seq, 0.5)
    np.testing.assert_array_equal(out.obj_pos[:30], np.repeat(seq.obj_pos[:1], 30, axis=0))
    np.testing.assert_array_equal(out.obj_rot[:30], np.repeat(seq.obj_rot[:1], 30, axis=0))
    np.testing.assert_array_equal(out.obj_pos[30:], seq.obj_pos[30:])
    seq.contacts[:] = 0.0  # never touched: nothing to say when it moves
    np.testing.assert_array_equal(object_at_rest(seq, 0.5).obj_pos, seq.obj_pos)


def _standing_keys(kin: Kinematics, n: int, seed: int = 0) -> HoiSequence:
    """``n`` keys of the G1 standing with its leg hinges jittered (a few hundredths of a rad)
    and its pelvis drifting 5 mm per key: feet that should stand still but move."""
    r = kin.scene.robot
    rng = np.random.default_rng(seed)
    q = np.tile(kin.base_qpos, (n, 1))
    a = r.base_qpos_adr
    q[:, a] += 0.005 * np.arange(n)
    legs = [r.qpos_adr[i] for i, name in enumerate(r.joint_names) if "hip" in name or "knee" in name or "ankle" in name]
    q[1:, legs] += rng.normal(0.0, 0.03, (n - 1, len(legs)))
    joints = np.stack([q[:, r.qpos_adr[i]] for i in range(len(r.joint_names))], axis=1)
    root_rot = rot.matrix_to_6d(rot.quat_to_matrix(q[:, a + 3 : a + 7]))
    names = ["left_hand", "right_hand", "left_ankle", "right_ankle", "left_heel", "left_toe", "right_heel", "right_toe"]
    contacts = np.zeros((n, 4))
    contacts[:, 2:] = 1.0
    return HoiSequence(np.arange(n) * 0.2, q[:, a : a + 3].copy(), root_rot, joints, np.zeros((n, len(names), 3)),
                       np.zeros((n, 3)), np.tile(rot.matrix_to_6d(np.eye(3)[None]), (n, 1)), contacts,
                       list(r.joint_names), names)  # fmt: skip


def test_foot_lock_holds_stance_feet_at_the_initial_pose(scenes):
    cfg, scene = scenes("box_lift")
    body = object_body_of(cfg.task)
    kin, bodies = Kinematics(scene, None, body), HoiBodies.from_scene(scene, body)
    keys = _standing_keys(kin, 6)
    post = PostprocessConfig(object_rest=False, foot_lock=True, contact_threshold=0.5, ik_iterations=20,
                             ik_damping=1e-4)  # fmt: skip
    locked = KeyPostprocess(kin, bodies, post)(keys)
    unlocked = KeyPostprocess(kin, bodies, PostprocessConfig(False, False, 0.5, 20, 1e-4))(keys)
    for name in ("left_ankle", "right_toe", "left_heel"):
        j = keys.keypoint_names.index(name)
        drift_before = np.abs(unlocked.keypoints[:, j] - unlocked.keypoints[0, j]).max()
        drift_after = np.abs(locked.keypoints[:, j] - locked.keypoints[0, j]).max()
        assert drift_before > 5e-3 and drift_after < 1e-3, (name, drift_before, drift_after)
    np.testing.assert_array_equal(locked.joints[0], keys.joints[0])  # the given initial state is kept
    np.testing.assert_array_equal(locked.root_pos, keys.root_pos)
    # Key points are forward kinematics of the joints: the same pose either way when unlocked.
    fk = Kinematics(scene, None, body)
    pos, _ = fk.body_poses(fk.qpos(unlocked))
    ankle = scene.model.body("left_ankle_roll_link").id - 1
    np.testing.assert_allclose(unlocked.keypoints[:, keys.keypoint_names.index("left_ankle")], pos[:, ankle])
