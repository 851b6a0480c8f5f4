"""Schema of ``conf/control/ik``."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from pipeline.control.locomotion.config import HipHingeConfig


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
class SelfCollisionConfig:
    """Self-collision handling: MuJoCo's contacts decide, placo's avoidance constraint fixes."""

    depth: float = MISSING  # m: a solution whose links interpenetrate deeper is not accepted
    arm_links: str = MISSING  # regular expression: links whose placo pairs are avoided ...
    body_links: str = MISSING  # ... against these links and the other arm's
    margin: float = MISSING  # m, placo's minimum distance between a pair
    trigger: float = MISSING  # m, distance below which a pair enters the QP


@dataclass
class IKConfig:
    """Whole-body IK (placo KinematicsSolver) settings."""

    iterations: int = MISSING
    # rad or m: a tracking solve (a few iterations from the previous step's solution) ends, after
    # its target ramp, at the first iteration whose step (placo's, in velocity coordinates) is
    # under this in every coordinate
    tracking_converged_step: float = MISSING
    position_tolerance: float = MISSING  # m: a palm target counts as reached below this
    orientation_tolerance_deg: float = MISSING
    orientation_weight: float = MISSING  # relative to position (1.0)
    trunk_weight: float = MISSING  # soft trunk-upright task
    com_margin: float = MISSING  # m inside the support polygon
    # m, [low, high]: the lower-body controller's stand.pelvis_height_range (interpolated in
    # the YAML, one value): whole-body solutions keep the pelvis height inside it.
    pelvis_height_range: list[float] = MISSING
    # The controller's stand.hip_hinge (interpolated, one value): the forward pelvis pitch it
    # commands at a given pelvis height, which whole-body solutions hold (hard).
    hip_hinge: HipHingeConfig = MISSING
    self_collision: SelfCollisionConfig = MISSING
    # regular expression: the joints the lower-body controller moves to keep the CoM over the
    # feet; sets without the floating base let them follow (pelvis height and orientation held)
    balance_joints: str = MISSING
    # side (left | right) -> regular expression over that arm's joints. An arm whose palm has
    # no target holds its pose in every joint set: free, the QP swings it to its joint limits
    # as a counterweight for the hard CoM task (and the swing's reaction spins the robot).
    arm_joints: dict[str, str] = MISSING
    regularization: float = MISSING
    joint_sets: list[JointSet] = MISSING
    # Weighted joint displacement from the starting configuration (posture tasks).
    displacement: list[DisplacementWeight] = field(default_factory=list)
