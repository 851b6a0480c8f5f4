"""Whole-body torques: placo's DynamicsSolver (inverse-dynamics QP with planar foot contacts).

One QP per control tick on the measured state. Tasks: both feet (soft frame tasks, each with a
planar contact switched by the support phase), the horizontal CoM (planned position and
velocity), pelvis orientation and height, the caller's upper-body joint targets and a weak
posture regulariser. The upper body is part of the same QP, so arm torques include gravity and
the coupling with the legs (plain arm PD sags under gravity, DESIGN.md).
"""

from __future__ import annotations

import numpy as np

from pipeline.control.locomotion.config import SolverConfig

SIDES = ("left", "right")


class WholeBodySolver:
    """Task set of one ``placo.DynamicsSolver`` for standing and walking.

    Args:
        robot: the ``placo.HumanoidRobot`` whose state ``StateSync`` keeps measured.
        cfg: task gains and contact geometry.
        dt: control period (s).
        effort: joint name -> torque limit (Nm), the MuJoCo motors' ctrlrange.
        upper_body: joint names of the caller's upper-body targets.
        posture: joint name -> angle of the weak posture regulariser (legs).
    """

    def __init__(
        self,
        robot,
        cfg: SolverConfig,
        dt: float,
        effort: dict[str, float],
        upper_body: list[str],
        posture: dict[str, float],
    ):
        import placo

        self.robot = robot
        self.upper_body = list(upper_body)
        solver = placo.DynamicsSolver(robot)
        solver.dt = dt
        self.solver = solver

        self.feet, self.contacts = {}, {}
        for side in SIDES:
            frame = f"{side}_foot"
            task = solver.add_frame_task(frame, robot.get_T_world_frame(frame))
            task.configure(frame, "soft", cfg.feet.weight, cfg.feet.weight)
            task.position().kp = cfg.feet.kp
            task.orientation().kp = cfg.feet.kp
            contact = solver.add_planar_contact(task)
            contact.length, contact.width = cfg.contact.length, cfg.contact.width
            contact.mu, contact.weight_moments = cfg.contact.mu, cfg.contact.weight_moments
            self.feet[side], self.contacts[side] = task, contact

        self.com = solver.add_com_task(robot.com_world())
        self.com.configure("com", "soft", cfg.com.weight)
        self.com.mask.set_axises("xy")
        self.com.kp = cfg.com.kp

        self.pelvis_R = solver.add_orientation_task("pelvis", np.eye(3))
        self.pelvis_R.configure("pelvis_orientation", "soft", cfg.pelvis_orientation.weight)
        self.pelvis_R.kp = cfg.pelvis_orientation.kp

        self.pelvis_z = solver.add_position_task("pelvis", robot.get_T_world_frame("pelvis")[:3, 3])
        self.pelvis_z.configure("pelvis_height", "soft", cfg.pelvis_height.weight)
        self.pelvis_z.mask.set_axises("z")
        self.pelvis_z.kp = cfg.pelvis_height.kp

        self.arms = solver.add_joints_task()
        self.arms.configure("upper_body", "soft", cfg.upper_body.weight)
        self.arms.kp = cfg.upper_body.kp
        self.arms.set_joints({n: 0.0 for n in self.upper_body})

        # Joint limits stay off: with them the first solve is infeasible (DESIGN.md); the
        # weak posture task keeps the legs away from them instead.
        self.posture = solver.add_joints_task()
        self.posture.configure("posture", "soft", cfg.posture.weight)
        self.posture.kp = cfg.posture.kp
        self.posture.set_joints(dict(posture))

        for name, limit in effort.items():
            robot.set_torque_limit(name, float(limit))
        solver.enable_torque_limits(cfg.torque_limits)
        solver.enable_joint_limits(cfg.joint_limits)
        solver.enable_velocity_limits(False)

    def set_feet(self, poses: dict[str, np.ndarray], velocities: dict[str, np.ndarray], support: dict) -> None:
        """Foot targets (4x4 world poses, linear velocities) and which feet are in contact."""
        for side in SIDES:
            task = self.feet[side]
            task.T_world_frame = poses[side]
            task.position().dtarget_world = velocities[side]
            self.contacts[side].active = bool(support[side])

    def set_com(self, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray) -> None:
        """Horizontal CoM target and feed-forward acceleration (the z components are masked out)."""
        self.com.target_world = pos
        self.com.dtarget_world = vel
        self.com.ddtarget_world = acc

    def set_pelvis(self, yaw: float, height: float, pitch: float = 0.0) -> None:
        """Pelvis heading, height and forward pitch (positive: the trunk leans forward)."""
        c, s = np.cos(yaw), np.sin(yaw)
        cp, sp = np.cos(pitch), np.sin(pitch)
        R_pitch = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
        self.pelvis_R.R_world_frame = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ R_pitch
        self.pelvis_z.target_world = np.array([0.0, 0.0, height])

    def set_upper_body(self, targets: np.ndarray) -> None:
        for name, value in zip(self.upper_body, targets, strict=True):
            self.arms.set_joint(name, float(value))

    def solve(self):
        """One QP on the current (measured) robot state: ``(tau, success)``."""
        result = self.solver.solve(False)
        return np.asarray(result.tau), bool(result.success)
