"""Schema of ``conf/control/locomotion``: the lower-body controller (values in the YAML)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from omegaconf import MISSING

from pipeline.checks import ordered_range


@dataclass
class GaitConfig:
    """placo WalkPatternGenerator parameters and the replanning schedule."""

    single_support_s: float = MISSING
    double_support_ratio: float = MISSING  # double support duration over single support duration
    startend_double_support_ratio: float = MISSING  # first/last double support, same ratio
    single_support_timesteps: int = MISSING  # LIPM resolution; the replanning QP grows with it
    com_height: float = MISSING  # m, LIPM pendulum height
    foot_height: float = MISSING  # m, swing apex
    foot_rise_ratio: float = MISSING
    feet_spacing: float = MISSING  # m, lateral distance between the feet
    zmp_margin: float = MISSING  # m inside the support polygon
    planned_steps: int = MISSING  # footsteps planned ahead at each replan
    stop_steps: int = MISSING  # footsteps planned when the command goes to zero
    replan_period_s: float = MISSING  # replans happen only in single support, at most this often
    max_step_forward: float = MISSING  # m per step
    max_step_backward: float = MISSING
    max_step_lateral: float = MISSING
    max_step_yaw: float = MISSING  # rad per step
    command_deadband: list[float] = MISSING  # [vx, vy, yaw_rate] below which the robot stands
    max_accel: list[float] = MISSING  # [m/s^2, m/s^2, rad/s^2] slew limit of the velocity command
    step_tolerance: float = MISSING  # m (rad): smaller step changes do not trigger a replan
    com_supports: int = MISSING  # supports the CoM is replanned over from a measured state (com_plan.py)
    com_end_weight: float = MISSING  # soft weight joining that CoM plan to placo's (ZMP tracking: 1)
    com_join_tolerance: float = MISSING  # m of DCM difference below which that plan has joined placo's
    com_feedforward_max_speed: float = MISSING  # m/s, forward speed above which no CoM acceleration is fed forward
    stance_feet_measured: bool = MISSING  # feet on the floor are held where they are, not where planned
    # [m, deg]: ... when they landed further than this (position or yaw) from their footstep
    stance_feet_measured_from: list[float] = MISSING


@dataclass
class TaskGains:
    kp: float = MISSING
    weight: float = MISSING


class ContactModel(StrEnum):
    hybrid = "hybrid"
    corners = "corners"
    planar = "planar"


@dataclass
class ContactConfig:
    """The QP's model of a sole on the floor (wbc.py)."""

    # hybrid: planar in double support, corners on the stance sole in single support; corners:
    # four unilateral point contacts at the rectangle's corners (yaw moment bounded) always;
    # planar: placo's Contact6D always (CoP and friction bounded, the yaw moment not)
    model: ContactModel = MISSING
    length: float = MISSING  # m, contact rectangle along the foot
    width: float = MISSING
    mu: float = MISSING
    weight_moments: float = MISSING  # planar: regularisation of the contact moments in the QP
    weight_forces: float = MISSING  # corners: regularisation of the corner forces in the QP


@dataclass
class SolverConfig:
    """Tasks of placo's DynamicsSolver (inverse-dynamics QP on the measured state)."""

    feet: TaskGains = field(default_factory=TaskGains)
    contact: ContactConfig = field(default_factory=ContactConfig)
    com: TaskGains = field(default_factory=TaskGains)  # horizontal CoM, fed the planned pos+vel
    pelvis_orientation: TaskGains = field(default_factory=TaskGains)
    pelvis_height: TaskGains = field(default_factory=TaskGains)
    upper_body: TaskGains = field(default_factory=TaskGains)  # joint targets given by the caller
    posture: TaskGains = field(default_factory=TaskGains)  # weak regulariser toward home (legs)
    com_feedforward: float = MISSING  # share of the planned CoM acceleration fed forward to the CoM task
    torque_limits: bool = MISSING
    joint_limits: bool = MISSING  # on, the first solve is infeasible (DESIGN.md)


@dataclass
class HipHingeConfig:
    """Forward pelvis pitch of the standing posture, a function of the pelvis height.

    Below ``height`` the pelvis pitches forward by ``pitch_per_m`` rad per metre, up to
    ``max_pitch``: in a deep squat the ankles reach their dorsiflexion limit, and a level
    pelvis then leaves the CoM behind the feet. The whole-body IK reads the same value.
    """

    height: float = MISSING  # m, at and above it the pelvis is level
    pitch_per_m: float = MISSING  # rad of forward pitch per m of pelvis height below ``height``
    max_pitch: float = MISSING  # rad

    def pitch(self, pelvis_height: float) -> float:
        return float(min(self.max_pitch, max(0.0, self.pitch_per_m * (self.height - pelvis_height))))


@dataclass
class StandConfig:
    pelvis_height_range: list[float] = ordered_range()  # m, commanded pelvis heights are clipped to it
    pelvis_height_rate: float = MISSING  # m/s, slew rate of the pelvis height target
    walk_pelvis_height_min: float = MISSING  # m, below it walking commands are ignored
    pelvis_height_ki: float = MISSING  # 1/s, integral gain on the measured height error (standing)
    pelvis_height_bias_max: float = MISSING  # m, bound on that integral correction
    hip_hinge: HipHingeConfig = field(default_factory=HipHingeConfig)
    upper_body_rate: float = MISSING  # rad/s, slew limit of the caller's upper-body joint targets


@dataclass
class PushRecoveryConfig:
    """Footstep adaptation from the measured-vs-planned DCM error (capture-point feedback)."""

    enabled: bool = MISSING
    gain: float = MISSING  # next footstep offset per metre of DCM error predicted at touchdown
    deadband: float = MISSING  # m, DCM errors below this do not move the footstep
    step_deadband: float = MISSING  # m, smaller footstep corrections are not replanned
    max_offset: list[float] = MISSING  # m, [forward, lateral] bound on the offset
    min_feet_width: float = MISSING  # m, the landing foot never comes laterally closer
    max_feet_width: float = MISSING  # m, nor farther (leg reach)
    min_time_left: float = MISSING  # s, no footstep change this close to touchdown
    return_gain: float = MISSING  # share of the walk's push shift walked back per step
    return_step: list[float] = MISSING  # m, [forward, lateral] bound on that per step


@dataclass
class FallConfig:
    min_pelvis_height: float = MISSING  # m
    foot_bodies: list[str] = MISSING  # robot bodies allowed to touch the floor
    check_every: int = MISSING  # control ticks between floor-contact checks


@dataclass
class LocomotionConfig:
    """Lower-body controller settings."""

    solve_hz: float = MISSING  # QP + gait rate; between solves the last torques are held
    gait: GaitConfig = field(default_factory=GaitConfig)
    solver: SolverConfig = field(default_factory=SolverConfig)
    stand: StandConfig = field(default_factory=StandConfig)
    push_recovery: PushRecoveryConfig = field(default_factory=PushRecoveryConfig)
    fall: FallConfig = field(default_factory=FallConfig)
