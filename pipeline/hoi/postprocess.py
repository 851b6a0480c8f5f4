"""What generated key actions go through before interpolation (``train_dit.postprocess``).

The denoiser predicts every channel of every key on its own; two physical facts it only
approximates are imposed afterwards:

- **object at rest**: the object keeps its initial pose (a condition of the query) until a
  hand's predicted contact first exceeds ``contact_threshold`` — nothing moves it before;
- **foot lock** (:mod:`pipeline.hoi.footlock`): stance feet stay in place, by leg IK.

Then every key's hand and foot points are recomputed from forward kinematics of its root and
joints, so the motion that is measured is the one that is written: key points that agree
with the joints (the denoiser predicts both, and they differ by millimetres).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.config import PostprocessConfig
from pipeline.hoi.episode_io import HoiBodies
from pipeline.hoi.footlock import LegIK, lock_feet
from pipeline.hoi.kinematics import Kinematics
from pipeline.hoi.representation import HoiSequence
from pipeline.spatial import mj_id


def object_at_rest(keys: HoiSequence, threshold: float) -> HoiSequence:
    """``keys`` with the object at key 0's pose on every key before the first one where a
    hand's contact exceeds ``threshold`` (unchanged when no hand ever does)."""
    touched = np.flatnonzero(keys.contacts[:, :2].max(axis=1) > threshold)
    if len(touched) == 0 or touched[0] < 2:
        return keys
    first = int(touched[0])
    obj_pos, obj_rot = keys.obj_pos.copy(), keys.obj_rot.copy()
    obj_pos[1:first], obj_rot[1:first] = obj_pos[0], obj_rot[0]
    return replace(keys, obj_pos=obj_pos, obj_rot=obj_rot)


class KeyPostprocess:
    """The post-processing of one scene's generated keys (a ``post`` for
    :meth:`~pipeline.hoi.generator.HoiGenerator.generate_dense`)."""

    def __init__(self, kin: Kinematics, bodies: HoiBodies, cfg: PostprocessConfig):
        self.kin, self.bodies, self.cfg = kin, bodies, cfg
        self.ik = LegIK(kin, cfg.ik_iterations, cfg.ik_damping) if cfg.foot_lock else None
        m = kin.env.model
        self._kp_body = {n: mj_id(m, "body", k.body) for n, k in bodies.keypoints.items()}

    def __call__(self, keys: HoiSequence, fixed: int = 1) -> HoiSequence:
        """``keys`` post-processed; its first ``fixed`` keys (the given initial state) are kept."""
        if self.cfg.object_rest:
            keys = object_at_rest(keys, self.cfg.contact_threshold)
        qpos = self.kin.qpos(keys)
        if self.ik is not None:
            qpos = lock_feet(qpos, keys.contacts[:, 2:4], self.ik, self.cfg.contact_threshold, fixed)
        return self._with_qpos(keys, qpos)

    def _with_qpos(self, keys: HoiSequence, qpos: np.ndarray) -> HoiSequence:
        """``keys`` with the joints of ``qpos`` and key points by forward kinematics."""
        r = self.kin.scene.robot
        adr = {n: r.qpos_adr[i] for i, n in enumerate(r.joint_names)}
        joints = np.stack([qpos[:, adr[n]] for n in keys.joint_names], axis=1)
        pos, quat = self.kin.body_poses(qpos)
        kps = np.empty_like(keys.keypoints)
        for j, name in enumerate(keys.keypoint_names):
            b = self._kp_body[name] - 1  # body_poses starts at body 1
            kps[:, j] = pos[:, b] + rot.quat_to_matrix(quat[:, b]) @ np.asarray(self.bodies.keypoints[name].offset)
        return replace(keys, joints=joints, keypoints=kps)
