"""Configuration of the key-action DiT denoiser and its diffusion process."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from omegaconf import MISSING

from pipeline.checks import in_range, positive


class Schedule(StrEnum):
    cosine = "cosine"
    linear = "linear"


class Sampler(StrEnum):
    ddpm = "ddpm"
    ddim = "ddim"


class SamplingInit(StrEnum):
    noise = "noise"
    retrieval = "retrieval"


class InitTiming(StrEnum):
    model = "model"
    retrieval = "retrieval"
    matched = "matched"


@dataclass
class DitConfig:
    """Denoiser size (``conf/train_dit`` ``model``; the profiles scale it)."""

    hidden: int = positive()  # token width
    layers: int = positive()  # transformer blocks
    heads: int = positive()
    mlp_ratio: float = MISSING
    dropout: float = in_range(0.0, 1.0)
    bps_hidden: int = positive()  # hidden width of the BPS MLP


@dataclass
class DiffusionConfig:
    steps: int = positive()  # DDPM steps N
    schedule: Schedule = MISSING


@dataclass
class SamplingConfig:
    sampler: Sampler = MISSING
    ddim_steps: int = positive()
    output_hz: float = positive()  # rate of the dense output motion (the control rate)
    # noise | retrieval: start every window from noise, or from the training motion nearest
    # to the query by its conditioning (pipeline.hoi.retrieval) diffused to init_strength of
    # the trajectory (SDEdit); retrieval needs the training key sequences at sampling time.
    init: SamplingInit = MISSING
    init_strength: float = in_range(0.0, 1.0, low_open=True)  # (0, 1]: fraction of the diffusion trajectory re-run
    # With init retrieval: model (the denoiser predicts the key times, tau), retrieval (the
    # retrieved motion's key times are kept: held in every x0 estimate like the condition) or
    # matched (kept when the retrieved sequence has the query's key count, else the model's).
    init_timing: InitTiming = MISSING
    # Retrieval distance: conditioning distance + this x the relative key-count difference.
    retrieval_key_count_weight: float = MISSING
    # The retrieved keys adapted to the query's object conditions before sampling
    # (pipeline.hoi.alignment: object onto the query's start, waypoints and target; body follows).
    retrieval_align: bool = MISSING
    # Feature groups (pipeline.hoi.representation.GROUPS) held at the retrieved motion's in
    # every x0 estimate, as tau is by init_timing (e.g. [root_pos]: the DiT fills in the rest).
    init_hold: list[str] = MISSING


@dataclass
class DitShape:
    """What the data fixes: token channels, tokens per window, condition sizes."""

    channels: int
    tokens: int
    text_dim: int
    bps_points: int
