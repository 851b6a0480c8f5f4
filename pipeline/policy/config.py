"""Config schema of the ``train_policy`` stage (``conf/train_policy/``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING


@dataclass
class PolicyTrainSettings:
    steps: int = MISSING  # optimizer steps (the budget every policy type gets)
    batch_size: int = MISSING
    log_every: int = MISSING
    checkpoint_every: int = MISSING  # training state (resume) and held-out loss every n steps
    val_batches: int = MISSING  # held-out batches per evaluation (0: none, no best_model/)
    resume: bool = MISSING


@dataclass
class TrainPolicyConfig:
    """``train_policy``: one visuomotor policy on the task's LeRobot dataset."""

    policy: str = MISSING  # flow | groot | act | diffusion
    source_stage: str = MISSING  # artifacts/<task>/<source_stage>/lerobot
    camera: str = MISSING  # observation.images.<camera>
    val_episodes: int = MISSING  # the dataset's last n episodes are held out (held-out loss)
    num_threads: int = MISSING  # torch threads (0: torch's default)
    # LeRobot NormalizationMode per feature type (VISUAL, STATE, ACTION), the same for every policy
    normalization: dict[str, str] = field(default_factory=dict)
    train: PolicyTrainSettings = field(default_factory=PolicyTrainSettings)
    # Per policy choice: fields of its LeRobot config class (FlowConfig, HoiGrootConfig,
    # ACTConfig, DiffusionConfig); anything not set keeps that class's default.
    policies: dict[str, Any] = field(default_factory=dict)
