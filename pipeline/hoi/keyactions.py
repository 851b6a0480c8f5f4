"""Key-action extraction (SimGenHOI): greedy max-weighted-reconstruction-error insertion.

Start from the first and last frames; interpolate between the current keys
(:func:`~pipeline.hoi.interpolation.interpolate`); add the frame with the largest weighted
reconstruction error; repeat until every segment's error is at most ``threshold`` (and, when
``max_gap_s`` > 0, no segment is longer than that). The error of a frame is

    E = w_hands Σ_hands |p - p̂| + w_feet Σ_foot points |p - p̂| + w_root |r - r̂| + w_object |o - ô|
        + w_joints mean|q - q̂| + w_rotations (|R6 - R̂6|_root + |R6 - R̂6|_object) + w_contacts Σ|c - ĉ|

(metres for positions, radians for joints, 6D distance for rotations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from omegaconf import MISSING

from pipeline.hoi.interpolation import ContactMode, interpolate
from pipeline.hoi.representation import HoiSequence


@dataclass
class ErrorWeights:
    hands: float = MISSING
    feet: float = MISSING
    root: float = MISSING
    object: float = MISSING
    joints: float = MISSING
    rotations: float = MISSING
    contacts: float = MISSING


@dataclass
class KeyActionConfig:
    enabled: bool = MISSING  # false: every frame is a key (the dense ablation)
    threshold: float = MISSING  # max weighted error per frame inside a segment
    max_gap_s: float = MISSING  # split segments longer than this (0: no limit)
    contact_mode: ContactMode = MISSING
    weights: ErrorWeights = MISSING


def frame_errors(seq: HoiSequence, recon: HoiSequence, w: ErrorWeights) -> np.ndarray:
    """Weighted reconstruction error [N] of ``recon`` against ``seq`` (same frames)."""
    kp = np.linalg.norm(seq.keypoints - recon.keypoints, axis=-1)  # [N, K]
    hands = np.array(["hand" in n for n in seq.keypoint_names])
    err = w.hands * kp[:, hands].sum(axis=1) + w.feet * kp[:, ~hands].sum(axis=1)
    err += w.root * np.linalg.norm(seq.root_pos - recon.root_pos, axis=1)
    err += w.object * np.linalg.norm(seq.obj_pos - recon.obj_pos, axis=1)
    if seq.joints.shape[1]:
        err += w.joints * np.abs(seq.joints - recon.joints).mean(axis=1)
    err += w.rotations * (
        np.linalg.norm(seq.root_rot - recon.root_rot, axis=1) + np.linalg.norm(seq.obj_rot - recon.obj_rot, axis=1)
    )
    err += w.contacts * np.abs(seq.contacts - recon.contacts).sum(axis=1)
    return err


def extract_key_actions(
    seq: HoiSequence, cfg: KeyActionConfig, max_keys: int | None = None, min_keys: int = 2
) -> np.ndarray:
    """Sorted frame indices of the key actions of ``seq`` (always includes first and last).

    ``max_keys`` caps the count; ``min_keys`` keeps inserting the worst frame below the
    threshold until that many keys exist (or every frame is a key).
    """
    n = len(seq)
    if n <= 2 or not cfg.enabled:
        return np.arange(n)
    keys = [0, n - 1]
    worst: dict[int, tuple[float, int]] = {}  # segment start -> (max error, frame)

    def score(a: int, b: int) -> tuple[float, int]:
        if b - a < 2:
            return 0.0, -1
        inner = np.arange(a + 1, b)
        recon = interpolate(seq.take([a, b]), seq.t[inner], cfg.contact_mode)
        e = frame_errors(seq.take(inner), recon, cfg.weights)
        j = int(np.argmax(e))
        if e[j] <= cfg.threshold and cfg.max_gap_s > 0 and seq.t[b] - seq.t[a] > cfg.max_gap_s:
            return np.inf, (a + b) // 2  # too long a segment: split in the middle
        return float(e[j]), int(inner[j])

    worst[0] = score(0, n - 1)
    while max_keys is None or len(keys) < max_keys:
        start = max(worst, key=lambda s: worst[s][0])
        err, frame = worst[start]
        if frame < 0 or (err <= cfg.threshold and len(keys) >= min_keys):
            break
        pos = keys.index(start)
        end = keys[pos + 1]
        keys.insert(pos + 1, frame)
        worst[start], worst[frame] = score(start, frame), score(frame, end)
    return np.asarray(keys)


@dataclass
class KeyActionReport:
    frames: int
    keys: int
    compression_ratio: float  # frames / keys
    mean_error: float  # weighted error, mean over frames
    max_error: float
    keypoint_error_mm: float  # mean hand/foot point error over frames

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def reconstruct(seq: HoiSequence, keys: np.ndarray, contact_mode: str) -> HoiSequence:
    """The dense sequence interpolated back from the frames ``keys`` of ``seq``."""
    return interpolate(seq.take(keys), seq.t, contact_mode)


def report(seq: HoiSequence, keys: np.ndarray, cfg: KeyActionConfig) -> KeyActionReport:
    """Compression and reconstruction error of extracting ``keys`` from ``seq``."""
    recon = reconstruct(seq, keys, cfg.contact_mode)
    e = frame_errors(seq, recon, cfg.weights)
    kp = np.linalg.norm(seq.keypoints - recon.keypoints, axis=-1)
    return KeyActionReport(
        frames=len(seq),
        keys=len(keys),
        compression_ratio=len(seq) / max(1, len(keys)),
        mean_error=float(e.mean()),
        max_error=float(e.max()),
        keypoint_error_mm=float(kp.mean() * 1000.0),
    )
