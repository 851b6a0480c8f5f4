"""Whole-body torques: placo's DynamicsSolver (inverse-dynamics QP with foot contacts).

One QP per control tick on the measured state. Tasks: both feet (soft frame tasks, each with
contacts switched by the support phase: a planar contact in double support, four corner point
contacts on the stance sole in single support), the horizontal CoM (planned position and
velocity), pelvis orientation and height, the caller's upper-body joint targets and a weak
posture regulariser. The upper body is part of the same QP, so arm torques include gravity and
the coupling with the legs (plain arm PD sags under gravity, DESIGN.md).
"""

from __future__ import annotations

import numpy as np

from pipeline.control.locomotion.config import ContactConfig, ContactModel, SolverConfig

SIDES = ("left", "right")
DIAMOND = np.array([[np.sqrt(0.5), -np.sqrt(0.5), 0.0], [np.sqrt(0.5), np.sqrt(0.5), 0.0], [0.0, 0.0, 1.0]])
CORNERS = {"front_left": (1, 1), "front_right": (1, -1), "back_left": (-1, 1), "back_right": (-1, -1)}


def corner_frames(side: str) -> list[str]:
    """Names of the placo-only sole-corner frames of one foot."""
    return [f"{side}_sole_{corner}" for corner in CORNERS]


def sole_corner_frames(c: ContactConfig) -> dict[str, tuple[str, list[float]]]:
    """The sole-corner frames for ``load_placo_robot(frames=...)``: the contact rectangle's
    corners in the plane of each ``<side>_foot`` frame (none for the planar contact)."""
    if c.model == "planar":
        return {}
    return {
        f"{side}_sole_{corner}": (f"{side}_foot", [sx * c.length / 2, sy * c.width / 2, 0.0])
        for side in SIDES
        for corner, (sx, sy) in CORNERS.items()
    }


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

        self.feet = {}
        for side in SIDES:
            frame = f"{side}_foot"
            task = solver.add_frame_task(frame, robot.get_T_world_frame(frame))
            task.configure(frame, "soft", cfg.feet.weight, cfg.feet.weight)
            task.position().kp = cfg.feet.kp
            task.orientation().kp = cfg.feet.kp
            self.feet[side] = task
        self.model = ContactModel(cfg.contact.model)
        # side -> placo's planar Contact6D (None: corners only), side -> its corner point contacts
        self.planar = {s: self._planar_contact(solver, self.feet[s], cfg.contact) for s in SIDES}
        self.corners = {s: self._corner_contacts(solver, s, cfg.contact) for s in SIDES}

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

    def _planar_contact(self, solver, task, c: ContactConfig):
        if self.model == "corners":
            return None
        contact = solver.add_planar_contact(task)
        contact.length, contact.width = c.length, c.width
        contact.mu, contact.weight_moments = c.mu, c.weight_moments
        return contact

    def _corner_contacts(self, solver, side: str, c: ContactConfig) -> list:
        """Four unilateral point contacts at the corners of one sole's contact rectangle.

        placo's planar contact bounds the CoP and the tangential force but not the yaw moment
        (placo ``Contact6D::add_constraints``), so the QP could ask a stance sole for a twist
        it cannot transmit, most of all with the CoP near an edge: after wide capture steps
        the stance sole spun about the vertical (docs/control.md). With a friction pyramid at
        each corner the sole's wrench stays in the rectangle's contact wrench cone: CoP inside,
        no slip, and the yaw moment bounded by what the corner forces can hold.
        """
        if self.model == "planar":
            return []
        contacts = []
        for name in corner_frames(side):
            point = self.solver.add_position_task(name, self.robot.get_T_world_frame(name)[:3, 3])
            # the task only lends the contact its Jacobian; the foot's frame task moves the foot
            point.configure(name, "soft", 0.0)
            point.kp = 0.0
            contact = solver.add_unilateral_point_contact(point)
            # placo bounds |f_x|, |f_y| <= mu f_z in the surface frame, a box that reaches
            # mu * sqrt(2) on its diagonals (outside the friction circle); turned 45 degrees
            # with mu / sqrt(2) it is the diamond |f_x| + |f_y| <= mu f_z, inside the circle
            # and exactly MuJoCo's pyramidal cone (condim 3). The sole's yaw moment comes from
            # corner forces across the diagonals, where the box overstated it by 40 %.
            contact.R_world_surface = DIAMOND
            contact.mu, contact.weight_forces = c.mu / np.sqrt(2.0), c.weight_forces
            contacts.append(contact)
        return contacts

    def contact_wrench(self, side: str) -> np.ndarray:
        """The QP's last wrench on one sole: world-aligned force and moment about the foot frame
        (zero when it is not in contact)."""
        out = np.zeros(6)
        T = self.robot.get_T_world_frame(f"{side}_foot")
        planar = self.planar[side]
        if planar is not None and planar.active:
            w = np.asarray(planar.wrench, float).ravel()  # in the foot frame
            out += np.concatenate([T[:3, :3] @ w[:3], T[:3, :3] @ w[3:]])
        for contact, name in zip(self.corners[side], corner_frames(side), strict=False):  # none: planar
            if contact.active:
                f = np.asarray(contact.wrench, float).ravel()[:3]
                out[:3] += f
                out[3:] += np.cross(self.robot.get_T_world_frame(name)[:3, 3] - T[:3, 3], f)
        return out

    def set_feet(self, poses: dict[str, np.ndarray], velocities: dict[str, np.ndarray], support: dict) -> None:
        """Foot targets (4x4 world poses, linear velocities) and which feet are in contact."""
        both = bool(support["left"] and support["right"])
        for side in SIDES:
            task = self.feet[side]
            task.T_world_frame = poses[side]
            task.position().dtarget_world = velocities[side]
            on = bool(support[side])
            # hybrid: the planar contact in double support, where the two feet hold any yaw
            # moment with opposite tangential forces 0.24 m apart (and the QP costs half)
            planar = on and (self.model == "planar" or (self.model == "hybrid" and both))
            if self.planar[side] is not None:
                self.planar[side].active = planar
            for contact in self.corners[side]:
                contact.active = on and not planar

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
