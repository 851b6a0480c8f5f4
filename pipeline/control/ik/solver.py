"""Whole-body IK with placo on the simulated G1 MJCF, with HumanoidMimicGen's escalating
free-joint sets (arm -> arm + torso -> arm + legs -> full body).

Feet stay where they are (hard frame tasks), the CoM stays inside their support polygon, the
trunk is kept upright (soft), palms reach position (+ optional orientation) targets, joint
limits hold, and weighted posture tasks keep the joint displacement from the starting
configuration small. The first joint set that reaches every target wins and is reported.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pipeline.control.ik.config import IKConfig, JointSet
from pipeline.control.ik.conversion import StateMap
from pipeline.control.placo_model import load_placo_robot

FEET = ("left_foot", "right_foot")


@dataclass
class PalmTarget:
    site: str  # left_palm | right_palm
    pos: np.ndarray  # world position (m)
    rot: np.ndarray | None = None  # world rotation matrix 3x3, or None for position only


@dataclass
class IKResult:
    success: bool
    qpos: np.ndarray  # full MuJoCo qpos with the robot part solved
    joint_set: str | None  # the set that succeeded (or the last tried)
    position_errors: dict[str, float] = field(default_factory=dict)
    orientation_errors_deg: dict[str, float] = field(default_factory=dict)
    reason: str = ""
    tried: list[str] = field(default_factory=list)


def _rot_err_deg(a: np.ndarray, b: np.ndarray) -> float:
    c = (np.trace(a.T @ b) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


class WholeBodyIK:
    """Solve palm targets for one robot (placo model shared across solves)."""

    def __init__(self, scene, cfg: IKConfig, robot_cfg, sole_size=None):
        import placo

        self._placo = placo
        self.cfg = cfg
        self.robot = load_placo_robot(robot_cfg, humanoid=False)
        self.map = StateMap(scene, self.robot)
        self.names = self.map.names
        size = sole_size if sole_size is not None else robot_cfg.feet.sole_size
        self.half_sole = np.asarray(size[:2], float) / 2.0

    def _free(self, joint_set: JointSet) -> set[str]:
        return {n for n in self.names if any(re.fullmatch(p, n) for p in joint_set.joints)}

    def _support_polygon(self) -> list[np.ndarray]:
        hx, hy = self.half_sole
        pts = []
        for foot in FEET:
            T = self.robot.get_T_world_frame(foot)
            for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1)):
                pts.append((T[:3, :3] @ np.array([sx * hx, sy * hy, 0.0]) + T[:3, 3])[:2])
        return _convex_hull(pts)[::-1]  # placo wants the polygon clockwise

    def _attempt(self, qpos: np.ndarray, targets: list[PalmTarget], joint_set: JointSet, iterations: int | None = None):
        placo, cfg, robot = self._placo, self.cfg, self.robot
        self.map.to_placo(qpos)
        solver = placo.KinematicsSolver(robot)
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(False)
        solver.mask_fbase(not joint_set.floating_base)
        free = self._free(joint_set)
        for name in self.names:
            if name not in free:
                solver.mask_dof(name)
        if joint_set.floating_base:
            for foot in FEET:
                solver.add_frame_task(foot, robot.get_T_world_frame(foot)).configure(foot, "hard", 1.0, 1.0)
            polygon = self._support_polygon()
            solver.add_com_polygon_constraint(polygon, cfg.com_margin).configure("com", "hard")
            # The lower-body controller that executes the result keeps the pelvis level and
            # the CoM over the feet's midpoint; solutions that agree with it track well.
            level = solver.add_orientation_task("pelvis", _yaw_only(robot.get_T_world_frame("pelvis")))
            level.configure("pelvis_level", "soft", cfg.pelvis_level_weight)
            mid = np.mean([robot.get_T_world_frame(f)[:3, 3] for f in FEET], axis=0)
            com = solver.add_com_task(mid)
            com.mask.set_axises("xy")
            com.configure("com_centre", "soft", cfg.com_centre_weight)
        if joint_set.floating_base or any(n.startswith("waist") for n in free):
            trunk = solver.add_orientation_task("trunk", np.eye(3))
            trunk.configure("trunk", "soft", cfg.trunk_weight)
        moving = []
        for t in targets:
            task = solver.add_position_task(t.site, np.asarray(t.pos, float))
            task.configure(f"{t.site}_pos", "soft", 1.0)
            moving.append((task, robot.get_T_world_frame(t.site)[:3, 3].copy(), np.asarray(t.pos, float)))
            if t.rot is not None:
                solver.add_orientation_task(t.site, t.rot).configure(f"{t.site}_rot", "soft", cfg.orientation_weight)
        assigned: set[str] = set()
        for group in cfg.displacement:
            names = [n for n in free if n not in assigned and re.fullmatch(group.joints, n)]
            assigned |= set(names)
            if names:
                posture = solver.add_joints_task()
                posture.set_joints({n: robot.get_joint(n) for n in names})
                posture.configure(f"posture_{group.joints}", "soft", group.weight)
        solver.add_regularization_task(cfg.regularization)
        # The targets travel from the palms' start to the goal over the first half of the
        # iterations: one big jump lands large motions in local minima.
        iterations = cfg.iterations if iterations is None else iterations
        ramp = max(1, iterations // 2)
        for k in range(iterations):
            s = min(1.0, (k + 1) / ramp)
            for task, start, goal in moving:
                task.target_world = start + s * (goal - start)
            solver.solve(True)
            robot.update_kinematics()
        pos_err, rot_err = {}, {}
        for t in targets:
            T = robot.get_T_world_frame(t.site)
            pos_err[t.site] = float(np.linalg.norm(T[:3, 3] - t.pos))
            if t.rot is not None:
                rot_err[t.site] = _rot_err_deg(T[:3, :3], t.rot)
        ok = all(e <= cfg.position_tolerance for e in pos_err.values()) and all(
            e <= cfg.orientation_tolerance_deg for e in rot_err.values()
        )
        return ok, self.map.from_placo(qpos), pos_err, rot_err

    def solve(
        self,
        qpos: np.ndarray,
        targets: list[PalmTarget],
        reject: Callable[[np.ndarray], str | None] | None = None,
        joint_sets: list[str] | None = None,
        iterations: int | None = None,
    ) -> IKResult:
        """Reach ``targets`` from the full MuJoCo ``qpos``, escalating the free joints.

        Args:
            qpos: the current full qpos (robot + objects); only the robot part changes.
            targets: palm targets in world coordinates.
            reject: optional check of a solution (e.g. the sphere collision model) that
                returns a reason to reject it, or None to accept.
            joint_sets: names of the sets to try (default: all, in escalation order).
            iterations: QP iterations per attempt (default: ``ik.iterations``); tracking a
                slowly moving target from the previous solution needs only a few.
        """
        sets = [s for s in self.cfg.joint_sets if joint_sets is None or s.name in joint_sets]
        tried, best = [], None
        for joint_set in sets:
            tried.append(joint_set.name)
            try:
                ok, sol, pos_err, rot_err = self._attempt(qpos, targets, joint_set, iterations)
                reason = ""
            except RuntimeError as exc:  # placo raises on an infeasible QP
                ok, sol, pos_err, rot_err = False, qpos.copy(), {}, {}
                reason = f"{joint_set.name}: {str(exc).splitlines()[0]}"
            if ok and reject is not None:
                reason = reject(sol) or ""
                ok = not reason
            result = IKResult(ok, sol, joint_set.name, pos_err, rot_err, reason, list(tried))
            if ok:
                return result
            worst = max(pos_err.values(), default=math.inf)
            if best is None or worst < max(best.position_errors.values(), default=math.inf):
                best = result
        assert best is not None, "conf/control/ik: joint_sets is empty"
        worst = max(best.position_errors.values(), default=math.inf)
        best.reason = best.reason or (
            f"unreachable: palm error {worst:.3f} m > {self.cfg.position_tolerance} m "
            f"with every joint set ({', '.join(tried)})"
        )
        best.tried = tried
        return best


def _yaw_only(T: np.ndarray) -> np.ndarray:
    yaw = math.atan2(T[1, 0], T[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _convex_hull(points: list[np.ndarray]) -> list[np.ndarray]:
    """Counter-clockwise convex hull (monotone chain) of 2D points."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return [np.array(p) for p in lower[:-1] + upper[:-1]]
