"""Small spatial helpers shared by every layer: rotations (quaternions are wxyz, MuJoCo's
convention, throughout), MuJoCo ids by name, id masks and palm-site sides. Depends on numpy,
MuJoCo and the project's error type only."""

from __future__ import annotations

import math
from collections.abc import Iterable

import mujoco
import numpy as np

from pipeline.errors import ConfigError

# -- rotations -------------------------------------------------------------------------------


def yaw_quat(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


def euler_deg_quat(euler_deg) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.radians(np.asarray(euler_deg, dtype=float)), "xyz")
    return quat


def euler_deg_mat(euler_deg) -> np.ndarray:
    """(3, 3) rotation of intrinsic xyz Euler angles in degrees."""
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, euler_deg_quat(euler_deg))
    return m.reshape(3, 3)


def yaw_mat(yaw_rad: float) -> np.ndarray:
    """(3, 3) rotation about world z."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def quat_to_mat(q, normalise: bool = False) -> np.ndarray:
    """(..., 4) wxyz quaternions -> (..., 3, 3) rotation matrices (``normalise``: of any norm)."""
    q = np.asarray(q, dtype=np.float64)
    if normalise:
        q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def mat_quat(rot: np.ndarray) -> np.ndarray:
    """wxyz quaternion of a (3, 3) rotation (MuJoCo's conversion)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(rot, dtype=np.float64).reshape(-1))
    return q


def mat_yaw(rot: np.ndarray) -> float:
    """Heading of a (3, 3) rotation: its x axis projected on the xy plane."""
    return math.atan2(rot[1, 0], rot[0, 0])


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


# -- MuJoCo ids --------------------------------------------------------------------------------
# -- MuJoCo ids --------------------------------------------------------------------------------

_KINDS = {
    "body": mujoco.mjtObj.mjOBJ_BODY,
    "site": mujoco.mjtObj.mjOBJ_SITE,
    "joint": mujoco.mjtObj.mjOBJ_JOINT,
    "geom": mujoco.mjtObj.mjOBJ_GEOM,
    "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR,
    "camera": mujoco.mjtObj.mjOBJ_CAMERA,
}


def mj_id(model, kind: str, name: str, *, optional: bool = False, where: str = "the scene") -> int:
    """MuJoCo's id of the ``kind`` (body, site, joint, geom, actuator, camera) named ``name``.

    A missing name raises ``ConfigError`` ``"<where>: no <kind> '<name>' in the model"``
    (``where`` names the config key the name came from); ``optional=True`` returns MuJoCo's
    "none", -1, instead, for lookups where a missing name is an answer (a point that may be a
    site or a body)."""
    i = mujoco.mj_name2id(model, _KINDS[kind], name)
    if i < 0 and not optional:
        raise ConfigError(f"{where}: no {kind} '{name}' in the model")
    return int(i)


# Boolean masks over MuJoCo ids: indexing one is ~10x cheaper than ``np.isin`` in code that
# runs at every control tick or recorded state.


def id_mask(n: int, ids: Iterable[int]) -> np.ndarray:
    """(n,) bool, True at ``ids`` (negative ids, MuJoCo's "none", are left out)."""
    out = np.zeros(n, bool)
    idx = [int(i) for i in ids if int(i) >= 0]
    out[np.asarray(idx, dtype=int)] = True
    return out


def pair_mask(n: int, a: Iterable[int], b: Iterable[int]) -> np.ndarray:
    """(n, n) bool, True where one id is in ``a`` and the other in ``b`` (either order): one
    lookup per contact pair instead of four masks and three boolean operations."""
    in_a, in_b = id_mask(n, a), id_mask(n, b)
    return np.outer(in_a, in_b) | np.outer(in_b, in_a)


# -- palm sites --------------------------------------------------------------------------------


def site_side(site: str) -> str:
    """``left`` or ``right``: the side of a palm site name (``left_palm``)."""
    return site.split("_")[0]
