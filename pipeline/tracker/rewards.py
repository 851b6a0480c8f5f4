"""Tracking rewards: Gaussian kernels exp(-err / sigma^2) of body, anchor and object errors,
contact consistency, and regularisers (weights and widths in ``conf/train_tracker``).

The total is the weighted kernel sum divided by the sum of kernel weights, minus the penalties:
1 at a perfect match, falling toward 0 with the error.
"""

from __future__ import annotations

import numpy as np

from pipeline.tracker.config import RewardConfig
from pipeline.tracker.env import Batch, TrackerEnv, quat_angle


def kernel(err: np.ndarray, sigma: float) -> np.ndarray:
    return np.exp(-err / sigma**2)


def errors(env: TrackerEnv, s: Batch, ref: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per-env squared errors against the reference frame ``ref``."""
    a = env.kin.anchor
    return {
        "anchor_pos": np.sum((s.body_pos[:, a] - ref["body_pos"][:, a]) ** 2, axis=-1),
        "anchor_ori": quat_angle(s.body_quat[:, a], ref["body_quat"][:, a]) ** 2,
        "body_pos": np.mean(np.sum((s.body_pos - ref["body_pos"]) ** 2, axis=-1), axis=-1),
        "body_ori": np.mean(quat_angle(s.body_quat, ref["body_quat"]) ** 2, axis=-1),
        "joint_vel": np.mean((s.qd - ref["qd"]) ** 2, axis=-1),
        "object_pos": np.sum((s.obj_pos - ref["obj_pos"]) ** 2, axis=-1),
        "object_ori": quat_angle(s.obj_quat, ref["obj_quat"]) ** 2,
    }


KERNELS = ("anchor_pos", "anchor_ori", "body_pos", "body_ori", "joint_vel", "object_pos", "object_ori")


def rewards(env: TrackerEnv, s: Batch, ref: dict[str, np.ndarray], cfg: RewardConfig,
            contact_guidance: bool) -> tuple[np.ndarray, dict[str, np.ndarray]]:  # fmt: skip
    """(total [N], terms {name: [N]}) of the state ``s`` against the reference ``ref``."""
    err = errors(env, s, ref)
    terms: dict[str, np.ndarray] = {}
    total = np.zeros(len(s.q))
    wsum = 0.0
    for name in KERNELS:
        k = getattr(cfg, name)
        terms[name] = kernel(err[name], k.sigma)
        total += k.weight * terms[name]
        wsum += k.weight
    if contact_guidance and cfg.contact > 0:
        terms["contact"] = np.mean(s.contacts == ref["contacts"], axis=-1)
        total += cfg.contact * terms["contact"]
        wsum += cfg.contact
    total /= max(wsum, 1e-9)
    terms["action_rate"] = np.sum((env.last_action - env.prev_action) ** 2, axis=-1)
    below = np.clip(env.soft_lo - s.q, 0.0, None)
    above = np.clip(s.q - env.soft_hi, 0.0, None)
    terms["joint_limit"] = np.sum(below + above, axis=-1)
    total -= cfg.action_rate * terms["action_rate"] + cfg.joint_limit * terms["joint_limit"]
    return total, terms
