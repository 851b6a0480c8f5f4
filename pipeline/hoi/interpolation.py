"""Dense motion from sparse key actions: linear positions and joint angles, slerp between 6D
rotations (back to 6D), contacts held from the previous key or linear."""

from __future__ import annotations

from enum import StrEnum

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.representation import HoiSequence


class ContactMode(StrEnum):
    hold = "hold"  # contacts hold their value between keys
    linear = "linear"


def segment_of(key_t: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segment index ``i`` (between keys i and i+1) and fraction ``u`` in [0, 1] per query time.

    Zero-length segments (repeated key times) are skipped: a query at a repeated time gets the
    last key of that time.
    """
    n = len(key_t)
    if n == 1:
        return np.zeros(len(t), dtype=int), np.zeros(len(t))
    i = np.clip(np.searchsorted(key_t, t, side="right") - 1, 0, n - 2)
    span = key_t[i + 1] - key_t[i]
    u = np.where(span > 0, (t - key_t[i]) / np.where(span > 0, span, 1.0), 1.0)
    return i, np.clip(u, 0.0, 1.0)


def interpolate(keys: HoiSequence, t: np.ndarray, contact_mode: str = "hold") -> HoiSequence:
    """The sequence at times ``t`` [M] from the key frames ``keys`` (times non-decreasing)."""
    contact_mode = ContactMode(contact_mode)  # a bad name fails here, not as a silent "linear"
    t = np.asarray(t, dtype=np.float64)
    if len(keys) == 1:
        held = keys.take(np.zeros(len(t), dtype=int))
        held.t = t
        return held
    i, u = segment_of(keys.t, t)

    def lin(a):
        uu = u.reshape(-1, *([1] * (a.ndim - 1)))
        return (1.0 - uu) * a[i] + uu * a[i + 1]

    if contact_mode == "hold":
        contacts = np.where((u >= 1.0)[:, None], keys.contacts[i + 1], keys.contacts[i])
    else:
        contacts = lin(keys.contacts)
    return HoiSequence(
        t=t,
        root_pos=lin(keys.root_pos),
        root_rot=rot.slerp_6d(keys.root_rot[i], keys.root_rot[i + 1], u),
        joints=lin(keys.joints),
        keypoints=lin(keys.keypoints),
        obj_pos=lin(keys.obj_pos),
        obj_rot=rot.slerp_6d(keys.obj_rot[i], keys.obj_rot[i + 1], u),
        contacts=contacts,
        joint_names=keys.joint_names,
        keypoint_names=keys.keypoint_names,
    )


def uniform_times(duration: float, rate_hz: float) -> np.ndarray:
    """Sample times 0, 1/rate, ... up to ``duration`` inclusive (within 1e-9)."""
    return np.arange(0.0, duration + 1e-9, 1.0 / rate_hz)
