"""Foot locking of generated key actions: stance feet held in place by leg inverse kinematics.

The denoiser predicts every key's pose on its own, so a foot that stands still in the data
comes out a few millimetres elsewhere at each key of a stance, and interpolation turns those
offsets into sliding. Per foot, a **stance** is a run of consecutive keys whose predicted foot
contact is above a threshold; its ankle-link pose is fixed to one target — the initial
state's when the run starts at a given key (the condition), else the run's mean pose — and
each key's six leg hinges are solved for it by damped Gauss–Newton on MuJoCo's body Jacobian
(root, other joints and the object unchanged).
"""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.hoi.kinematics import Kinematics
from pipeline.spatial import mj_id

SIDES = ("left", "right")
LEG_JOINTS = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")


def stance_runs(contact: np.ndarray, threshold: float) -> list[tuple[int, int]]:
    """``[start, stop)`` index ranges of consecutive entries above ``threshold`` (length >= 2:
    one key alone has nothing to slide against)."""
    on = np.concatenate([[False], np.asarray(contact) > threshold, [False]])
    edges = np.flatnonzero(np.diff(on.astype(int)))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a >= 2]


def _mean_rotation(mats: np.ndarray) -> np.ndarray:
    u, _, vt = np.linalg.svd(mats.mean(axis=0))
    r = u @ vt
    if np.linalg.det(r) < 0:
        u[:, -1] *= -1
        r = u @ vt
    return r


def _rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """World-frame rotation vector taking ``current`` to ``target``."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(target @ current.T).as_rotvec()


class LegIK:
    """Leg IK of one scene: the robot's ankle-roll links by their six hinges per leg."""

    def __init__(self, kin: Kinematics, iterations: int, damping: float):
        self.kin, self.iterations, self.damping = kin, iterations, damping
        m = kin.env.model
        self.body = {s: mj_id(m, "body", f"{s}_ankle_roll_link", where="foot lock") for s in SIDES}
        self.joints = {s: [mj_id(m, "joint", f"{s}_{j}_joint", where="foot lock") for j in LEG_JOINTS] for s in SIDES}
        self._jacp, self._jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))

    def fk(self, q: np.ndarray, side: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of ``side``'s ankle link in state ``q``."""
        m, d, body = self.kin.env.model, self.kin.env.data, self.body[side]
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        return d.xpos[body].copy(), d.xmat[body].reshape(3, 3).copy()

    def solve(self, q: np.ndarray, side: str, pos: np.ndarray, mat: np.ndarray) -> np.ndarray:
        """``q`` with ``side``'s leg hinges moved (within their ranges) to put its ankle link at
        ``pos``, ``mat``."""
        m, d = self.kin.env.model, self.kin.env.data
        body, ids = self.body[side], self.joints[side]
        qadr, dadr = m.jnt_qposadr[ids], m.jnt_dofadr[ids]
        lo, hi = m.jnt_range[ids, 0], m.jnt_range[ids, 1]
        q = q.copy()
        for _ in range(self.iterations):
            cur_p, cur_r = self.fk(q, side)
            err = np.concatenate([pos - cur_p, _rotation_error(mat, cur_r)])
            if np.linalg.norm(err) < 1e-5:
                break
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacBody(m, d, self._jacp, self._jacr, body)
            jac = np.concatenate([self._jacp[:, dadr], self._jacr[:, dadr]])
            step = np.linalg.solve(jac.T @ jac + self.damping * np.eye(len(ids)), jac.T @ err)
            q[qadr] = np.clip(q[qadr] + step, lo, hi)
        return q


def lock_feet(qpos: np.ndarray, foot_contacts: np.ndarray, ik: LegIK, threshold: float, fixed: int = 1) -> np.ndarray:
    """States [N, nq] of keys with each stance (``foot_contacts`` [N, 2], left/right, above
    ``threshold``) at one ankle pose; the first ``fixed`` keys (given conditions) are kept and
    anchor a stance they start."""
    qpos = qpos.copy()
    for i, side in enumerate(SIDES):
        for a, b in stance_runs(foot_contacts[:, i], threshold):
            poses = [ik.fk(qpos[k], side) for k in range(a, b)]
            if a < fixed:
                pos, mat = poses[0]
            else:
                pos = np.mean([p for p, _ in poses], axis=0)
                mat = _mean_rotation(np.stack([r for _, r in poses]))
            for k in range(max(a, fixed), b):
                qpos[k] = ik.solve(qpos[k], side, pos, mat)
    return qpos
