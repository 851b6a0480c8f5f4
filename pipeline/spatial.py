"""Small rotation helpers. Quaternions are wxyz (MuJoCo's convention) throughout."""

from __future__ import annotations

import math

import mujoco
import numpy as np


def yaw_quat(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


def euler_deg_quat(euler_deg) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.radians(np.asarray(euler_deg, dtype=float)), "xyz")
    return quat


def rotate_z(vec, yaw_rad: float) -> np.ndarray:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    x, y, z = vec
    return np.array([c * x - s * y, s * x + c * y, z])


def tilt_deg(quat_wxyz) -> float:
    """Angle between a body's z axis and world up, in degrees."""
    _w, x, y, _z = quat_wxyz
    up_z = 1.0 - 2.0 * (x * x + y * y)
    return math.degrees(math.acos(max(-1.0, min(1.0, up_z))))


def quat_yaw(quat_wxyz) -> float:
    w, x, y, z = quat_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
