"""Joint PD on the torque motors: the simplest controller, used to hold a pose."""

from __future__ import annotations

import numpy as np

from pipeline.robot.config import GainGroup
from pipeline.sim.robot_spec import match_group
from pipeline.sim.scene import Scene


class JointPD:
    """tau = kp (q* - q) + kd (qd* - qd), clipped to the motors' effort limits."""

    def __init__(self, scene: Scene, gains: list[GainGroup]):
        r = scene.robot
        groups = [match_group(n, gains, "stand_gains") for n in r.joint_names]
        self.kp = np.array([g.kp for g in groups])
        self.kd = np.array([g.kd for g in groups])
        self.qpos_adr, self.dof_adr, self.motor_ids = r.qpos_adr, r.dof_adr, r.motor_ids
        rng = scene.model.actuator_ctrlrange[self.motor_ids]
        self.lo, self.hi = rng[:, 0], rng[:, 1]

    def torques(self, data, q_target: np.ndarray, qd_target: np.ndarray | None = None) -> np.ndarray:
        q, qd = data.qpos[self.qpos_adr], data.qvel[self.dof_adr]
        err_d = -qd if qd_target is None else qd_target - qd
        return np.clip(self.kp * (q_target - q) + self.kd * err_d, self.lo, self.hi)

    def apply(self, data, q_target: np.ndarray) -> None:
        data.ctrl[self.motor_ids] = self.torques(data, q_target)
