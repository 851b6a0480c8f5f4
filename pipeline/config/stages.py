"""Config schemas of the stages (one dataclass per stage group in ``conf/``)."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING

from pipeline.checks import positive
from pipeline.hoi.config import (
    BpsConfig,
    EpisodeSource,
    HoiDataConfig,
    HoiEvalConfig,
    PostprocessConfig,
    TextConfig,
    TrainConfig,
)
from pipeline.hoi.dit.configuration_dit import DiffusionConfig, DitConfig, SamplingConfig
from pipeline.hoi.keyactions import KeyActionConfig
from pipeline.hoi.windows import WindowConfig


@dataclass
class SceneCheckConfig:
    """``scene_check``: build the task scene and hold the home pose under joint PD."""

    episodes: int = positive()
    duration_s: float = positive()
    # The robot counts as standing while the pelvis stays above this height and the
    # torso tilt below max_tilt_deg.
    min_pelvis_height: float = MISSING
    max_tilt_deg: float = MISSING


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


@dataclass
class AnnotateSkillsConfig:
    """``annotate_skills``: automatic skill segmentation of the source demo."""

    contact_dist: float = MISSING  # m, hand-object distance that counts as contact (simulated)
    contact_dist_kinematic: float = MISSING  # m, the same for kinematic imports (no sim contacts)
    rest_speed: float = MISSING  # m/s, end-effector speed below which it is at rest
    min_rest: int = MISSING  # frames of arm motion that count as setting off
    walk_speed: float = MISSING  # m/s pelvis speed above which arm motion is not an approach
    min_gap: int = MISSING  # frames, shorter contact gaps do not end a contact
    object_speed: float = MISSING  # m/s, object motion onset/offset threshold
    overrides: dict = MISSING  # {skill: {approach_start|contact_onset|release: {frame|shift: N}}}
