"""Config schemas of the HOI library parts (fields ``MISSING``: values live in
``conf/train_dit``). The model's own schemas are in :mod:`pipeline.hoi.dit.configuration_dit`;
key actions in :mod:`pipeline.hoi.keyactions`, windows in :mod:`pipeline.hoi.windows`,
training in :mod:`pipeline.hoi.training`; ``TrainDitConfig`` gathers them."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from omegaconf import MISSING

from pipeline.checks import at_least, constrained, in_range, positive
from pipeline.hoi.dit.configuration_dit import DiffusionConfig, DitConfig, SamplingConfig
from pipeline.hoi.keyactions import KeyActionConfig
from pipeline.hoi.windows import WindowConfig


class Normalization(StrEnum):
    per_task = "per_task"  # feature statistics per task (pipeline.hoi.dataset.Normalizer)
    shared = "shared"  # one set for every task


class LrSchedule(StrEnum):
    constant = "constant"
    cosine = "cosine"  # linear warm-up, then a cosine decay


@dataclass
class EpisodeSource:
    """MCAP episodes one stage wrote for one task (``artifacts/<task>/<stage>/episodes``)."""

    task: str = MISSING
    stage: str = MISSING  # a stage that writes episodes: generate_demos, scene_check


@dataclass
class HoiDataConfig:
    hand_contact_m: float = MISSING  # palm-to-object-surface distance of a hand contact
    foot_contact_m: float = MISSING  # lowest-sole-point height of a foot contact
    holdout_every: int = positive()  # every n-th episode of a task is held out for evaluation
    normalize: Normalization = MISSING


def _registered_encoder(name: str) -> str | None:
    from pipeline.hoi.text import encoder_names

    names = encoder_names()
    return None if name in names else f"unknown text encoder '{name}' (registered: {', '.join(names)})"


@dataclass
class TextConfig:
    encoder: str = constrained(_registered_encoder)  # minilm | hashing | registered (pipeline.hoi.text)
    dim: int = positive()


@dataclass
class BpsConfig:
    points: int = positive()
    radius: float = positive()  # m, ball of the basis points around the object origin
    seed: int = MISSING


@dataclass
class HoiEvalConfig:
    ankle_height_m: float = MISSING  # foot-sliding contact height H of the ankle points
    toe_height_m: float = MISSING  # ... of the toe points
    penetration_m: float = MISSING  # depth that counts a frame as penetrating
    sample_seed: int = MISSING
    write_samples: int = at_least(0)  # generated episodes written per task (kinematic MCAP)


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
    steps: int = positive()
    batch_size: int = positive()
    lr: float = positive()
    weight_decay: float = MISSING
    grad_clip: float = MISSING
    # Exponential moving average of the weights (what samples and the checkpoint's generator
    # use; 0: the trained weights themselves), with the usual warm-up min(d, (1+s)/(10+s)).
    ema_decay: float = in_range(0.0, 1.0)
    # Learning rate over the run: constant, or a linear warm-up of ``warmup_steps`` then a
    # cosine decay to ``lr * min_lr_ratio`` at ``steps`` (resuming with more steps continues on
    # the longer schedule: a warm restart).
    lr_schedule: LrSchedule = MISSING
    warmup_steps: int = at_least(0)
    min_lr_ratio: float = in_range(0.0, 1.0)
    # (0, 1]: training draws its diffusion steps from the first this fraction of them only --
    # the noise levels retrieval-initialised sampling visits (init_strength at most this; 1:
    # every level, what sampling from noise needs).
    noise_max_fraction: float = in_range(0.0, 1.0, low_open=True)
    log_every: int = positive()
    checkpoint_every: int = positive()
    resume: bool = MISSING


@dataclass
class TrainDitConfig:
    """``train_dit``: the SimGenHOI key-action DiT, trained across the configured tasks."""

    group: str = MISSING  # artifacts/<group>/train_dit holds the model (default: the task's name)
    # The selected task's episodes, artifacts/<task>/<source_stage>/episodes: the DVC dependency.
    source_stage: str = MISSING
    # More {task, stage} episode sources (other tasks: one model across tasks). Read and
    # fingerprinted by the stage, but not DVC dependencies (DVC cannot template a list of deps).
    extra_sources: list[EpisodeSource] = MISSING
    data: HoiDataConfig = MISSING
    keyactions: KeyActionConfig = MISSING
    window: WindowConfig = MISSING
    text: TextConfig = MISSING
    bps: BpsConfig = MISSING
    model: DitConfig = MISSING
    diffusion: DiffusionConfig = MISSING
    sampling: SamplingConfig = MISSING
    postprocess: PostprocessConfig = MISSING  # generated keys: object at rest, feet locked
    train: TrainConfig = MISSING
    eval: HoiEvalConfig = MISSING
