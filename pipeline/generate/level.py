"""Levelling a held object before its release: the grasping palms turn it about its support
contacts until it has the tilt the source's came to rest at after that release.

A replayed place is open loop: another grip on the object (another point of the drill's motor
under the fingertip), the arm's tracking error under the load and the stance's error all set
the object down tilted, standing on one edge while the adhesion holds it up, and released it
tips over that edge. The tilt is measured, so the palms correct it in closed loop (an integral
on the measured tilt, which absorbs the palms' own tracking error)."""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from pipeline.control.ik.solver import PalmTarget
from pipeline.sim.env import SimEnv
from pipeline.spatial import id_mask, site_side

UP = np.array([0.0, 0.0, 1.0])
# A levelling stops when a check finds the tilt above this share of the last check's: what
# stands flat cannot turn further (its rest here may be a degree off the source's), and turning
# on would only wind the palm out of reach (measured: 20 deg, an IK miss of 5 cm).
STALLED = 0.9
# The object is levelled only while it is this still (rad/s): a swinging object's tilt says
# nothing of how it will rest, and turning the palms after a swing only pumps it.
STILL = 0.3


def release_step(grasp: Callable[[int], np.ndarray], steps: int, before: np.ndarray) -> int | None:
    """The first step of ``steps`` at which a grasp signal that was on (``before``: the one
    commanded before step 0) turns off, or None."""
    prev = np.asarray(before, float)
    for k in range(steps):
        g = np.asarray(grasp(k), float)
        if np.any((prev > 0.0) & (g <= 0.0)):
            return k
        prev = g
    return None


def tilt(rot: np.ndarray, up_in_body: np.ndarray) -> np.ndarray:
    """Rotation vector (world, horizontal) that turns a body of orientation ``rot`` so that its
    axis ``up_in_body`` (body frame) points up: the tilt alone, no turn about the vertical."""
    v = rot @ (up_in_body / np.linalg.norm(up_in_body))
    axis = np.cross(v, UP)
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        return np.zeros(3) if v[2] > 0 else np.array([math.pi, 0.0, 0.0])
    return axis / s * math.atan2(s, float(v @ UP))


def rotation(rotvec: np.ndarray) -> np.ndarray:
    """The 3x3 rotation of a rotation vector."""
    angle = float(np.linalg.norm(rotvec))
    if angle < 1e-12:
        return np.eye(3)
    q, r = np.zeros(4), np.zeros(9)
    mujoco.mju_axisAngle2Quat(q, rotvec / angle, angle)
    mujoco.mju_quat2Mat(r, q)
    return r.reshape(3, 3)


def support_points(env: SimEnv, obj: str) -> list[np.ndarray]:
    """World positions of object ``obj``'s contacts with anything but the robot and itself
    (what it stands on)."""
    m, d = env.model, env.data
    mine = id_mask(m.nbody, env.scene.entities[obj].subtree_body_ids)
    robot = id_mask(m.nbody, env.scene.robot.body_ids)
    out = []
    for c in d.contact[: d.ncon]:
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if mine[b1] != mine[b2] and not (robot[b1] or robot[b2]):
            out.append(c.pos.copy())
    return out


class Leveller:
    """The palm targets of one levelling, one call per step: ``hold`` (the replay's targets
    before the release) turned step by step by ``gain`` x the measured tilt of object ``obj``
    (``up_in_body``: the world vertical in its frame in the source, at rest after the
    release) about the centroid of its support contacts, ``max_angle`` rad in all. Only the palms of ``sides``
    (those holding it) turn; ``apply`` moves later targets (the release, the retreat) alike."""

    def __init__(self, env: SimEnv, obj: str, up_in_body: np.ndarray, hold: list[PalmTarget],
                 sides: set[str], gain: float, max_angle: float):  # fmt: skip
        self.env, self.obj, self.body = env, obj, env.scene.entities[obj].body_id
        self.up = np.asarray(up_in_body, float)
        self.hold = list(hold)
        self.sides, self.gain, self.max_angle = sides, gain, max_angle
        self.turned = 0.0  # rad, the sum of the turns so far
        # The turns so far as one rigid motion of the world, x -> rot @ x + shift (each turn is
        # about the support of its step: the contacts move as the object comes down flat).
        self.rot, self.shift = np.eye(3), np.zeros(3)
        self._at = None  # sim time of the last turn: ``follow`` may ask twice a step (escalation)

    def error(self) -> np.ndarray:
        """The measured tilt (rotation vector, world) from the source's."""
        return tilt(self.env.data.xmat[self.body].reshape(3, 3), self.up)

    def apply(self, targets: list[PalmTarget]) -> list[PalmTarget]:
        """``targets`` with the holding palms' moved as the turns so far moved their hold: by
        the same displacement and turned alike. A displacement, not the turn about the support:
        a retreat's targets 15 cm above the hold would swing out by that lever (a 10 deg turn
        put one 5 cm out of reach)."""
        hold = {t.site: t.pos for t in self.hold}
        out = []
        for t in targets:
            if site_side(t.site) not in self.sides:
                out.append(t)
                continue
            h = hold.get(t.site, t.pos)
            moved = self.rot @ h + self.shift - h
            out.append(PalmTarget(t.site, t.pos + moved, None if t.rot is None else self.rot @ t.rot))
        return out

    def still(self) -> bool:
        """Whether the object turns slower than ``STILL``."""
        return float(np.linalg.norm(self.env.data.cvel[self.body][:3])) < STILL

    def __call__(self, k: int) -> list[PalmTarget]:
        """The next step's targets: the hold turned once more, by ``gain`` x the tilt now (held
        while the object still swings)."""
        if self._at == self.env.time or not self.still():
            return self.apply(self.hold)
        self._at = self.env.time
        step = self.gain * self.error()
        angle = float(np.linalg.norm(step))
        room = max(self.max_angle - self.turned, 0.0)
        if angle > room:
            step, angle = step * room / angle, room
        points = support_points(self.env, self.obj)
        if angle > 0.0 and points:  # lifted off (no pivot): hold the last targets
            r, pivot = rotation(step), np.mean(points, axis=0)
            self.rot, self.shift = r @ self.rot, r @ self.shift + pivot - r @ pivot
            self.turned += angle
        return self.apply(self.hold)
