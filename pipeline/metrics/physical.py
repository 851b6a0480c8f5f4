"""Physical plausibility of a motion: foot sliding, foot height, hand–object penetration.

Foot sliding follows CHOIS / OMOMO: for each foot point (ankle with H = 0.08 m, toe with
H = 0.04 m) and each frame where its height h is below H, its horizontal displacement to the
next frame weighted by (2 - 2^(h/H)); summed over points and frames, divided by the number of
frames, times 1000 (so mm per frame).
"""

from __future__ import annotations

import numpy as np


def foot_sliding(points: dict[str, np.ndarray], heights: dict[str, float]) -> float:
    """CHOIS foot sliding of foot-point trajectories ``points[name]`` [N, 3] with the
    contact height ``heights[name]`` (m) of each."""
    total, n = 0.0, None
    for name, p in points.items():
        p = np.asarray(p)
        n = len(p)
        h_cap = heights[name]
        disp = np.linalg.norm(p[1:, :2] - p[:-1, :2], axis=1)
        h = p[:-1, 2]
        low = h < h_cap
        total += float(np.sum(disp[low] * (2.0 - 2.0 ** (h[low] / h_cap))))
    return total / n * 1000.0 if n else 0.0


def foot_height(lowest: np.ndarray) -> float:
    """Mean height (mm) of the lowest foot point per frame [N] (0: on the floor)."""
    return float(np.mean(lowest) * 1000.0)


def penetration(sdf: np.ndarray, threshold: float) -> dict[str, float]:
    """Hand–object penetration from signed distances [N, H] (negative inside).

    Returns:
        ``mean_depth_mm``: mean over frames of the deepest penetration (0 when outside);
        ``frames_over``: share of frames deeper than ``threshold`` (m).
    """
    depth = np.maximum(-np.asarray(sdf), 0.0).reshape(len(sdf), -1).max(axis=1)
    return {"mean_depth_mm": float(depth.mean() * 1000.0), "frames_over": float(np.mean(depth > threshold))}
