"""Condition matching: how well a generated object trajectory meets its waypoints and target."""

from __future__ import annotations

import numpy as np


def waypoint_xy_error(obj_xy: np.ndarray, waypoints_xy: np.ndarray) -> float:
    """Mean planar distance (m) between the object at the waypoint times [W, 2] and the
    waypoints [W, 2]; NaN without waypoints."""
    if len(waypoints_xy) == 0:
        return float("nan")
    return float(np.linalg.norm(np.asarray(obj_xy) - np.asarray(waypoints_xy), axis=-1).mean())


def final_target_error(obj_pos_final: np.ndarray, target: np.ndarray) -> float:
    """Distance (m) between the object's final position [3] and the target [3]."""
    return float(np.linalg.norm(np.asarray(obj_pos_final) - np.asarray(target)))
