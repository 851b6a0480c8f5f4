"""The tracker's observation: proprioception, the reference's future frames, the object and
its future poses, contacts (with contact guidance) and the object's BPS geometry code.

Relative quantities are expressed in the current anchor (pelvis) frame, so the policy is
invariant to where in the world the motion happens.
"""

from __future__ import annotations

import numpy as np

from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.env import Batch, TrackerEnv


def _local(rot: np.ndarray, v: np.ndarray) -> np.ndarray:
    """World vectors [N, 3] into the frames ``rot`` [N, 3, 3]."""
    return np.einsum("nji,nj->ni", rot, v)


def _rot6(rot_rel: np.ndarray) -> np.ndarray:
    """[N, 3, 3] -> [N, 6], the first two columns."""
    return rot_rel[:, :, :2].reshape(len(rot_rel), 6)


def observe(env: TrackerEnv, s: Batch, cfg: TrainTrackerConfig, bps: np.ndarray) -> np.ndarray:
    """[N, D] float32 observation of all envs."""
    ocfg, guide = cfg.obs, cfg.contact_guidance
    r = s.base_rot
    n = len(r)
    parts = [
        _local(r, np.tile([0.0, 0.0, -1.0], (n, 1))),
        s.base_angvel,
        _local(r, s.base_linvel),
        s.base_pos[:, 2:3],
        s.q - env.home,
        s.qd * ocfg.joint_vel_scale,
        env.last_action,
    ]
    obj_rot = s.obj_rot
    parts += [_local(r, s.obj_pos - s.base_pos), _rot6(np.einsum("nji,njk->nik", r, obj_rot)), _local(r, s.obj_vel)]
    if guide:
        parts.append(s.contacts)
    for f in ocfg.future_steps:
        ref = env.reference(f)
        parts += [
            ref["q"] - env.home,
            _local(r, ref["base_pos"] - s.base_pos),
            _rot6(np.einsum("nji,njk->nik", r, ref["anchor_rot"])),
            _local(r, ref["obj_pos"] - s.base_pos),
            _rot6(np.einsum("nji,njk->nik", r, ref["obj_rot"])),
        ]
        if guide:
            parts.append(ref["contacts"])
    if len(bps):
        parts.append(np.tile(bps, (n, 1)))
    return np.concatenate(parts, axis=1).astype(np.float32)
