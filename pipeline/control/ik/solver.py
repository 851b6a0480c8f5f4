"""Whole-body IK with placo on the simulated G1 MJCF, with HumanoidMimicGen's escalating
free-joint sets (arm -> arm + torso -> arm + legs -> full body).

Solutions are postures the standing controller that executes them ends up in: feet where they
are (hard frame tasks), the pelvis at the feet's heading with the hip hinge's pitch and the CoM
over the feet's midpoint (hard), the legs following that balance in every set (in the arm and
arm + torso sets at the current pelvis height). Palms reach position (+ optional orientation)
targets, joint limits hold, and weighted posture tasks keep the chosen joints' displacement
from the starting configuration small. The first joint set that reaches every target wins and
is reported.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from pipeline.artifacts.atomic import write_text_atomic
from pipeline.control.ik.config import IKConfig, JointSet
from pipeline.control.ik.conversion import StateMap
from pipeline.control.placo_model import CACHE as PAIRS_CACHE
from pipeline.control.placo_model import load_placo_robot
from pipeline.paths import resolve
from pipeline.spatial import site_side

FEET = ("left_foot", "right_foot")

# (free joints, balance joints that follow them, displacement groups (pattern, weight, names))
Layout = tuple[set[str], set[str], list[tuple[str, float, list[str]]]]


@dataclass
class _Problem:
    """A placo kinematics problem and its tasks (``WholeBodyIK._problem``)."""

    solver: Any
    feet: list  # frame tasks, FEET order
    level: Any  # pelvis orientation
    com: Any
    pelvis: Any  # pelvis height (held, or ramped to a bound), or None
    palms: list  # position task per target
    rots: list  # orientation task per target with a rotation
    postures: list  # (joints task, joint names)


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
    # failed only by palm distance (no collision or infeasible QP): ``position_errors`` say by how much
    missed: bool = False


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
        self.pelvis_range = tuple(float(v) for v in cfg.pelvis_height_range)
        self._robot_bodies = {int(b) for b in scene.robot.body_ids}
        self._robot_mask = np.zeros(scene.model.nbody, bool)
        self._robot_mask[list(self._robot_bodies)] = True
        # self_collision's model: the scene's with every geom but the robot's out of collision,
        # so the check after each solve skips the narrow phase of palm against object meshes
        # (robot-robot contacts are the same; fixture poses, set in the scene's model at each
        # reset, do not matter to it)
        self._model = copy.deepcopy(scene.model)
        others = ~self._robot_mask[self._model.geom_bodyid]
        self._model.geom_contype[others] = 0
        self._model.geom_conaffinity[others] = 0
        self._data = mujoco.MjData(self._model)
        # (joint set, sides with a target) -> _layout's answer: matching the regular expressions
        # against every joint name at each solve cost a tenth of a tracking solve
        self._layouts: dict[tuple[str, frozenset[str]], Layout] = {}
        self._problems: dict[tuple, _Problem] = {}
        self._balance_joints = {n for n in self.names if re.fullmatch(cfg.balance_joints, n)}
        self._load_collision_pairs()

    def _load_collision_pairs(self) -> None:
        """Restrict placo's self-collision pairs to arm links against the body and the other
        arm (the postures the IK can get wrong; leg-leg pairs overlap in the home pose)."""
        sc = self.cfg.self_collision
        links = {self._model.body(int(b)).name for b in self._robot_bodies}
        arms = sorted(n for n in links if re.fullmatch(sc.arm_links, n))
        body = sorted(n for n in links if re.fullmatch(sc.body_links, n))
        pairs = [[a, b] for a in arms for b in body]
        pairs += [[a, b] for a in arms for b in arms if a < b and site_side(a) != site_side(b)]
        text = json.dumps(pairs)
        path = resolve(PAIRS_CACHE) / f"ik-pairs-{hashlib.sha256(text.encode()).hexdigest()[:16]}.json"
        if not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            write_text_atomic(path, text)
        self.robot.load_collision_pairs(str(path))

    def self_collision(self, qpos: np.ndarray) -> str | None:
        """Why ``qpos`` is not a posture the robot can take: two of its links interpenetrate
        deeper than ``self_collision_depth`` (MuJoCo's own contact model), or None.

        The IK has no collision model of its own: an arm-only solution may put the upper arm
        through the torso, which in physics jams the arm and throws the robot over.
        """
        m, d = self._model, self._data
        d.qpos[:] = qpos
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        # Vectorised over the contacts: this runs after every solve (tracking: each step), and
        # a Python loop over MjContact structs cost ten times the collision pass itself.
        b = m.geom_bodyid[d.contact.geom[: d.ncon]]
        dist = d.contact.dist[: d.ncon]
        deep = self._robot_mask[b[:, 0]] & self._robot_mask[b[:, 1]] & (dist < -self.cfg.self_collision.depth)
        if not deep.any():
            return None
        i = int(np.flatnonzero(deep)[0])
        return f"self-collision: {m.body(int(b[i, 0])).name} in {m.body(int(b[i, 1])).name} by {-dist[i]:.3f} m"

    def _layout(self, joint_set: JointSet, targets: list[PalmTarget]) -> Layout:
        """The set's free joints (less those of an arm whose palm has no target: it holds),
        the balance joints that follow them (none with the floating base, where they are free)
        and the displacement groups among the free joints (pattern, weight, names: each joint
        in the first group it matches); cached per joint set and targeted sides."""
        sides = frozenset(site_side(t.site) for t in targets)
        key = (joint_set.name, sides)
        if key not in self._layouts:
            idle = [p for side, p in self.cfg.arm_joints.items() if side not in sides]
            free = {
                n
                for n in self.names
                if any(re.fullmatch(p, n) for p in joint_set.joints) and not any(re.fullmatch(p, n) for p in idle)
            }
            followers = set() if joint_set.floating_base else self._balance_joints - free
            groups, assigned = [], set()
            for group in self.cfg.displacement:
                names = [n for n in free if n not in assigned and re.fullmatch(group.joints, n)]
                assigned |= set(names)
                if names:
                    groups.append((group.joints, group.weight, names))
            self._layouts[key] = (free, followers, groups)
        return self._layouts[key]

    def _support_polygon(self) -> list[np.ndarray]:
        hx, hy = self.half_sole
        pts = []
        for foot in FEET:
            T = self.robot.get_T_world_frame(foot)
            for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1)):
                pts.append((T[:3, :3] @ np.array([sx * hx, sy * hy, 0.0]) + T[:3, 3])[:2])
        return _convex_hull(pts)[::-1]  # placo wants the polygon clockwise

    def _problem(self, joint_set: JointSet, targets: list[PalmTarget], height: bool, avoid_self: bool) -> _Problem:
        """The placo problem of this joint set, target layout, pelvis mode and self-collision
        flag, built once: building it (solver, masks, a dozen tasks) cost a fifth of a tracking
        solve, and its structure only depends on these. ``_attempt`` sets every target."""
        key = (joint_set.name, tuple((t.site, t.rot is not None) for t in targets), height, avoid_self)
        if key in self._problems:
            return self._problems[key]
        placo, cfg, robot = self._placo, self.cfg, self.robot
        solver = placo.KinematicsSolver(robot)
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(False)
        free, followers, groups = self._layout(joint_set, targets)
        # The standing controller executing the result balances whatever the upper body does:
        # with the legs "fixed" it still shifts the pelvis horizontally (at the commanded height
        # and orientation) to keep the CoM over the feet, so an arm or arm + torso solution that
        # leans the waist or holds a load out ends with the palms elsewhere (4-5 cm short in a
        # shelf place) unless the legs follow here as they will there. Their motion is that
        # controller's, not the set's: no posture cost, and the pelvis height stays where it is.
        solver.mask_fbase(False)
        for name in self.names:
            if name not in free and name not in followers:
                solver.mask_dof(name)
        eye = np.eye(4)
        feet = []
        for foot in FEET:
            task = solver.add_frame_task(foot, eye)
            task.configure(foot, "hard", 1.0, 1.0)
            feet.append(task)
        # What that controller holds while standing: the pelvis at the feet's heading, level
        # down to the hip hinge's height and pitched forward below it, and the CoM over the
        # feet's midpoint (hard: a solution that differs is not the posture the robot ends up in).
        level = solver.add_orientation_task("pelvis", np.eye(3))
        level.configure("pelvis_level", "hard")
        com = solver.add_com_task(np.zeros(3))
        com.mask.set_axises("xy")
        com.configure("com_centre", "hard")
        if avoid_self:
            avoid = solver.add_avoid_self_collisions_constraint()
            avoid.self_collisions_margin = cfg.self_collision.margin
            avoid.self_collisions_trigger = cfg.self_collision.trigger
        if joint_set.floating_base or any(n.startswith("waist") for n in free):
            trunk = solver.add_orientation_task("trunk", np.eye(3))
            trunk.configure("trunk", "soft", cfg.trunk_weight)
        pelvis = None
        if not joint_set.floating_base or height:
            # Without the floating base: the height the controller is commanded now. With it and
            # a bound: ramped with the palm targets (one hard jump to the bound, together with
            # the other hard tasks, leaves the joint limits no feasible step).
            pelvis = solver.add_position_task("pelvis", np.zeros(3))
            pelvis.mask.set_axises("z")
            pelvis.configure("pelvis_height", "hard")
        palms, rots = [], []
        for t in targets:
            task = solver.add_position_task(t.site, np.zeros(3))
            task.configure(f"{t.site}_pos", "soft", 1.0)
            palms.append(task)
            if t.rot is not None:
                rot = solver.add_orientation_task(t.site, np.eye(3))
                rot.configure(f"{t.site}_rot", "soft", cfg.orientation_weight)
                rots.append(rot)
        postures = []
        for pattern, weight, names in groups:
            posture = solver.add_joints_task()
            posture.configure(f"posture_{pattern}", "soft", weight)
            postures.append((posture, names))
        solver.add_regularization_task(cfg.regularization)
        problem = _Problem(solver, feet, level, com, pelvis, palms, rots, postures)
        self._problems[key] = problem
        return problem

    def _attempt(
        self,
        qpos: np.ndarray,
        targets: list[PalmTarget],
        joint_set: JointSet,
        iterations: int | None = None,
        pelvis_height: float | None = None,
        avoid_self: bool = False,
    ):
        cfg, robot = self.cfg, self.robot
        self.map.to_placo(qpos)
        bounded = joint_set.floating_base and pelvis_height is not None
        p = self._problem(joint_set, targets, bounded, avoid_self)
        feet = [robot.get_T_world_frame(f) for f in FEET]
        for task, T in zip(p.feet, feet, strict=True):
            task.T_world_frame = T
        heading = _mean_yaw(feet)
        p.com.target_world = (feet[0][:3, 3] + feet[1][:3, 3]) / 2.0  # their midpoint
        moving = []
        if p.pelvis is not None:
            start = robot.get_T_world_frame("pelvis")[:3, 3].copy()
            p.pelvis.target_world = start
            if bounded:
                goal = start.copy()
                goal[2] = pelvis_height
                moving.append((p.pelvis, start, goal))
        rots = iter(p.rots)
        for t, task in zip(targets, p.palms, strict=True):
            moving.append((task, robot.get_T_world_frame(t.site)[:3, 3].copy(), np.asarray(t.pos, float)))
            if t.rot is not None:
                next(rots).R_world_frame = t.rot
        for posture, names in p.postures:
            posture.set_joints({n: robot.get_joint(n) for n in names})
        level, solver = p.level, p.solver
        # The targets travel from the palms' start to the goal over the first half of the
        # iterations: one big jump lands large motions in local minima. A tracking solve
        # (``iterations`` given, from the previous step's solution) then ends at the first
        # iteration whose step is under ``tracking_converged_step`` in every coordinate.
        tracking = iterations is not None
        iterations = cfg.iterations if iterations is None else iterations
        ramp = max(1, iterations // 2)
        moving = [(task, start, goal - start) for task, start, goal in moving]
        level_z = math.nan
        for k in range(iterations):
            s = min(1.0, (k + 1) / ramp)
            if k < ramp:  # past the ramp the targets stay at the goal
                for task, start, delta in moving:
                    task.target_world = start + s * delta
            # the controller pitches the pelvis forward as it goes down (stand.hip_hinge): the
            # target follows this solution's pelvis height (unchanged while it holds still)
            z = float(robot.get_T_world_frame("pelvis")[2, 3])
            if z != level_z:
                level.R_world_frame = heading @ _pitch(cfg.hip_hinge.pitch(z))
                level_z = z
            step = solver.solve(True)  # the configuration change (velocity coordinates)
            robot.update_kinematics()
            if tracking and k + 1 >= ramp and max(step.max(), -step.min()) < cfg.tracking_converged_step:
                break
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

    def _bounded_attempt(
        self,
        qpos,
        targets,
        joint_set: JointSet,
        iterations: int | None,
        avoid_self: bool = False,
        pelvis_step: float | None = None,
    ):
        """``_attempt`` with the pelvis height inside the lower-body controller's range (and
        within ``pelvis_step`` of its height in ``qpos`` when given).

        placo's kinematics QP takes no inequality on a floating-base coordinate, so the bound
        is an active set of one: a solution whose pelvis left the range is solved again with
        the pelvis held (hard) at the violated bound, where the bounded optimum lies.
        """
        out = self._attempt(qpos, targets, joint_set, iterations, avoid_self=avoid_self)
        if not joint_set.floating_base:
            return out
        lo, hi = self.pelvis_range
        if pelvis_step is not None:
            z0 = float(qpos[self.map.base + 2])
            lo, hi = max(lo, z0 - pelvis_step), min(hi, z0 + pelvis_step)
        z = float(out[1][self.map.base + 2])
        if lo <= z <= hi:
            return out
        bound = min(max(z, lo), hi)
        return self._attempt(qpos, targets, joint_set, iterations, pelvis_height=bound, avoid_self=avoid_self)

    def solve(
        self,
        qpos: np.ndarray,
        targets: list[PalmTarget],
        reject: Callable[[np.ndarray], str | None] | None = None,
        joint_sets: list[str] | None = None,
        iterations: int | None = None,
        pelvis_step: float | None = None,
    ) -> IKResult:
        """Reach ``targets`` from the full MuJoCo ``qpos``, escalating the free joints.

        Args:
            qpos: the current full qpos (robot + objects); only the robot part changes.
            targets: palm targets in world coordinates.
            reject: optional check of a solution (e.g. the sphere collision model) that
                returns a reason to reject it, or None to accept.
            joint_sets: names of the sets to try (default: all, in escalation order).
            iterations: QP iterations per attempt (default: ``ik.iterations``); tracking a
                slowly moving target from the previous solution needs only a few. Given, the
                solve is a tracking one: no target ramp, and these are at most (it ends once
                converged, ``ik.tracking_converged_step``).
            pelvis_step: the largest pelvis height change from ``qpos`` (m), for tracking: a
                solution may not raise or lower the pelvis faster than the controller does
                (unbounded, a deep squat's solutions jumped 8 cm per step along the family
                of leg postures that reach the same palms, and the next steps, solved from
                there, lost the palms).
        """
        sets = [s for s in self.cfg.joint_sets if joint_sets is None or s.name in joint_sets]
        tried, best = [], None
        for joint_set in sets:
            tried.append(joint_set.name)
            try:
                ok, sol, pos_err, rot_err = self._bounded_attempt(
                    qpos, targets, joint_set, iterations, pelvis_step=pelvis_step
                )
                reason = ""
                collision = self.self_collision(sol) if ok else None
                if collision:
                    # Solved again with placo's self-collision avoidance on the arm pairs
                    # (2-3 ms per iteration, so only when the plain solution collides).
                    ok, sol, pos_err, rot_err = self._bounded_attempt(
                        qpos, targets, joint_set, iterations, True, pelvis_step
                    )
                    collision = self.self_collision(sol) if ok else None
            except RuntimeError as exc:  # placo raises on an infeasible QP
                ok, sol, pos_err, rot_err = False, qpos.copy(), {}, {}
                reason = f"{joint_set.name}: {str(exc).splitlines()[0]}"
            if ok:
                reason = collision or (reject(sol) if reject is not None else None) or ""
                ok = not reason
            result = IKResult(ok, sol, joint_set.name, pos_err, rot_err, reason, list(tried))
            if ok:
                return result
            worst = max(pos_err.values(), default=math.inf)
            if best is None or worst < max(best.position_errors.values(), default=math.inf):
                best = result
        assert best is not None, "conf/control/ik: joint_sets is empty"
        worst = max(best.position_errors.values(), default=math.inf)
        if not best.reason:
            best.missed = bool(best.position_errors)
            best.reason = (
                f"unreachable: palm error {worst:.3f} m > {self.cfg.position_tolerance} m "
                f"with every joint set ({', '.join(tried)})"
            )
        best.tried = tried
        return best


def _mean_yaw(frames: list[np.ndarray]) -> np.ndarray:
    """Yaw-only rotation at the mean heading of ``frames`` (the controller's pelvis target)."""
    yaw = math.atan2(sum(T[1, 0] for T in frames), sum(T[0, 0] for T in frames))
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _pitch(angle: float) -> np.ndarray:
    """Rotation about the pelvis' y axis; positive pitches the trunk forward."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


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
