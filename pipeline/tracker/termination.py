"""Early termination: object deviation, an expected hand contact missing for too long, a fall
(anchor height or orientation error) or a hand/foot height error (thresholds in
``conf/train_tracker/termination``). The hand-contact rule is a contact term: it applies only
with contact guidance."""

from __future__ import annotations

import numpy as np

from pipeline.tracker.config import TerminationConfig
from pipeline.tracker.env import Batch, TrackerEnv

REASONS = ("object", "hand_contact", "anchor_height", "anchor_ori", "end_effector")


def terminations(env: TrackerEnv, s: Batch, ref: dict[str, np.ndarray], cfg: TerminationConfig,
                 contact_guidance: bool) -> dict[str, np.ndarray]:  # fmt: skip
    """{reason: [N] bool}; also advances the envs' missing-contact counters."""
    a = env.kin.anchor
    expected = ref["contacts"][:, :2] > 0.5
    env.missing = np.where(expected & (s.contacts[:, :2] < 0.5), env.missing + 1, 0)
    g = np.array([0.0, 0.0, -1.0])
    g_now = np.einsum("nji,j->ni", s.anchor_rot, g)
    g_ref = np.einsum("nji,j->ni", ref["anchor_rot"], g)
    out = {
        "object": np.linalg.norm(s.obj_pos - ref["obj_pos"], axis=-1) > cfg.object_pos_m,
        "hand_contact": np.any(env.missing > cfg.hand_contact_frames, axis=-1) & contact_guidance,
        "anchor_height": np.abs(s.body_pos[:, a, 2] - ref["body_pos"][:, a, 2]) > cfg.anchor_height_m,
        "anchor_ori": np.linalg.norm(g_now - g_ref, axis=-1) > cfg.anchor_ori,
        "end_effector": np.any(np.abs(s.points[:, :, 2] - ref["points"][:, :, 2]) > cfg.end_effector_height_m, axis=-1),
    }
    return out


def any_termination(reasons: dict[str, np.ndarray]) -> np.ndarray:
    return np.any(np.stack(list(reasons.values())), axis=0)
