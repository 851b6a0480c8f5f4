"""Schema of a task's scripted source demonstration (``demo:`` in ``tasks/<name>.yaml``).

Steps run in order through the controller facade. Poses are given in a reference object's
frame (its position and yaw at the start of the step), so the same script adapts to the
sampled layout:

- ``walk_to``: pelvis goal ``pos`` [x, y] and heading ``yaw_deg`` in ``object``'s frame;
  optional ``max_speed`` [vx, vy, yaw rate] (m/s, rad/s) caps the facade's
  ``walk_to.max_speed`` for this walk (a push or a carry that needs slower steps). The upper
  body holds its joint targets and the grasp signals stay as they are, so a walk after a
  grasp carries or pushes what the palms hold.
- ``reach``: ``palms`` {site: [x, y, z]} in ``object``'s frame; optional ``orient`` {site:
  [rx, ry, rz] deg} palm orientations in that frame, and ``tolerance`` (m).
- ``move``: ``palms`` {site: [dx, dy, dz]} world offsets from the palms' last targets (lift,
  push; a squeeze stays a squeeze), or from where they are if they had none. A walk does not
  move those targets: after a ``walk_to``, give a ``reach`` first.
- ``grasp``: adhesion signals {left, right} in [0, 1].
- ``hold``: stand for ``seconds``.

``label`` names the phase (approach, pre_contact, contact, lift, release ...) for tests only:
annotation never reads it.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class WalkToStep:
    object: str
    pos: list[float]
    yaw_deg: float = 0.0
    # Optional speed caps for this walk, [vx, vy, yaw rate] (m/s, rad/s); None: the facade's.
    max_speed: list[float] | None = None


@dataclass
class ReachStep:
    object: str
    palms: dict[str, list[float]]
    # Optional palm orientations: xyz Euler angles (deg) in the object's planar frame.
    orient: dict[str, list[float]] | None = None
    # Accepted palm error (m); None: the facade's. A contact target inside an object is
    # blocked by it on purpose (a press, a squeeze): give the depth here.
    tolerance: float | None = None


@dataclass
class MoveStep:
    palms: dict[str, list[float]]
    tolerance: float | None = None


@dataclass
class GraspStep:
    left: float = 0.0
    right: float = 0.0


@dataclass
class DemoStep:
    label: str = ""
    walk_to: WalkToStep | None = None
    reach: ReachStep | None = None
    move: MoveStep | None = None
    grasp: GraspStep | None = None
    hold: float | None = None


@dataclass
class DemoSpec:
    steps: list[DemoStep] = field(default_factory=list)
    timeout_s: float = 60.0
