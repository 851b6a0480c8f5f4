"""Key-action tokens and the overlapping windows the denoiser sees.

A token is one key action: ``[dt, features...]`` where ``dt`` is the time since the previous
key (0 for a window's first token) and the features are those of
:class:`~pipeline.hoi.representation.HoiSequence` in the window's canonical frame (the pelvis
of its first key). A sequence of ``n`` keys is cut into windows of ``K`` tokens that start
every ``K - overlap`` keys; the last window is shifted back to end on the last key, so
windows never need padding when ``n >= K`` (and :func:`pad_keys` repeats the last key with
``dt = 0`` otherwise). Window ``w`` shares its first ``prefix`` tokens with the windows before
it: that prefix is what the masked motion passes on in autoregressive generation.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from omegaconf import MISSING

from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global


@dataclass
class WindowConfig:
    keys: int = MISSING  # tokens per window
    overlap: int = MISSING  # tokens shared with the previous window (>= 1)
    waypoint_every: int = MISSING  # object xy waypoint on every n-th key (global key index)


@dataclass
class Window:
    start: int  # global index of the first key
    prefix: int  # leading tokens given by earlier windows (1 for the first: the initial state)
    is_last: bool


def window_plan(n_keys: int, cfg: WindowConfig) -> list[Window]:
    """Windows covering keys ``0 .. n_keys-1`` (``n_keys >= cfg.keys``)."""
    k, hop = cfg.keys, cfg.keys - cfg.overlap
    if hop < 1 or cfg.overlap < 1:
        raise ValueError(f"window: need 1 <= overlap < keys, got keys={k}, overlap={cfg.overlap}")
    if n_keys <= k:
        return [Window(0, 1, True)]
    starts = [*list(range(0, n_keys - k, hop)), n_keys - k]
    out = [Window(starts[0], 1, False)]
    for prev, s in itertools.pairwise(starts):
        out.append(Window(s, prev + k - s, False))
    out[-1].is_last = True
    return out


def pad_keys(keys: HoiSequence, k: int) -> HoiSequence:
    """Repeat the last key (zero-length segments) until there are at least ``k`` keys."""
    if len(keys) >= k:
        return keys
    idx = np.concatenate([np.arange(len(keys)), np.full(k - len(keys), len(keys) - 1)])
    return keys.take(idx)


def tokens(keys: HoiSequence) -> np.ndarray:
    """[n, 1 + D] tokens of a key sequence in its current frame (first dt = 0)."""
    dt = np.diff(keys.t, prepend=keys.t[:1])
    return np.concatenate([dt[:, None], keys.features()], axis=1)


def window_tokens(keys: HoiSequence, w: Window, k: int) -> tuple[np.ndarray, PlanarFrame]:
    """Tokens of window ``w`` in its canonical frame, and that frame (global keys in)."""
    part = keys.take(slice(w.start, w.start + k))
    frame = PlanarFrame.of_root(part, 0)
    x = tokens(to_canonical(part, frame))
    x[0, 0] = 0.0
    return x, frame


def from_tokens(x: np.ndarray, frame: PlanarFrame, t0: float, like: HoiSequence) -> HoiSequence:
    """Global key sequence from window tokens (negative ``dt`` clipped to 0)."""
    t = t0 + np.cumsum(np.maximum(x[:, 0], 0.0))
    t[0] = t0
    seq = HoiSequence.from_features(t, x[:, 1:], like.joint_names, like.keypoint_names)
    return to_global(seq, frame)
