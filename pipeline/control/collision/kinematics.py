"""Batched forward kinematics of a kinematic subtree (the robot) with numpy.

One ``mj_kinematics`` call costs about as much as a whole batched sphere check per
configuration, so the robot's body poses are computed here for a whole batch at once, with
MuJoCo's conventions (hinge angles relative to ``qpos0``, joint anchors, free joints setting
the body pose directly). Tests compare it with ``mj_kinematics``. A batch of a few (the facade
checks one IK solution per tracking step) goes to ``mj_kinematics`` instead: the per-body
numpy loop costs about 1 ms whatever the batch size.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.spatial import quat_to_mat

J = mujoco.mjtJoint
SMALL = 8  # batches up to this size use mj_kinematics (about 20 us a configuration)


class BatchKinematics:
    """World poses of ``bodies`` (ids, each one's parent either in ``bodies`` or fixed in the
    world) for a batch of full ``qpos`` vectors."""

    def __init__(self, model: mujoco.MjModel, bodies):
        self.bodies = [int(b) for b in sorted(bodies)]  # MuJoCo numbers parents before children
        self.slot = {b: i for i, b in enumerate(self.bodies)}
        self.model, self._data = model, mujoco.MjData(model)
        ref = mujoco.MjData(model)
        mujoco.mj_kinematics(model, ref)
        self._steps = []
        for b in self.bodies:
            parent = int(model.body_parentid[b])
            if parent not in self.slot and model.body_weldid[parent] != 0:
                raise ValueError(f"body '{model.body(b).name}': parent is neither in the set nor fixed")
            fixed = (ref.xpos[parent].copy(), ref.xmat[parent].reshape(3, 3).copy())
            local = (model.body_pos[b].copy(), quat_to_mat(model.body_quat[b].copy(), normalise=True))
            joints = []
            for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
                t, adr = int(model.jnt_type[j]), int(model.jnt_qposadr[j])
                axis = model.jnt_axis[j].copy()
                k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
                joints.append((t, adr, axis, k, k @ k, model.jnt_pos[j].copy(), float(model.qpos0[adr])))
            if np.allclose(local[1], np.eye(3), rtol=0.0, atol=0.0):
                local = (local[0], None)  # r0 @ I is r0
            self._steps.append((self.slot.get(parent), fixed, local, joints, _principal_hinge(joints)))

    def forward(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, nq) -> positions (B, nbodies, 3) and rotations (B, nbodies, 3, 3), in ``bodies`` order."""
        batch = len(qpos)
        if batch <= SMALL:
            return self._mujoco(qpos)
        pos = np.empty((batch, len(self.bodies), 3))
        rot = np.empty((batch, len(self.bodies), 3, 3))
        eye = np.eye(3)
        for i, (parent, fixed, (lp, lr), joints, hinge) in enumerate(self._steps):
            if parent is None:
                p0, r0 = np.broadcast_to(fixed[0], (batch, 3)), np.broadcast_to(fixed[1], (batch, 3, 3))
            else:
                p0, r0 = pos[:, parent], rot[:, parent]
            p = p0 + r0 @ lp
            r = r0 if lr is None else r0 @ lr
            if hinge is not None:
                # One hinge about a body axis through the body origin (every G1 joint): the
                # rotation mixes two columns of r, no 3x3 products; the position stays.
                adr, ref, a, b, sign = hinge
                angle = qpos[:, adr] - ref
                c, sn = np.cos(angle)[:, None], sign * np.sin(angle)[:, None]
                out = rot[:, i]
                out[:, :, 3 - a - b] = r[:, :, 3 - a - b]
                out[:, :, a] = c * r[:, :, a] + sn * r[:, :, b]
                out[:, :, b] = c * r[:, :, b] - sn * r[:, :, a]
                pos[:, i] = p
                continue
            for t, adr, axis, k, k2, anchor, ref in joints:
                if t == J.mjJNT_FREE:
                    p, r = qpos[:, adr : adr + 3], quat_to_mat(qpos[:, adr + 3 : adr + 7], normalise=True)
                elif t == J.mjJNT_HINGE:
                    a = qpos[:, adr] - ref
                    turn = eye + np.sin(a)[:, None, None] * k + (1.0 - np.cos(a))[:, None, None] * k2
                    hinge = p + r @ anchor
                    r = r @ turn
                    p = hinge - r @ anchor
                elif t == J.mjJNT_SLIDE:
                    p = p + (r @ axis) * (qpos[:, adr] - ref)[:, None]
                else:  # ball: rotation about the anchor
                    hinge = p + r @ anchor
                    r = r @ quat_to_mat(qpos[:, adr : adr + 4], normalise=True)
                    p = hinge - r @ anchor
            pos[:, i], rot[:, i] = p, r
        return pos, rot

    def _mujoco(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d, ids = self._data, self.bodies
        pos = np.empty((len(qpos), len(ids), 3))
        rot = np.empty((len(qpos), len(ids), 3, 3))
        for i, q in enumerate(qpos):
            d.qpos[:] = q
            mujoco.mj_kinematics(self.model, d)
            pos[i], rot[i] = d.xpos[ids], d.xmat[ids].reshape(-1, 3, 3)
        return pos, rot


def _principal_hinge(joints) -> tuple[int, float, int, int, float] | None:
    """(qpos address, reference, columns a and b the rotation mixes, sign) for a body whose only
    joint is a hinge about a coordinate axis with its anchor at the body origin, else None."""
    if len(joints) != 1:
        return None
    t, adr, axis, _, _, anchor, ref = joints[0]
    nonzero = np.flatnonzero(axis)
    if t != J.mjJNT_HINGE or np.any(anchor) or len(nonzero) != 1 or abs(axis[nonzero[0]]) != 1.0:
        return None
    i = int(nonzero[0])
    return adr, ref, (i + 1) % 3, (i + 2) % 3, float(np.sign(axis[i]))
