"""MuJoCo qpos <-> placo state for the robot: quaternion order (wxyz vs xyzw) and placo's
root offset (its MJCF loader adds the pelvis height to the root, so the placo base z is the
MuJoCo base z minus that height; world frames then coincide)."""

from __future__ import annotations

import numpy as np

from pipeline.control.placo_model import PLACO_BASE_OFFSET


class StateMap:
    def __init__(self, scene, placo_robot):
        r = scene.robot
        self.base = r.base_qpos_adr
        self.names = list(r.joint_names)
        self.qpos_adr = r.qpos_adr
        self.placo = placo_robot

    def to_placo(self, qpos: np.ndarray) -> None:
        """Write a full MuJoCo qpos into the placo robot's state and update kinematics."""
        a, p = self.base, self.placo
        q = p.state.q
        q[0:3] = qpos[a : a + 3] - [0.0, 0.0, PLACO_BASE_OFFSET]
        w, x, y, z = qpos[a + 3 : a + 7]
        q[3:7] = [x, y, z, w]
        p.state.q = q
        for name, adr in zip(self.names, self.qpos_adr, strict=True):
            p.set_joint(name, float(qpos[adr]))
        p.update_kinematics()

    def from_placo(self, qpos: np.ndarray) -> np.ndarray:
        """A copy of ``qpos`` with the robot part replaced by the placo state."""
        out = qpos.copy()
        a, q = self.base, self.placo.state.q
        out[a : a + 3] = q[0:3] + [0.0, 0.0, PLACO_BASE_OFFSET]
        x, y, z, w = q[3:7]
        out[a + 3 : a + 7] = np.array([w, x, y, z]) / np.linalg.norm([w, x, y, z])
        for name, adr in zip(self.names, self.qpos_adr, strict=True):
            out[adr] = self.placo.get_joint(name)
        return out
