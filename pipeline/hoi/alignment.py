"""A retrieved motion adapted to the query's conditions, object-centrically (as MimicGen adapts a
source demo to a new object pose): the retrieved key sequence was recorded for another object
pose, waypoints and target, so before it starts sampling

- the object is moved onto the query's conditions: until the first hand contact it rests at
  the query's initial pose (position and orientation); after it, its offset runs through the
  query's waypoints (x, y) to the query's target, the height offset blending from the initial
  one to the target's;
- the humanoid follows the object: its pelvis, hand and foot points shift by the object's x, y
  offset, ramped in smoothly from zero at the query's initial state (given, kept) to the full
  offset at the first contact, so the approach walks to where the object now is and the hands
  meet it there.

Joints are kept; what the keys' joints and points disagree on after the shift the
post-processing resolves (:mod:`pipeline.hoi.postprocess`: key points from forward kinematics).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.query import HoiQuery
from pipeline.hoi.representation import HoiSequence

# Retrieved keys are training motions: their contacts are 0 or 1 (thresholded distances).
CONTACT = 0.5


def _smoothstep(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def first_contact(keys: HoiSequence) -> int:
    """Index of the first key where a hand touches the object (the last key when none does)."""
    touched = np.flatnonzero(keys.contacts[:, :2].max(axis=1) > CONTACT)
    return int(touched[0]) if len(touched) else len(keys) - 1


def object_offsets(keys: HoiSequence, query: HoiQuery) -> np.ndarray:
    """[N, 3] per-key offset that moves ``keys``' object onto the query's conditions."""
    n, c = len(keys), first_contact(keys)
    d0 = query.initial.obj_pos[0] - keys.obj_pos[0]
    d_end = np.asarray(query.target, dtype=np.float64) - keys.obj_pos[-1]
    off = np.tile(d0, (n, 1))
    slots = [g for g in sorted(query.waypoints) if c < g < n - 1]
    at = [c, *slots, n - 1]
    xy = np.array([d0[:2], *[np.asarray(query.waypoints[g]) - keys.obj_pos[g, :2] for g in slots], d_end[:2]])
    k = np.arange(c, n)
    for d in range(2):
        off[c:, d] = np.interp(k, at, xy[:, d])
    off[c:, 2] = np.interp(k, [c, n - 1], [d0[2], d_end[2]])
    return off


def align_to_query(keys: HoiSequence, query: HoiQuery) -> HoiSequence:
    """``keys`` (the query's key count, global, starting at its initial pelvis frame) adapted
    to ``query``'s object conditions (module docstring)."""
    off = object_offsets(keys, query)
    r0 = rot.sixd_to_matrix(query.initial.obj_rot[0]) @ rot.sixd_to_matrix(keys.obj_rot[0]).T
    obj_rot = rot.matrix_to_6d(r0[None] @ rot.sixd_to_matrix(keys.obj_rot))
    c = first_contact(keys)
    ramp = _smoothstep((keys.t - keys.t[0]) / max(float(keys.t[c] - keys.t[0]), 1e-9))
    body = np.zeros_like(off)
    body[:, :2] = ramp[:, None] * off[:, :2]
    return replace(keys, obj_pos=keys.obj_pos + off, obj_rot=obj_rot, root_pos=keys.root_pos + body,
                   keypoints=keys.keypoints + body[:, None, :])  # fmt: skip
