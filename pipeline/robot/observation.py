"""``observation.state``: the proprioception every dataset the project writes carries.

=======  =================================================================
0-28     joint positions (rad), the 29 hinges in MJCF order
29-57    joint velocities (rad/s)
58-60    gravity direction in the pelvis frame (unit vector)
61-63    pelvis angular velocity in the pelvis frame (rad/s)
64-66    pelvis linear velocity in the heading frame (m/s)
67       pelvis height above the floor (m)
68-69    palm adhesion activation (left, right) in [0, 1]
=======  =================================================================
"""

from __future__ import annotations

import numpy as np

from pipeline.spatial import quat_to_mat, quat_yaw, rotate_z


def state_names(joint_names: list[str]) -> list[str]:
    return [
        *(f"{j}_pos" for j in joint_names),
        *(f"{j}_vel" for j in joint_names),
        "gravity_x", "gravity_y", "gravity_z",
        "base_ang_vel_x", "base_ang_vel_y", "base_ang_vel_z",
        "base_lin_vel_x", "base_lin_vel_y", "base_lin_vel_z",
        "pelvis_height",
        "adhesion_left", "adhesion_right",
    ]  # fmt: skip


def proprioception(qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray, scene) -> np.ndarray:
    """observation.state from full qpos/qvel/ctrl vectors (works on recorded states too)."""
    r = scene.robot
    a, v = r.base_qpos_adr, r.base_dof_adr
    quat = qpos[a + 3 : a + 7]
    rot = quat_to_mat(quat)
    gravity = rot.T @ np.array([0.0, 0.0, -1.0])
    # MuJoCo free joint: linear velocity in world, angular velocity in the body frame.
    lin_heading = rotate_z(qvel[v : v + 3], -quat_yaw(quat))
    adhesion = [ctrl[r.adhesion_ids[s]] for s in ("left", "right")]
    return np.concatenate([
        qpos[r.qpos_adr], qvel[r.dof_adr], gravity, qvel[v + 3 : v + 6], lin_heading,
        [qpos[a + 2]], adhesion,
    ])  # fmt: skip
