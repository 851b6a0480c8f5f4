"""Contact precision / recall / F1 of predicted against ground-truth contact labels."""

from __future__ import annotations

import numpy as np


def contact_prf(pred: np.ndarray, gt: np.ndarray) -> dict[str, float]:
    """Precision, recall and F1 over all frames and contact channels (boolean arrays of the
    same shape). With no predicted (or no true) contact, precision (recall) is 1 when the
    other side has none either, else 0."""
    pred, gt = np.asarray(pred, dtype=bool), np.asarray(gt, dtype=bool)
    tp = float(np.sum(pred & gt))
    n_pred, n_gt = float(pred.sum()), float(gt.sum())
    precision = tp / n_pred if n_pred else float(n_gt == 0)
    recall = tp / n_gt if n_gt else float(n_pred == 0)
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {"precision": precision, "recall": recall, "f1": f1}


def hand_contacts(hand_points: np.ndarray, signed_distance, threshold: float = 0.05) -> np.ndarray:
    """[N, H] contact labels: hand points [N, H, 3] within ``threshold`` of the object surface.

    ``signed_distance(points [M, 3], frame) -> [M]`` gives the distance at frame ``frame``.
    """
    n, h, _ = hand_points.shape
    return np.stack([signed_distance(hand_points[i], i) < threshold for i in range(n)]).reshape(n, h)
