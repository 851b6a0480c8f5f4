"""End-effector poses in a reference object's frame (the object-centric representation that
demo generation re-targets to new object poses)."""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.skills.timeline import Timeline


def _quat(rot: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, rot.reshape(-1))
    return q


def poses_in_object(tl: Timeline, ee: str, obj: str, start: int, stop: int) -> np.ndarray:
    """[stop - start + 1, 7] rows of (x, y, z, qw, qx, qy, qz): ``ee`` in ``obj``'s frame."""
    rows = []
    for k in range(start, stop + 1):
        r_o, p_o = tl.obj_rot[obj][k], tl.obj_pos[obj][k]
        rel_p = r_o.T @ (tl.ee_pos[ee][k] - p_o)
        rel_r = r_o.T @ tl.ee_rot[ee][k]
        rows.append(np.concatenate([rel_p, _quat(rel_r)]))
    return np.array(rows)
