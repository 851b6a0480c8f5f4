"""Config schemas of the HOI library parts (fields ``MISSING``: values live in
``conf/train_dit``). The model's own schemas are in :mod:`pipeline.hoi.dit.configuration_dit`;
key actions in :mod:`pipeline.hoi.keyactions`, windows in :mod:`pipeline.hoi.windows`,
training in :mod:`pipeline.hoi.training`."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class EpisodeSource:
    """MCAP episodes one stage wrote for one task (``artifacts/<task>/<stage>/episodes``)."""

    task: str = MISSING
    stage: str = MISSING  # a stage that writes episodes: generate_demos, scene_check


@dataclass
class HoiDataConfig:
    hand_contact_m: float = MISSING  # palm-to-object-surface distance of a hand contact
    foot_contact_m: float = MISSING  # lowest-sole-point height of a foot contact
    holdout_every: int = MISSING  # every n-th episode of a task is held out for evaluation
    normalize: str = MISSING  # per_task | shared: feature statistics (pipeline.hoi.dataset.Normalizer)


@dataclass
class TextConfig:
    encoder: str = MISSING  # minilm | hashing | a registered encoder
    dim: int = MISSING


@dataclass
class BpsConfig:
    points: int = MISSING
    radius: float = MISSING  # m, ball of the basis points around the object origin
    seed: int = MISSING


@dataclass
class HoiEvalConfig:
    ankle_height_m: float = MISSING  # foot-sliding contact height H of the ankle points
    toe_height_m: float = MISSING  # ... of the toe points
    penetration_m: float = MISSING  # depth that counts a frame as penetrating
    sample_seed: int = MISSING
    write_samples: int = MISSING  # generated episodes written per task (kinematic MCAP)


@dataclass
class PostprocessConfig:
    """What generated keys go through before interpolation (:mod:`pipeline.hoi.postprocess`)."""

    object_rest: bool = MISSING  # the object keeps its initial pose until a hand first touches it
    foot_lock: bool = MISSING  # stance feet held in place by leg IK (key points from FK either way)
    contact_threshold: float = MISSING  # predicted contact above which a hand touches / a foot stands
    ik_iterations: int = MISSING  # Gauss-Newton steps of the leg IK per key and leg
    ik_damping: float = MISSING  # Levenberg-Marquardt damping of the leg IK


@dataclass
class TrainConfig:
    steps: int = MISSING
    batch_size: int = MISSING
    lr: float = MISSING
    weight_decay: float = MISSING
    grad_clip: float = MISSING
    # Exponential moving average of the weights (what samples and the checkpoint's generator
    # use; 0: the trained weights themselves), with the usual warm-up min(d, (1+s)/(10+s)).
    ema_decay: float = MISSING
    # Learning rate over the run: constant, or a linear warm-up of ``warmup_steps`` then a
    # cosine decay to ``lr * min_lr_ratio`` at ``steps`` (resuming with more steps continues on
    # the longer schedule: a warm restart).
    lr_schedule: str = MISSING
    warmup_steps: int = MISSING
    min_lr_ratio: float = MISSING
    log_every: int = MISSING
    checkpoint_every: int = MISSING
    resume: bool = MISSING
