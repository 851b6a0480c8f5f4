"""Deviation from ground truth on time-aligned dense motion: MPJPE and pose errors."""

from __future__ import annotations

import numpy as np


def mpjpe_mm(pred: np.ndarray, gt: np.ndarray) -> float:
    """Mean per-joint position error (mm) of body positions [N, J, 3] against [N, J, 3]."""
    return float(np.linalg.norm(np.asarray(pred) - np.asarray(gt), axis=-1).mean() * 1000.0)


def position_error(pred: np.ndarray, gt: np.ndarray) -> float:
    """Mean distance (m) between positions [N, 3]."""
    return float(np.linalg.norm(np.asarray(pred) - np.asarray(gt), axis=-1).mean())


def orientation_error(pred: np.ndarray, gt: np.ndarray) -> float:
    """Mean geodesic angle (rad) between rotation matrices [N, 3, 3]."""
    rel = np.swapaxes(pred, -1, -2) @ gt
    cos = (np.trace(rel, axis1=-2, axis2=-1) - 1.0) / 2.0
    return float(np.arccos(np.clip(cos, -1.0, 1.0)).mean())


def time_aligned(t_pred: np.ndarray, t_gt: np.ndarray) -> np.ndarray:
    """Times on the predicted clock matching ``t_gt``: both spans mapped onto each other
    linearly (a generated motion may last longer or shorter than the ground truth)."""
    t_pred, t_gt = np.asarray(t_pred), np.asarray(t_gt)
    span_gt = t_gt[-1] - t_gt[0]
    u = (t_gt - t_gt[0]) / span_gt if span_gt > 0 else np.zeros_like(t_gt)
    return t_pred[0] + u * (t_pred[-1] - t_pred[0])
