"""What ``train_policy`` builds around the trainer: the chosen policy's LeRobot config, the
fingerprint a training state resumes under, and the LeRobot pretrained-model export."""

from __future__ import annotations

import dataclasses
import hashlib
import json

from pipeline.artifacts.atomic import atomic_path
from pipeline.errors import HoiforgeError
from pipeline.policy.factory import make_config


def export(policy, pre, post, path) -> None:
    """``path`` in LeRobot's pretrained-model layout, atomically."""
    with atomic_path(path) as tmp:
        policy.save_pretrained(tmp)
        pre.save_pretrained(tmp)
        post.save_pretrained(tmp)


def policy_config(tc):
    """The LeRobot config of the chosen policy: its fields from ``train_policy.policies``, the
    shared ``normalization``."""
    from lerobot.configs.types import NormalizationMode

    try:
        norm = {k: NormalizationMode(v) for k, v in tc.normalization.items()}
    except ValueError as e:
        raise HoiforgeError(f"train_policy.normalization: {e}") from e
    args = dict(tc.policies.get(tc.policy) or {})
    return make_config(tc.policy, {**args, "normalization_mapping": norm})


def fingerprint(pcfg, tc, digest: str, seed: int, n_val: int) -> str:
    """What a training state depends on (resume refuses a state with another fingerprint)."""
    train_keys = {k: v for k, v in dataclasses.asdict(tc.train).items() if k in ("steps", "batch_size")}
    parts = [pcfg.type, dataclasses.asdict(pcfg), train_keys, digest, seed, n_val, tc.camera]
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:16]
