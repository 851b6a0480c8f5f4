"""MuJoCo state -> placo robot state, and placo torques -> MuJoCo motor order.

The controller closes the loop on what MuJoCo measures: every tick the placo model is set to
the simulated base pose, base velocity and joint state before the inverse-dynamics QP runs.
"""

from __future__ import annotations

import numpy as np

from pipeline.control.placo_model import PLACO_BASE_OFFSET
from pipeline.sim.scene import RobotIndex
from pipeline.spatial import quat_to_mat


class StateSync:
    """Copies the measured MuJoCo state into a placo robot (same MJCF, different layout).

    Args:
        index: where the robot lives in the MuJoCo model.
        robot: the ``placo.HumanoidRobot`` built from the same MJCF.
    """

    def __init__(self, index: RobotIndex, robot):
        self.robot = robot
        self.names = list(index.joint_names)
        self.mj_q = np.asarray(index.qpos_adr)
        self.mj_v = np.asarray(index.dof_adr)
        self.placo_q = np.array([robot.get_joint_offset(n) for n in self.names])
        self.placo_v = np.array([robot.get_joint_v_offset(n) for n in self.names])
        self.base_q = index.base_qpos_adr
        self.base_v = index.base_dof_adr
        self._q = np.array(robot.state.q, dtype=float)
        self._qd = np.zeros(len(robot.state.qd))

    def pull(self, data) -> None:
        """Set the placo state from ``data`` and update its kinematics."""
        a, b = self.base_q, self.base_v
        q, qd = self._q, self._qd
        # placo's MJCF loader puts the root at the MJCF pelvis height: base z is relative to it.
        q[0:3] = data.qpos[a : a + 3]
        q[2] -= PLACO_BASE_OFFSET
        w, x, y, z = data.qpos[a + 3 : a + 7]
        q[3:7] = (x, y, z, w)  # placo (pinocchio) quaternions are xyzw, MuJoCo's wxyz
        q[self.placo_q] = data.qpos[self.mj_q]
        # pinocchio wants the free-flyer linear velocity in the base frame (MuJoCo: world);
        # the angular velocity is in the base frame in both.
        qd[0:3] = quat_to_mat([w, x, y, z]).T @ data.qvel[b : b + 3]
        qd[3:6] = data.qvel[b + 3 : b + 6]
        qd[self.placo_v] = data.qvel[self.mj_v]
        self.robot.state.q = q
        self.robot.state.qd = qd
        self.robot.update_kinematics()

    def torques(self, tau: np.ndarray) -> np.ndarray:
        """The solver's generalized forces reordered to ``RobotIndex.motor_ids`` order."""
        return np.asarray(tau)[self.placo_v]

    def joint_positions(self, data) -> np.ndarray:
        """Hinge angles in MJCF order."""
        return data.qpos[self.mj_q]
