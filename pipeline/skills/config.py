"""Schema of ``conf/annotate_skills``."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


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
