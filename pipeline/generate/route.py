"""The walk to a skill's stance, planned on the collision checker's sphere model: the straight
walk or a one-waypoint detour around what blocks it, with what the hands hold (and what rests
on it) carried along."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pipeline.control.facade.controller import WholeBodyController
from pipeline.sim.env import SimEnv
from pipeline.skills.timeline import hand_geoms, subtree_geoms
from pipeline.spatial import yaw_quat

# Lateral offsets (m) of the one detour waypoint tried when the straight walk collides, nearest
# first: a shelf-sized obstacle (0.6-0.9 m wide) is passed with room for the walk's sway
DETOUR_OFFSETS = (0.8, -0.8, 1.1, -1.1, 1.4, -1.4)

HOLD_DIST = 0.03  # m: a grasping hand this close to an object holds it (path checks carry it)


class RoutePlanner:
    """Plans walks in ``env``'s current state and tells what the robot holds.

    Args:
        env: The trial's environment (its current state is the walk's start).
        checker: The world-only collision checker of the walk, or None (no route planning:
            ``held_objects`` still works, the rest needs it).
        controller: The facade, for its grasp commands.
    """

    def __init__(self, env: SimEnv, checker, controller: WholeBodyController):
        self.env, self.checker, self.controller = env, checker, controller

    def plan(self, goal, target: str) -> tuple[list[tuple[float, float, float]], str]:
        """Waypoints to ``goal``: the straight walk if the sphere model finds it free, else a
        detour through one point beside the path's middle (the nearest free one), else the
        straight walk's collision as the reason."""
        blocked = self.path_blocked(goal, target=target)
        if not blocked:
            return [goal], ""
        a = self.env.scene.robot.base_qpos_adr
        here = self.env.data.qpos[a : a + 2].copy()
        delta = np.asarray(goal[:2]) - here
        length = float(np.linalg.norm(delta))
        if length < 1e-6:
            return [goal], blocked
        side = np.array([-delta[1], delta[0]]) / length
        mid = here + 0.5 * delta
        for offset in DETOUR_OFFSETS:
            x, y = mid + offset * side
            via = (float(x), float(y), float(math.atan2(goal[1] - y, goal[0] - x)))
            if not self.path_blocked(via, target=target) and not self.path_blocked(goal, (x, y), target):
                return [via, goal], ""
        return [goal], blocked

    def collides(self, entity: str) -> bool:
        """Whether the sphere model has world spheres of ``entity`` (a marked zone has none)."""
        bodies = set(self.checker.entities.get(entity, ()))
        return any(b in bodies for b in self.checker.world_bodies)

    def path_blocked(self, goal, start_xy=None, target: str | None = None) -> str:
        """Sphere-model check of the straight walk to ``goal`` (the current body pose slid
        along the base path, from ``start_xy`` if given): a reason when it collides. While
        carrying, the held objects go along and the hands may touch the place ``target`` (the
        links meant to be in contact, as HumanoidMimicGen shrinks them)."""
        env, r = self.env, self.env.scene.robot
        a = r.base_qpos_adr
        start = env.data.qpos.copy()
        if start_xy is not None:
            start[a : a + 2] = start_xy
        end = start.copy()
        end[a : a + 2] = goal[:2]
        end[a + 3 : a + 7] = yaw_quat(goal[2])
        self.checker.set_world(env.data)
        held = self.carried_objects()
        for obj in held:  # carried along: the straight-slide check would leave it behind
            self.checker.allow_any_contact(obj)
        if held and target is not None and self.collides(target):  # a zone has nothing to touch
            m = env.model
            for side in ("left", "right"):
                for body in {int(m.geom_bodyid[g]) for g in hand_geoms(m, f"{side}_palm")}:
                    self.checker.allow_contact(m.body(body).name, target)
        path = self.checker.check_path(np.stack([start, end]))
        if held:
            self.checker.reset_contacts()
        if path.collides:
            i = int(np.flatnonzero(path.samples.collides)[0])
            return f"walk to ({goal[0]:.2f}, {goal[1]:.2f}): {path.samples.reason(i)}"
        return ""

    def carried_objects(self) -> list[str]:
        """The held objects and, transitively, the task objects resting on or against them (a
        box on a pushed cart goes along with it)."""
        env = self.env
        m, d = env.model, env.data
        carried = self.held_objects()
        body_of = {}
        for obj in env.scene.task.objects:
            for b in env.scene.entities[obj.name].subtree_body_ids:
                body_of[int(b)] = obj.name
        touching = set()
        for i in range(d.ncon):
            c = d.contact[i]
            a, b = body_of.get(int(m.geom_bodyid[c.geom1])), body_of.get(int(m.geom_bodyid[c.geom2]))
            if a and b and a != b:
                touching |= {(a, b), (b, a)}
        grew = True
        while grew:
            new = {b for a, b in touching if a in carried and b not in carried}
            carried += sorted(new)
            grew = bool(new)
        return carried

    def held_objects(self) -> list[str]:
        """Task objects a palm holds now: its grasp signal is on and the hand is within
        HOLD_DIST of the object (adhesion holds through a thin gap, contacts come and go)."""
        env, c = self.env, self.controller
        m, d = env.model, env.data
        out = []
        for obj in env.scene.task.objects:
            geoms = subtree_geoms(m, env.scene.entities[obj.name].body_id)
            for side, g in zip(("left", "right"), c.action.grasp, strict=True):
                if g <= 0.0:
                    continue
                near = min((mujoco.mj_geomDistance(m, d, h, o, HOLD_DIST, None)
                            for h in hand_geoms(m, f"{side}_palm") for o in geoms), default=HOLD_DIST)  # fmt: skip
                if near < HOLD_DIST:
                    out.append(obj.name)
                    break
        return out
