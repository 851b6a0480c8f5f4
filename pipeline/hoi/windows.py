"""Key-action tokens and the overlapping windows the denoiser sees.

A token is one key action: ``[tau, features...]`` where ``tau`` is the time since the
window's first key (0 for that token) and the features are those of
:class:`~pipeline.hoi.representation.HoiSequence` in the window's canonical frame (the pelvis
of its first key). Times relative to the window start, not to the previous key, keep timing
errors from accumulating along a window (per-key ``dt`` under the L1 loss sums skewed
medians: generated motions came out ~10 % short). A sequence of ``n`` keys is cut into
windows of ``K`` tokens that start every ``K - overlap`` keys; the last window is shifted back
to end on the last key, so windows never need padding when ``n >= K`` (and :func:`pad_keys`
repeats the last key, a zero-length segment, otherwise). Window ``w`` shares its first
``prefix`` tokens with the windows before it: that prefix is what the masked motion passes on
in autoregressive generation.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from pipeline.checks import at_least, positive
from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global


@dataclass
class WindowConfig:
    keys: int = positive()  # tokens per window
    overlap: int = positive()  # tokens shared with the previous window (>= 1)
    waypoint_every: int = positive()  # object xy waypoint on every n-th key (global key index)
    # Training only: besides the generation plan's windows, windows starting every
    # ``train_stride`` keys (prefix ``overlap``; 0: the plan's windows only).
    train_stride: int = at_least(0, 0)

    def check(self) -> dict[str, str]:
        if self.overlap >= self.keys:
            return {"overlap": f"must be < keys ({self.keys}), got {self.overlap}"}
        return {}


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


def training_windows(n_keys: int, cfg: WindowConfig) -> list[Window]:
    """The windows training cuts from a sequence of ``n_keys`` keys: those of
    :func:`window_plan` (what generation meets), plus, with ``cfg.train_stride``, a window at
    every ``train_stride``-th start with an ``overlap``-token prefix (the first: the initial
    state; the one ending on the last key carries the target)."""
    plan = window_plan(n_keys, cfg)
    if cfg.train_stride < 1 or n_keys <= cfg.keys:
        return plan
    seen = {(w.start, w.prefix, w.is_last) for w in plan}
    last = n_keys - cfg.keys
    out = list(plan)
    for s in [*range(0, last + 1, cfg.train_stride), last]:
        w = Window(s, 1 if s == 0 else cfg.overlap, s == last)
        if (w.start, w.prefix, w.is_last) not in seen:
            seen.add((w.start, w.prefix, w.is_last))
            out.append(w)
    return out


def pad_keys(keys: HoiSequence, k: int) -> HoiSequence:
    """Repeat the last key (zero-length segments) until there are at least ``k`` keys."""
    if len(keys) >= k:
        return keys
    idx = np.concatenate([np.arange(len(keys)), np.full(k - len(keys), len(keys) - 1)])
    return keys.take(idx)


def tokens(keys: HoiSequence) -> np.ndarray:
    """[n, 1 + D] tokens of a key sequence in its current frame (time since its first key)."""
    tau = keys.t - keys.t[0]
    return np.concatenate([tau[:, None], keys.features()], axis=1)


def window_tokens(keys: HoiSequence, w: Window, k: int) -> tuple[np.ndarray, PlanarFrame]:
    """Tokens of window ``w`` in its canonical frame, and that frame (global keys in)."""
    part = keys.take(slice(w.start, w.start + k))
    frame = PlanarFrame.of_root(part, 0)
    x = tokens(to_canonical(part, frame))
    x[0, 0] = 0.0
    return x, frame


def from_tokens(x: np.ndarray, frame: PlanarFrame, t0: float, like: HoiSequence) -> HoiSequence:
    """Global key sequence from window tokens starting at ``t0`` (times made non-decreasing)."""
    t = t0 + np.maximum.accumulate(np.maximum(x[:, 0], 0.0))
    t[0] = t0
    seq = HoiSequence.from_features(t, x[:, 1:], like.joint_names, like.keypoint_names)
    return to_global(seq, frame)
