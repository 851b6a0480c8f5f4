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
