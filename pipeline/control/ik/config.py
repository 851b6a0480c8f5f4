"""Schema of ``conf/control/ik``."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class JointSet:
    """One stage of HumanoidMimicGen's escalation: which joints the IK may move."""

    name: str = MISSING
    joints: list[str] = MISSING  # regular expressions over joint names
    floating_base: bool = MISSING  # may the pelvis move (legs then keep the feet in place)


@dataclass
class DisplacementWeight:
    joints: str = MISSING  # regular expression
    weight: float = MISSING


@dataclass
class IKConfig:
    """Whole-body IK (placo KinematicsSolver) settings."""

    iterations: int = MISSING
    position_tolerance: float = MISSING  # m: a palm target counts as reached below this
    orientation_tolerance_deg: float = MISSING
    orientation_weight: float = MISSING  # relative to position (1.0)
    trunk_weight: float = MISSING  # soft trunk-upright task
    com_margin: float = MISSING  # m inside the support polygon
    pelvis_level_weight: float = MISSING  # soft: keep the pelvis level (as the walker does)
    com_centre_weight: float = MISSING  # soft: CoM over the feet's midpoint
    regularization: float = MISSING
    joint_sets: list[JointSet] = MISSING
    # Weighted joint displacement from the starting configuration (posture tasks).
    displacement: list[DisplacementWeight] = field(default_factory=list)
