"""End-effector poses in a reference object's frame (the object-centric representation that
demo generation re-targets to new object poses)."""

from __future__ import annotations

import numpy as np

from pipeline.skills.timeline import Timeline
from pipeline.spatial import mat_quat


def poses_in_object(
    tl: Timeline, ee: str, obj: str, start: int, stop: int, frozen: bool = False, commanded: bool = False
) -> np.ndarray:
    """[stop - start + 1, 7] rows of (x, y, z, qw, qx, qy, qz): ``ee`` in ``obj``'s frame.

    ``frozen``: in the object's frame at ``start`` (MimicGen's object-centric transform: a
    new object pose at the skill's start maps the whole segment, the object's own motion
    while it is carried included); otherwise in the object's frame at each frame.
    ``commanded``: the commanded palm poses (from the actions) instead of the measured ones.
    """
    pos_src = tl.ee_cmd_pos if commanded else tl.ee_pos
    rot_src = tl.ee_cmd_rot if commanded else tl.ee_rot
    rows = []
    for k in range(start, stop + 1):
        ref = start if frozen else k
        r_o, p_o = tl.obj_rot[obj][ref], tl.obj_pos[obj][ref]
        rel_p = r_o.T @ (pos_src[ee][k] - p_o)
        rel_r = r_o.T @ rot_src[ee][k]
        rows.append(np.concatenate([rel_p, mat_quat(rel_r)]))
    return np.array(rows)


def stance_in_object(tl: Timeline, obj: str, frame: int) -> list[float]:
    """The pelvis (x, y, yaw) in ``obj``'s planar frame (its position and yaw) at ``frame``:
    where the robot stood for the skill, to be re-targeted to a new object pose."""
    r_o, p_o = tl.obj_rot[obj][frame], tl.obj_pos[obj][frame]
    yaw_o = float(np.arctan2(r_o[1, 0], r_o[0, 0]))
    c, s = np.cos(-yaw_o), np.sin(-yaw_o)
    d = tl.pelvis_pos[frame] - p_o
    r_p = tl.pelvis_rot[frame]
    yaw_p = float(np.arctan2(r_p[1, 0], r_p[0, 0]))
    return [float(c * d[0] - s * d[1]), float(s * d[0] + c * d[1]),
            float((yaw_p - yaw_o + np.pi) % (2 * np.pi) - np.pi)]  # fmt: skip
