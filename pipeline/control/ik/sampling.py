"""Random whole-body poses that are feasible by construction: random upper-body joints and
pelvis height, legs solved by placo with the feet fixed on the floor and the CoM over them.
Their palm positions are reachable targets for testing reaching."""

from __future__ import annotations

import numpy as np

from pipeline.robot.action import UPPER_BODY_JOINTS

COM_CENTRE_WEIGHT = 1e-4


def random_feasible_pose(
    ik, qpos: np.ndarray, rng: np.random.Generator, pelvis_range, spread: float, iterations: int = 150
) -> np.ndarray:
    """A full qpos: ``qpos`` with the robot moved to a random pose that keeps its feet.

    Args:
        ik: a ``WholeBodyIK`` (its placo robot and state map are used).
        qpos: starting full qpos (feet on the floor).
        rng: random generator.
        pelvis_range: (low, high) pelvis height (m).
        spread: share of each upper-body joint's range to sample in, around the start.
    """
    import placo

    robot, smap = ik.robot, ik.map
    smap.to_placo(qpos)
    solver = placo.KinematicsSolver(robot)
    solver.enable_joint_limits(True)
    solver.enable_velocity_limits(False)
    for foot in ("left_foot", "right_foot"):
        solver.add_frame_task(foot, robot.get_T_world_frame(foot)).configure(foot, "hard", 1.0, 1.0)
    solver.add_com_polygon_constraint(ik._support_polygon(), ik.cfg.com_margin).configure("com", "hard")
    targets = {}
    for name in UPPER_BODY_JOINTS:
        lo, hi = robot.get_joint_limits(name)
        q = robot.get_joint(name)
        half = spread * (hi - lo) / 2
        targets[name] = float(np.clip(q + rng.uniform(-half, half), lo + 0.05, hi - 0.05))
    posture = solver.add_joints_task()
    posture.set_joints(targets)
    posture.configure("upper", "soft", 1.0)
    height = solver.add_position_task("pelvis", np.array([0.0, 0.0, rng.uniform(*pelvis_range)]))
    height.mask.set_axises("z")
    height.configure("pelvis_height", "soft", 10.0)
    solver.add_orientation_task("pelvis", np.eye(3)).configure("pelvis_upright", "soft", 1.0)
    # A weak pull of the CoM toward the feet's midpoint (where the walker holds it); the IK
    # holds it there exactly, so these poses' palms are reached with other joint angles.
    mid = np.mean([robot.get_T_world_frame(f)[:3, 3] for f in ("left_foot", "right_foot")], axis=0)
    com = solver.add_com_task(mid)
    com.mask.set_axises("xy")
    com.configure("com_centre", "soft", COM_CENTRE_WEIGHT)
    solver.add_regularization_task(1e-4)
    for _ in range(iterations):
        solver.solve(True)
        robot.update_kinematics()
    return smap.from_placo(qpos)
