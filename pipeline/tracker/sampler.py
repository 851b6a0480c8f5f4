"""Adaptive start-time sampling: clip time is split into bins; episodes start in a bin drawn
by a mix of uniform and failure-weighted probabilities (BeyondMimic / mjlab), the failure
rates an exponential average of how episodes ending in each bin ended. Its state (rates and
RNG) is part of the checkpoint."""

from __future__ import annotations

import math

import numpy as np

from pipeline.tracker.config import SamplerConfig


class StartSampler:
    def __init__(self, lengths: list[int], dt: float, cfg: SamplerConfig, seed: int):
        self.cfg = cfg
        per = max(1, round(cfg.bin_s / dt))
        self.per_bin = per
        self.lengths = np.asarray(lengths)
        # bins cover starts 0 .. len-2 (a start needs a next frame)
        self.bins = [max(1, math.ceil((n - 1) / per)) for n in lengths]
        self.offset = np.concatenate([[0], np.cumsum(self.bins)])
        self.fail = np.zeros(int(self.offset[-1]))
        self.rng = np.random.default_rng(seed)

    def probabilities(self) -> np.ndarray:
        n = len(self.fail)
        uniform = np.full(n, 1.0 / n)
        if self.fail.sum() <= 0:
            return uniform
        return self.cfg.uniform * uniform + (1 - self.cfg.uniform) * self.fail / self.fail.sum()

    def sample(self) -> tuple[int, int]:
        """(clip index, start frame)."""
        b = int(self.rng.choice(len(self.fail), p=self.probabilities()))
        clip = int(np.searchsorted(self.offset, b, side="right") - 1)
        local = b - int(self.offset[clip])
        lo = local * self.per_bin
        hi = min(lo + self.per_bin, int(self.lengths[clip]) - 1)
        return clip, int(self.rng.integers(lo, max(hi, lo + 1)))

    def update(self, clip: int, frame: int, failed: bool) -> None:
        """The outcome of an episode that ended at ``frame`` of ``clip``."""
        local = min(frame // self.per_bin, self.bins[clip] - 1)
        b = int(self.offset[clip]) + local
        self.fail[b] = self.cfg.decay * self.fail[b] + (1 - self.cfg.decay) * float(failed)

    def state_dict(self) -> dict:
        return {"fail": self.fail.copy(), "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.fail[:] = state["fail"]
        self.rng.bit_generator.state = state["rng"]
