"""Rotation conversions used by the HOI representation (numpy, batched over leading axes).

Quaternions are **wxyz** (the project convention). The 6D representation (Zhou et al., 2019)
is the first two *columns* of the rotation matrix, ``[r00, r10, r20, r01, r11, r21]``; it is
continuous, and Gram-Schmidt maps any 6-vector back onto SO(3).
"""

from __future__ import annotations

import numpy as np

from pipeline.spatial import quat_to_mat


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """[..., 4] wxyz (any norm) -> [..., 3, 3]."""
    return quat_to_mat(q, normalise=True)


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """[..., 3, 3] -> [..., 4] wxyz with w >= 0 (Shepperd's method, stable for all angles)."""
    r = np.asarray(m, dtype=np.float64)
    r00, r11, r22 = r[..., 0, 0], r[..., 1, 1], r[..., 2, 2]
    tr = r00 + r11 + r22
    d21, d02, d10 = r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]
    s01, s02, s12 = r[..., 0, 1] + r[..., 1, 0], r[..., 0, 2] + r[..., 2, 0], r[..., 1, 2] + r[..., 2, 1]
    cands = []
    for diag, build in (
        (tr, lambda s: (0.25 * s, d21 / s, d02 / s, d10 / s)),
        (r00, lambda s: (d21 / s, 0.25 * s, s01 / s, s02 / s)),
        (r11, lambda s: (d02 / s, s01 / s, 0.25 * s, s12 / s)),
        (r22, lambda s: (d10 / s, s02 / s, s12 / s, 0.25 * s)),
    ):
        k = 1.0 + 2.0 * diag - tr if diag is not tr else 1.0 + tr
        s = 2.0 * np.sqrt(np.maximum(k, 1e-12))
        cands.append(np.stack(build(s), axis=-1))
    pick = np.argmax(np.stack([tr, r00, r11, r22], axis=-1), axis=-1)
    q = np.take_along_axis(np.stack(cands, axis=-2), pick[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def matrix_to_6d(m: np.ndarray) -> np.ndarray:
    """[..., 3, 3] -> [..., 6]: the first two columns."""
    m = np.asarray(m, dtype=np.float64)
    return np.concatenate([m[..., :, 0], m[..., :, 1]], axis=-1)


def sixd_to_matrix(d6: np.ndarray) -> np.ndarray:
    """[..., 6] -> [..., 3, 3] by Gram-Schmidt (the nearest rotation to any 6-vector)."""
    d6 = np.asarray(d6, dtype=np.float64)
    a1, a2 = d6[..., :3], d6[..., 3:]
    b1 = a1 / np.maximum(np.linalg.norm(a1, axis=-1, keepdims=True), 1e-12)
    a2 = a2 - np.sum(b1 * a2, axis=-1, keepdims=True) * b1
    b2 = a2 / np.maximum(np.linalg.norm(a2, axis=-1, keepdims=True), 1e-12)
    b3 = np.cross(b1, b2)
    return np.stack([b1, b2, b3], axis=-1)


def quat_to_6d(q: np.ndarray) -> np.ndarray:
    return matrix_to_6d(quat_to_matrix(q))


def sixd_to_quat(d6: np.ndarray) -> np.ndarray:
    return matrix_to_quat(sixd_to_matrix(d6))


def yaw_of(m: np.ndarray) -> np.ndarray:
    """Heading (rotation about world z) of [..., 3, 3] rotations: the x axis projected on xy."""
    return np.arctan2(m[..., 1, 0], m[..., 0, 0])


def rot_z(yaw: np.ndarray | float) -> np.ndarray:
    """[..., 3, 3] rotations about z."""
    yaw = np.asarray(yaw, dtype=np.float64)
    c, s = np.cos(yaw), np.sin(yaw)
    z, o = np.zeros_like(yaw), np.ones_like(yaw)
    return np.stack([c, -s, z, s, c, z, z, z, o], axis=-1).reshape(*yaw.shape, 3, 3)


def slerp(q0: np.ndarray, q1: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Spherical interpolation of wxyz quaternions [..., 4] at fractions ``u`` [...] (shortest arc)."""
    q0 = q0 / np.linalg.norm(q0, axis=-1, keepdims=True)
    q1 = q1 / np.linalg.norm(q1, axis=-1, keepdims=True)
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)
    dot = np.clip(np.abs(dot), -1.0, 1.0)
    u = np.asarray(u, dtype=np.float64)[..., None]
    theta = np.arccos(dot)
    sin = np.sin(theta)
    near = sin < 1e-6
    w0 = np.where(near, 1.0 - u, np.sin((1.0 - u) * theta) / np.where(near, 1.0, sin))
    w1 = np.where(near, u, np.sin(u * theta) / np.where(near, 1.0, sin))
    q = w0 * q0 + w1 * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def slerp_6d(a: np.ndarray, b: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Interpolate 6D rotations [..., 6] by slerp between their rotations, back to 6D."""
    return quat_to_6d(slerp(sixd_to_quat(a), sixd_to_quat(b), u))
