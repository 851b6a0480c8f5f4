"""Schema of a task definition (``tasks/<name>.yaml``).

A task is data: fixtures and objects built from primitive (or mesh) geoms, their placement
and randomization, the robot's start pose, prompts, skills and a declarative success
predicate. Optional fields default to MuJoCo's own defaults or to "no randomization".
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from omegaconf import MISSING

from pipeline.checks import at_least, ordered_range, positive
from pipeline.task.demo import DemoSpec


def _zeros(n: int):
    return field(default_factory=lambda: [0.0] * n)


def _no_offset():
    return ordered_range(default_factory=lambda: [0.0, 0.0])


class GeomType(StrEnum):
    box = "box"
    sphere = "sphere"
    capsule = "capsule"
    cylinder = "cylinder"
    ellipsoid = "ellipsoid"
    mesh = "mesh"


# MuJoCo's size values per geom type (half-sizes, radius, half-length); a mesh takes its own.
GEOM_SIZES = {GeomType.box: 3, GeomType.sphere: 1, GeomType.capsule: 2, GeomType.cylinder: 2,
              GeomType.ellipsoid: 3, GeomType.mesh: 0}  # fmt: skip


class JointType(StrEnum):
    slide = "slide"
    hinge = "hinge"


@dataclass
class Randomization:
    """Uniform offsets added to the nominal pose at reset: [low, high] per axis."""

    x: list[float] = _no_offset()
    y: list[float] = _no_offset()
    z: list[float] = _no_offset()
    yaw_deg: list[float] = _no_offset()


@dataclass
class GeomSpec:
    name: str = MISSING
    type: GeomType = MISSING
    size: list[float] = field(default_factory=list)  # MuJoCo half-sizes; unused for mesh
    pos: list[float] = _zeros(3)
    euler_deg: list[float] = _zeros(3)
    rgba: list[float] = field(default_factory=lambda: [0.6, 0.6, 0.6, 1.0])
    mesh: str | None = None  # mesh file relative to tasks/ (STL or OBJ)
    collide: bool = True
    friction: list[float] | None = None  # overrides the entity's friction
    # Contact priority: in a contact the higher-priority geom's friction is used (MuJoCo mixes
    # equal priorities by taking the maximum), e.g. low-friction wheels on a high-friction floor.
    priority: int = 0

    def check(self) -> dict[str, str]:
        want = GEOM_SIZES[self.type]
        if want and len(self.size) != want:
            return {"size": f"a {self.type} takes {want} size value(s), got {len(self.size)}"}
        if any(v <= 0 for v in self.size):
            return {"size": f"sizes must be > 0 (got {list(self.size)})"}
        return {}


@dataclass
class SiteSpec:
    name: str = MISSING
    pos: list[float] = _zeros(3)


@dataclass
class JointSpec:
    name: str = MISSING
    type: JointType = MISSING
    axis: list[float] = MISSING
    range: list[float] = ordered_range()
    stiffness: float = 0.0  # spring, N/m or Nm/rad, toward springref
    springref: float = 0.0
    damping: float = 0.0


@dataclass
class BodySpec:
    """A movable part of a fixture (a button, a door), attached to it by one joint."""

    name: str = MISSING
    pos: list[float] = _zeros(3)
    euler_deg: list[float] = _zeros(3)
    joint: JointSpec | None = None
    mass: float | None = positive(None)
    geoms: list[GeomSpec] = field(default_factory=list)
    sites: list[SiteSpec] = field(default_factory=list)


@dataclass
class Placement:
    """Nominal pose. With ``relative_to``, ``pos`` is an offset in world axes from that site of an
    already placed entity (``entity/site``), as HumanoidMimicGen's scene sampler does."""

    pos: list[float] = _zeros(3)
    yaw_deg: float = 0.0
    relative_to: str | None = None


@dataclass
class EntitySpec:
    """A fixture (static, welded to the world) or an object (free joint)."""

    name: str = MISSING
    placement: Placement = field(default_factory=Placement)
    randomize: Randomization = field(default_factory=Randomization)
    mass: float | None = positive(None)  # total mass of the geoms, spread by volume; None: density
    density: float = positive(1000.0)
    friction: list[float] = field(default_factory=lambda: [1.0, 0.005, 0.0001])
    # Contact dimensionality of its geoms: 3 (sliding friction, MuJoCo's default), 4 (plus
    # torsional: a box held between two palms does not pivot) or 6 (plus rolling).
    condim: int = 3
    # Contact impedance of its geoms (MuJoCo solimp, 5 values); None: MuJoCo's default. Used in
    # a contact when its geoms have the higher priority (``priority: 1``). MuJoCo's friction is
    # soft: under a steady load a held object creeps over the palm at a speed proportional to
    # the constraint's regularization, which [0.99, 0.999, 0.001, 0.5, 2] cuts about tenfold.
    solimp: list[float] | None = None
    geoms: list[GeomSpec] = field(default_factory=list)
    sites: list[SiteSpec] = field(default_factory=list)
    bodies: list[BodySpec] = field(default_factory=list)

    def check(self) -> dict[str, str]:
        if self.solimp is not None and len(self.solimp) != 5:
            return {"solimp": f"needs 5 values (MuJoCo's solimp), got {len(self.solimp)}"}
        return {}


@dataclass
class RobotStart:
    pos: list[float] = _zeros(2)  # base x, y in the world
    yaw_deg: float = 0.0
    randomize: Randomization = field(default_factory=Randomization)
    joint_noise: float = at_least(0.0, 0.0)  # rad, uniform +- on every hinge at reset
    joints: dict[str, float] = field(default_factory=dict)  # start angles replacing robot.home


@dataclass
class SkillSpec:
    name: str = MISSING
    end_effectors: list[str] = MISSING  # palm site names, e.g. [left_palm, right_palm]
    object: str = MISSING  # reference entity whose frame the skill is expressed in
    after: list[str] = field(default_factory=list)  # skills that must finish first
    concurrent_with: list[str] = field(default_factory=list)


@dataclass
class SuccessSpec:
    predicate: Any = MISSING  # a predicate tree, see pipeline.task.predicates
    hold_s: float = at_least(0.0, 0.0)  # the predicate must hold this long to count


@dataclass
class ExamplePose:
    """An object's pose and velocity in a constructed example state."""

    pos: list[float] = MISSING  # world xyz; with relative_to an offset in world axes
    yaw_deg: float = 0.0
    euler_deg: list[float] | None = None  # intrinsic xyz (roll, pitch, yaw); replaces yaw_deg
    relative_to: str | None = None  # a model site (``right_palm``, ``cart/top``), see examples
    lin_vel: list[float] = _zeros(3)  # world frame, m/s
    ang_vel: list[float] = _zeros(3)  # body frame, rad/s


@dataclass
class ExampleRobot:
    pos: list[float] | None = None  # base x, y; None: the task's nominal start
    yaw_deg: float | None = None
    joints: dict[str, float] = field(default_factory=dict)  # robot hinge angles (rad)


@dataclass
class TaskExample:
    """A constructed state on which the success predicate must evaluate to ``success``.

    Starts from the nominal reset (``reset(None)``); only what is listed changes.
    """

    name: str = MISSING
    success: bool = MISSING
    objects: dict[str, ExamplePose] = field(default_factory=dict)
    joints: dict[str, float] = field(default_factory=dict)  # task joints (button, door)
    robot: ExampleRobot = field(default_factory=ExampleRobot)


@dataclass
class TaskConfig:
    name: str = MISSING
    description: str = MISSING
    prompts: list[str] = MISSING
    horizon_s: float = positive()
    robot: RobotStart = field(default_factory=RobotStart)
    fixtures: list[EntitySpec] = field(default_factory=list)
    objects: list[EntitySpec] = field(default_factory=list)
    skills: list[SkillSpec] = field(default_factory=list)
    success: SuccessSpec = field(default_factory=SuccessSpec)
    demo: DemoSpec = field(default_factory=DemoSpec)  # scripted source demonstration
    examples: list[TaskExample] = field(default_factory=list)
