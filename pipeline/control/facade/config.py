"""Schema of ``conf/control/facade``, and ``ControllerConfig``: everything the facade reads."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING

from pipeline.control.ik.config import IKConfig
from pipeline.control.locomotion.config import LocomotionConfig
from pipeline.robot.config import RobotConfig


@dataclass
class WalkToConfig:
    gain_xy: float = MISSING  # 1/s: commanded speed per metre of error
    gain_yaw: float = MISSING  # 1/s
    max_speed: list[float] = MISSING  # vx, vy (m/s), yaw rate (rad/s) magnitudes
    min_speed: float = MISSING  # m/s: below this the command is raised (the gait's deadband)
    position_tolerance: float = MISSING  # m
    yaw_tolerance_deg: float = MISSING
    settle_s: float = MISSING  # standing time after arrival before "done"
    pelvis_height: float = MISSING  # m, commanded while walking


@dataclass
class ReachConfig:
    joint_speed: float = MISSING  # rad/s of the fastest joint while interpolating to the IK solution
    height_speed: float = MISSING  # m/s of the pelvis while squatting or rising
    min_duration_s: float = MISSING
    settle_s: float = MISSING  # hold at the target before measuring the error
    tolerance: float = MISSING  # m palm error in physics that counts as reached
    refine_rounds: int = MISSING  # re-solves on the measured palm error
    refine_settle_s: float = MISSING


@dataclass
class FollowConfig:
    iterations: int = MISSING  # IK iterations per step after the first
    max_ik_error: float = MISSING  # m: a step whose IK misses by more ends the motion
    # m: with a collision checker, a solution whose links the sphere model puts deeper than
    # this into the world counts as colliding (the model is inflated by collision.margin)
    collision_depth: float = MISSING
    # m (and rotation-matrix entries): a step whose palm targets are all within this of those
    # the current solution was solved for keeps that solution (0: solve every step)
    resolve_tolerance: float = MISSING


@dataclass
class FacadeConfig:
    walk_to: WalkToConfig = MISSING
    reach: ReachConfig = MISSING
    follow: FollowConfig = MISSING
    # Robot bodies allowed to touch task entities (the hands); any other robot-entity contact
    # ends a motion as "collided".
    contact_bodies: list[str] = MISSING
    # While a hand grasps, these may touch task objects too (a carried box rests on them).
    carry_contact_bodies: list[str] = MISSING


@dataclass(frozen=True)
class ControllerConfig:
    """What ``WholeBodyController`` reads: its own settings, those of the controllers under it,
    the robot and the physics and control rates (``of`` takes them from the root config)."""

    facade: FacadeConfig
    locomotion: LocomotionConfig
    ik: IKConfig
    robot: RobotConfig
    physics_hz: int
    control_hz: int

    @classmethod
    def of(cls, root) -> ControllerConfig:
        """From the root config (``control``, ``robot``, ``sim``)."""
        c = root.control
        return cls(c.facade, c.locomotion, c.ik, root.robot, root.sim.physics_hz, root.sim.control_hz)
