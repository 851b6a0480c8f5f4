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
        # the joints' indices in placo's q (one coordinate each: the robot's joints are hinges),
        # so a conversion is two array copies instead of a set_joint/get_joint call per joint
        self.q_idx = np.array([placo_robot.get_joint_offset(n) for n in self.names], dtype=int)
        self.qpos_idx = np.asarray(self.qpos_adr, dtype=int)

    def to_placo(self, qpos: np.ndarray) -> None:
        """Write a full MuJoCo qpos into the placo robot's state and update kinematics."""
        a, p = self.base, self.placo
        q = p.state.q
        q[0:3] = qpos[a : a + 3] - [0.0, 0.0, PLACO_BASE_OFFSET]
        w, x, y, z = qpos[a + 3 : a + 7]
        q[3:7] = [x, y, z, w]
        q[self.q_idx] = qpos[self.qpos_idx]
        p.state.q = q
        p.update_kinematics()

    def from_placo(self, qpos: np.ndarray) -> np.ndarray:
        """A copy of ``qpos`` with the robot part replaced by the placo state."""
        out = qpos.copy()
        a, q = self.base, self.placo.state.q
        out[a : a + 3] = q[0:3] + [0.0, 0.0, PLACO_BASE_OFFSET]
        x, y, z, w = q[3:7]
        out[a + 3 : a + 7] = np.array([w, x, y, z]) / np.linalg.norm([w, x, y, z])
        out[self.qpos_idx] = q[self.q_idx]
        return out
