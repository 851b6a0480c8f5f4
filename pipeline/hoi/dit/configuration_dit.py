"""Configuration of the key-action DiT denoiser and its diffusion process."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class DitConfig:
    """Denoiser size (``conf/train_dit`` ``model``; the profiles scale it)."""

    hidden: int = MISSING  # token width
    layers: int = MISSING  # transformer blocks
    heads: int = MISSING
    mlp_ratio: float = MISSING
    dropout: float = MISSING
    bps_hidden: int = MISSING  # hidden width of the BPS MLP


@dataclass
class DiffusionConfig:
    steps: int = MISSING  # DDPM steps N
    schedule: str = MISSING  # cosine | linear


@dataclass
class SamplingConfig:
    sampler: str = MISSING  # ddpm | ddim
    ddim_steps: int = MISSING
    output_hz: float = MISSING  # rate of the dense output motion (the control rate)
    # noise | retrieval: start every window from noise, or from the training motion nearest
    # to the query by its conditioning (pipeline.hoi.retrieval) diffused to init_strength of
    # the trajectory (SDEdit); retrieval needs the training key sequences at sampling time.
    init: str = MISSING
    init_strength: float = MISSING  # (0, 1]: fraction of the diffusion trajectory re-run
    # With init retrieval: model (the denoiser predicts the key times, tau), retrieval (the
    # retrieved motion's key times are kept: held in every x0 estimate like the condition) or
    # matched (kept when the retrieved sequence has the query's key count, else the model's).
    init_timing: str = MISSING
    # Retrieval distance: conditioning distance + this x the relative key-count difference.
    retrieval_key_count_weight: float = MISSING


@dataclass
class DitShape:
    """What the data fixes: token channels, tokens per window, condition sizes."""

    channels: int
    tokens: int
    text_dim: int
    bps_points: int
