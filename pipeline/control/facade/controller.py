"""The controller facade: what later stages drive the robot through.

Give it a base goal (``walk_to``), palm targets (``reach``), or a full hybrid action
(``act``); it steps MuJoCo physics through the lower-body controller (which also computes the
upper body's torques from its joint targets) and the palm adhesion actuators, and reports a
``MotionResult``: done, fell, collided, timeout or unreachable, with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from pipeline.control.ik.solver import IKResult, PalmTarget, WholeBodyIK
from pipeline.control.locomotion import LocomotionController
from pipeline.control.status import COLLIDED, DONE, FELL, TIMEOUT, UNREACHABLE
from pipeline.robot.action import ACTION_DIM, UPPER_BODY_JOINTS, HybridAction
from pipeline.sim.env import SimEnv
from pipeline.spatial import id_mask, quat_yaw


@dataclass
class MotionResult:
    status: str
    reason: str = ""
    duration_s: float = 0.0
    details: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == DONE


class WholeBodyController:
    """Drives one ``SimEnv`` with the hybrid action interface.

    Args:
        env: the environment (already reset).
        cfg: the root config (``control``, ``robot`` and ``sim`` are read).
        checker: optional world-only ``CollisionChecker`` of the scene: ``follow`` then prefers
            IK solutions its sphere model finds free of the contacts this facade reports.
    """

    def __init__(self, env: SimEnv, cfg, checker=None):
        self.env, self.scene = env, env.scene
        self.cfg = cfg.control.facade
        sim = cfg.sim
        self.substeps = max(1, sim.physics_hz // sim.control_hz)
        self.control_dt = self.substeps / sim.physics_hz
        self.loco = LocomotionController(self.scene, cfg.control.locomotion, cfg.robot, sim.control_hz)
        self._ik_args = (self.scene, cfg.control.ik, cfg.robot)
        self._ik: WholeBodyIK | None = None
        r = self.scene.robot
        self._upper_idx = np.array([r.joint_names.index(j) for j in UPPER_BODY_JOINTS])
        self._contact_ok = {
            mujoco.mj_name2id(self.scene.model, mujoco.mjtObj.mjOBJ_BODY, b) for b in self.cfg.contact_bodies
        }
        self._carry_ok = {
            mujoco.mj_name2id(self.scene.model, mujoco.mjtObj.mjOBJ_BODY, b) for b in self.cfg.carry_contact_bodies
        }
        self._entity_bodies = {b for e in self.scene.entities.values() for b in e.subtree_body_ids}
        self._object_bodies = {
            b for e in self.scene.entities.values() if e.free_qpos_adr is not None for b in e.subtree_body_ids
        }
        nb = self.scene.model.nbody
        self._robot_mask = id_mask(nb, self.scene.robot.body_ids.tolist())
        self._entity_mask = id_mask(nb, self._entity_bodies)
        self._object_mask = id_mask(nb, self._object_bodies)
        self._contact_ok_mask = id_mask(nb, self._contact_ok)
        self._carry_ok_mask = id_mask(nb, self._carry_ok)
        self.checker = checker
        self._floating = {s.name: s.floating_base for s in cfg.control.ik.joint_sets}
        if checker is not None:
            # The sphere model under this facade's contact rule (``_unexpected_contact``): a
            # robot body against a task entity, unless it is meant to touch (the hands), or
            # it carries what it touches. Hands on a box are then contacts, not collisions.
            hands = (self._contact_ok, self._entity_bodies)
            self._free_hands = checker.contact_rules(self._entity_bodies, [hands])
            self._carrying = checker.contact_rules(self._entity_bodies, [hands, (self._carry_ok, self._object_bodies)])
            # A tracked IK solution at least this far (m) from the world clears the next step's
            # check too (``follow``): the checker resolves distances up to two grid cells beyond
            # its largest sphere (2 cm with control.collision.grid_resolution 0.01), the most it
            # can see for every link.
            self._clearance = 2.0 * checker.cfg.grid_resolution
        self.on_tick: list[Callable[[SimEnv], None]] = []
        # The last commanded palm targets (world): a squeeze stays a squeeze when a
        # following motion is given relative to them.
        self.palm_targets: dict[str, np.ndarray] = {}
        self.palm_rot_targets: dict[str, np.ndarray] = {}
        self.reset()

    @property
    def ik(self) -> WholeBodyIK:
        if self._ik is None:
            self._ik = WholeBodyIK(*self._ik_args)
        return self._ik

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Stand where the robot is, holding its current upper-body pose."""
        r, d = self.scene.robot, self.env.data
        self.palm_targets, self.palm_rot_targets = {}, {}
        self.loco.reset(self.env)
        self.action = HybridAction(
            upper_body=d.qpos[r.qpos_adr][self._upper_idx].copy(),
            command=np.array([0.0, 0.0, 0.0, d.qpos[r.base_qpos_adr + 2]]),
            grasp=np.zeros(2),
        )

    @property
    def base_pose(self) -> tuple[np.ndarray, float]:
        a = self.scene.robot.base_qpos_adr
        q = self.env.data.qpos
        return q[a : a + 3].copy(), quat_yaw(q[a + 3 : a + 7])

    def tick(self) -> MotionResult | None:
        """One control period of physics; a result when the motion must end."""
        env, r = self.env, self.scene.robot
        tau = self.loco.step(env, self.action.command, self.action.upper_body)
        env.data.ctrl[r.motor_ids] = tau
        env.data.ctrl[r.adhesion_ids["left"]] = self.action.grasp[0]
        env.data.ctrl[r.adhesion_ids["right"]] = self.action.grasp[1]
        env.step(n=self.substeps)
        for hook in self.on_tick:
            hook(env)
        st = self.loco.status
        if st.fell:
            return MotionResult(FELL, st.fall_reason or "fell")
        bad = self._unexpected_contact()
        if bad:
            return MotionResult(COLLIDED, bad)
        return None

    def _unexpected_contact(self) -> str:
        m, d = self.scene.model, self.env.data
        if d.ncon == 0:
            return ""
        # Vectorised over the contacts (this runs every control tick): robot body against a
        # task entity, unless the robot body may touch, or carries what it touches.
        b = m.geom_bodyid[d.contact.geom[: d.ncon]]  # [ncon, 2]
        carrying = bool(np.any(self.action.grasp > 0))
        for rb, eb in ((b[:, 0], b[:, 1]), (b[:, 1], b[:, 0])):
            bad = self._robot_mask[rb] & self._entity_mask[eb] & ~self._contact_ok_mask[rb]
            if carrying:
                bad &= ~(self._object_mask[eb] & self._carry_ok_mask[rb])  # a carried object rests on the forearms
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                return f"{m.body(int(rb[i])).name} touched {m.body(int(eb[i])).name}"
        return ""

    def _run(
        self,
        duration_s: float,
        until: Callable[[], bool] | None = None,
        update: Callable[[float], None] | None = None,
    ) -> MotionResult:
        ticks = max(1, round(duration_s / self.control_dt))
        for k in range(ticks):
            if update is not None:
                update(k * self.control_dt)
            result = self.tick()
            if result is not None:
                result.duration_s = (k + 1) * self.control_dt
                return result
            if until is not None and until():
                return MotionResult(DONE, duration_s=(k + 1) * self.control_dt)
        return MotionResult(TIMEOUT if until is not None else DONE, duration_s=ticks * self.control_dt)

    # --------------------------------------------------------------- motions
    def act(self, action, duration_s: float) -> MotionResult:
        """Hold a full hybrid action (object or 23-vector) for ``duration_s``."""
        if not isinstance(action, HybridAction):
            action = HybridAction.from_vector(np.asarray(action, float).reshape(ACTION_DIM))
        self.action = action
        return self._run(duration_s)

    def stand(self, duration_s: float) -> MotionResult:
        self.action.command[:3] = 0.0
        return self._run(duration_s)

    def walk_to(self, x: float, y: float, yaw: float, timeout_s: float) -> MotionResult:
        """Walk until the pelvis is at (x, y) with heading ``yaw`` (world), then settle."""
        w = self.cfg.walk_to
        vmax = np.asarray(w.max_speed, float)
        self.action.command[3] = w.pelvis_height  # knees bent: the gait needs the travel

        # These run every control tick of a walk: plain float arithmetic on the pelvis pose (the
        # same operations as on numpy scalars, so the same commands) at a fifth of the cost.
        vx, vy, vyaw = (float(v) for v in vmax)
        tol, tol_yaw = w.position_tolerance, math.radians(w.yaw_tolerance_deg)

        def pose() -> tuple[float, float, float]:
            a = self.scene.robot.base_qpos_adr
            q = self.env.data.qpos[a : a + 7].tolist()
            return q[0], q[1], quat_yaw(q[3:7])

        def arrived(px: float, py: float, heading: float) -> bool:
            return math.hypot(x - px, y - py) < tol and abs(_wrap(yaw - heading)) < tol_yaw

        def update(_t: float) -> None:
            px, py, heading = pose()
            if arrived(px, py, heading):
                self.action.command[:3] = [0.0, 0.0, 0.0]
                return
            c, s = math.cos(-heading), math.sin(-heading)
            ex, ey = c * (x - px) - s * (y - py), s * (x - px) + c * (y - py)  # body frame (as rotate_z)
            cx, cy = min(max(w.gain_xy * ex, -vx), vx), min(max(w.gain_xy * ey, -vy), vy)
            speed = float(np.linalg.norm([cx, cy]))
            if 0 < speed < w.min_speed and np.linalg.norm([ex, ey]) > tol:
                cx, cy = cx * (w.min_speed / speed), cy * (w.min_speed / speed)
            yaw_rate = min(max(w.gain_yaw * _wrap(yaw - heading), -vyaw), vyaw)
            self.action.command[:3] = [cx, cy, yaw_rate]

        def settled() -> bool:
            return arrived(*pose()) and not self.loco.status.walking

        result = self._run(timeout_s, until=settled, update=update)
        self.action.command[:3] = 0.0
        if result.ok:
            settle = self._run(w.settle_s)
            if not settle.ok:
                return settle
        pos, heading = self.base_pose
        result.details = {"position_error": math.hypot(x - pos[0], y - pos[1]),
                          "yaw_error_deg": math.degrees(abs(_wrap(yaw - heading)))}  # fmt: skip
        if result.status == TIMEOUT:
            result.reason = f"not at the goal after {timeout_s} s ({result.details['position_error']:.3f} m off)"
        return result

    def reach(self, targets: list[PalmTarget], reject=None, tolerance: float | None = None) -> MotionResult:
        """Move the palms to world targets: whole-body IK from the measured state, then the
        upper-body targets and pelvis height it implies, interpolated and held in physics.

        The result is closed on the measured palm positions: while a palm misses its target
        (tracking error under load, legs placed differently by the lower-body controller),
        the IK target is shifted by the remaining error and the motion is refined, up to
        ``reach.refine_rounds`` times. ``tolerance`` overrides ``reach.tolerance`` (m).
        """
        r, rc = self.scene.robot, self.cfg.reach
        tol = rc.tolerance if tolerance is None else tolerance
        for t in targets:
            self.palm_targets[t.site] = np.asarray(t.pos, float).copy()
            if t.rot is not None:
                self.palm_rot_targets[t.site] = np.asarray(t.rot, float).copy()
        palms = self.env.data.site_xpos
        aims = [PalmTarget(t.site, np.asarray(t.pos, float).copy(), t.rot) for t in targets]
        total, sets, errors = 0.0, [], {}
        for round_ in range(rc.refine_rounds + 1):
            sol = self.ik.solve(self.env.data.qpos.copy(), aims, reject=reject)
            if not sol.success:
                if round_ == 0:
                    return MotionResult(UNREACHABLE, sol.reason, details={"tried": sol.tried})
                break  # keep the best physical result so far
            sets.append(sol.joint_set)
            result = self._move_to(sol.qpos, rc.settle_s if round_ == 0 else rc.refine_settle_s)
            total += result.duration_s
            if not result.ok:
                result.duration_s = total
                return result
            errors = {t.site: float(np.linalg.norm(palms[r.palm_site_ids[_side(t.site)]] - t.pos))
                      for t in targets}  # fmt: skip
            if max(errors.values()) <= tol:
                break
            for aim, t in zip(aims, targets, strict=True):
                aim.pos = aim.pos + (t.pos - palms[r.palm_site_ids[_side(t.site)]])
        result = MotionResult(DONE, duration_s=total,
                              details={"joint_set": sets[0] if sets else None, "rounds": len(sets),
                                       "palm_errors": errors})  # fmt: skip
        worst = max(errors.values()) if errors else math.inf
        if worst > tol:
            result.status = TIMEOUT
            result.reason = f"palm {worst:.3f} m from its target after {total:.2f} s ({len(sets)} rounds)"
        return result

    def follow(
        self,
        targets: Callable[[int], list[PalmTarget]],
        grasp: Callable[[int], np.ndarray],
        steps: int,
        rate_hz: float,
        noise: Callable[[], np.ndarray] | None = None,
    ) -> MotionResult:
        """Track a sequence of palm targets (a replayed skill) at ``rate_hz``.

        Step 0 solves the whole-body IK with escalation from the measured state (a miss under
        ``follow.max_ik_error`` is tracked, not failed); later steps re-solve from the previous
        solution with the same joint set and a few iterations (the targets move little per
        step). Each solution's upper-body targets (plus optional ``noise()``, the generator's
        motion noise) and pelvis height are held for one step while the grasp signals follow
        ``grasp(k)``. With a collision checker, solutions are also judged by the sphere model
        (``_fresh_solve``): a tracked solution that drives a link into the world escalates.
        """
        r, rf = self.scene.robot, self.cfg.follow
        plan, joint_set = self.env.data.qpos.copy(), None
        dt = 1.0 / rate_hz
        # tracking: each solution's pelvis height within what the controller's slew rate covers
        # in a step (step 0 and an escalation are fresh solves, unbounded)
        step_z = self.loco.cfg.stand.pelvis_height_rate * dt
        tol, retry_at, blocked = self.ik.cfg.position_tolerance, 0.0, None
        clear = False  # the last tracked solution's check found nothing within _clearance
        solved_for = None  # the targets (``_target_vector``) the solution in use was solved for
        for k in range(steps):
            aims, g = targets(k), np.clip(grasp(k), 0.0, 1.0)
            carrying = bool(np.any(g > 0))
            wanted = _target_vector(aims)
            if joint_set is None:
                solved_for = wanted
                sol, hit = self._fresh_solve(plan, aims, carrying, carrying)
                # A start the IK only misses (no collision) by less than max_ik_error is tracked
                # as a later step would be: a replay's targets are the source's commanded poses,
                # which another grip or a stance a few cm off can put just out of reach.
                near = sol.missed and max(sol.position_errors.values()) <= rf.max_ik_error
                if not (sol.success or near):
                    return MotionResult(UNREACHABLE, sol.reason, details={"step": k, "tried": sol.tried})
                joint_set = sol.joint_set
                worst = max(sol.position_errors.values(), default=0.0)
                # a fresh solve already: an escalation now would find the same
                retry_at, blocked = (0.0 if worst <= tol else worst + tol), (joint_set if hit else None)
            else:
                # Targets that held still (a hold in the source) keep the solution in use: solved
                # again from it, the joints would move by under 1e-4 rad, a hundredth of the
                # motion noise. Its collision check below is still made (the world moves).
                if len(wanted) != len(solved_for) or np.max(np.abs(wanted - solved_for)) >= rf.resolve_tolerance:
                    solved_for = wanted
                    sol = self.ik.solve(plan, aims, joint_sets=[joint_set], pelvis_step=step_z,
                                        iterations=rf.iterations)  # fmt: skip
                # A tracked solution right after one with nothing within _clearance (2 cm) of the world
                # is not checked (every other step at most): a link would have to close 3 cm in
                # one step (0.75 m/s at 25 Hz) to be 1 cm deep, and the fastest closing from a
                # clear step seen in three trials of each task was 1.1 cm (box_table_to_shelf;
                # under 2 mm elsewhere). Physics still reports any contact.
                if clear:
                    hit, clear = False, False
                else:
                    hit, clear = self._check(sol.qpos, carrying)
                blocked = blocked if hit else None
                worst = max(sol.position_errors.values(), default=0.0)
                # The set that sufficed so far misses the targets (or misses by more than
                # max_ik_error), or its solution now drives a link into the world (an elbow
                # tracked up into the board above a shelf place): escalate, a fresh solve as
                # step 0's, and keep the better by ``_rank``. Waiting for max_ik_error left a
                # press 1 cm short with the arm alone, where the waist reaches it. A failed
                # escalation is retried once the miss has grown by another tolerance, or for a
                # collision once the tracking has been collision-free or the set has changed.
                if (worst > tol and worst > retry_at) or worst > rf.max_ik_error or (hit and blocked != joint_set):
                    keep = carrying and not self._floating[joint_set]
                    fresh, fresh_hit = self._fresh_solve(plan, aims, carrying, keep)
                    if self._rank(fresh, fresh_hit, keep) < self._rank(sol, hit, keep):
                        sol, hit, joint_set, solved_for = fresh, fresh_hit, fresh.joint_set, wanted
                        worst = max(sol.position_errors.values(), default=math.inf)
                    retry_at = 0.0 if worst <= tol else worst + tol
                    blocked = joint_set if hit else None
            if worst > rf.max_ik_error:
                return MotionResult(UNREACHABLE, f"step {k}: IK error {worst:.3f} m with every joint set",
                                    details={"step": k, "joint_set": joint_set})  # fmt: skip
            plan = sol.qpos
            upper = plan[r.qpos_adr][self._upper_idx]
            self.action.upper_body = upper + (noise() if noise is not None else 0.0)
            self.action.command[3] = float(plan[r.base_qpos_adr + 2])
            self.action.grasp[:] = g
            result = self._run(dt)
            if not result.ok:
                result.details = {"step": k, "joint_set": joint_set}
                return result
        return MotionResult(DONE, duration_s=steps * dt, details={"joint_set": joint_set})

    def _fresh_solve(
        self,
        qpos: np.ndarray,
        aims: list[PalmTarget],
        carrying: bool,
        keep_legs: bool = False,
    ) -> tuple[IKResult, bool]:
        """The IK's escalation from ``qpos``, and whether its solution collides with the world
        (``_collides``).

        Without a checker, the IK's own: the first set that reaches. With one, the first set
        that reaches collision-free (and, with ``keep_legs``, keeps the legs still); failing
        that the best by ``_rank``.
        """
        if self.checker is None:
            return self.ik.solve(qpos, aims), False
        best, tried = None, []
        for joint_set in self.ik.cfg.joint_sets:
            tried.append(joint_set.name)
            sol = self.ik.solve(qpos, aims, joint_sets=[joint_set.name])
            hit = self._collides(sol.qpos, carrying)
            if sol.success and not hit and not (keep_legs and joint_set.floating_base):
                sol.tried = list(tried)
                return sol, False
            if best is None or self._rank(sol, hit, keep_legs) < self._rank(*best, keep_legs):
                best = (sol, hit)
        # A reach the sphere model finds colliding stays a success (to be ranked after any
        # collision-free solution): the facade reports the contacts physics makes.
        sol, hit = best
        sol.tried = tried
        if sol.missed:
            worst = max(sol.position_errors.values())
            sol.reason = (f"unreachable: palm error {worst:.3f} m > {self.ik.cfg.position_tolerance} m "
                          f"with every joint set ({', '.join(tried)})")  # fmt: skip
        return sol, hit

    def _rank(self, sol: IKResult, hit: bool, keep_legs: bool) -> tuple[bool, bool, bool, float]:
        """Order of IK solutions to track (smallest first):

        1. postures ``follow`` can track: reached, or missed only by distance and by at most
           ``follow.max_ik_error``;
        2. collision-free before colliding: an arm that reaches a little short beats a waist
           that reaches by putting the elbow into the board above the shelf;
        3. with ``keep_legs`` (carrying, and the set in use keeps the legs still), the legs
           kept still: a set that moves them is tracked with the pelvis height free, and while
           the palms pressed a box onto a shelf the plans squatted at the controller's full
           slew rate (18 cm in 1.3 s) until the press's reaction sat the robot back onto the
           table behind it;
        4. the smaller palm error.
        """
        worst = max(sol.position_errors.values(), default=math.inf)
        usable = sol.success or (sol.missed and worst <= self.cfg.follow.max_ik_error)
        return (not usable, hit, keep_legs and self._floating[sol.joint_set], worst)

    def _collides(self, qpos: np.ndarray, carrying: bool) -> bool:
        """Whether the sphere model puts the robot in ``qpos`` deeper than
        ``follow.collision_depth`` into the world in its current state, under this facade's
        contact rule (False without a checker)."""
        return self._check(qpos, carrying)[0]

    def _check(self, qpos: np.ndarray, carrying: bool) -> tuple[bool, bool]:
        """``_collides``, and whether nothing the rule checks is within ``_clearance``."""
        if self.checker is None:
            return False, False
        self.checker.set_world(self.env.data)
        result = self.checker.check(qpos, self._carrying if carrying else self._free_hands)
        d = float(result.min_distance[0])
        return bool(result.collides[0]) and -d > self.cfg.follow.collision_depth, d >= self._clearance

    def _move_to(self, qpos: np.ndarray, settle_s: float) -> MotionResult:
        """Interpolate the upper-body targets and pelvis height to those of ``qpos``."""
        r, rc = self.scene.robot, self.cfg.reach
        start = self.action.upper_body.copy()
        goal = qpos[r.qpos_adr][self._upper_idx]
        h0, h1 = float(self.action.command[3]), float(qpos[r.base_qpos_adr + 2])
        span = float(np.max(np.abs(goal - start))) if len(goal) else 0.0
        duration = max(rc.min_duration_s, span / rc.joint_speed, abs(h1 - h0) / rc.height_speed)

        def update(t: float) -> None:
            s = min(1.0, t / duration)
            s = s * s * (3 - 2 * s)  # smoothstep: no velocity jumps at the ends
            self.action.upper_body = start + s * (goal - start)
            self.action.command[3] = h0 + s * (h1 - h0)

        return self._run(duration + settle_s, update=update)


def _target_vector(aims: list[PalmTarget]) -> np.ndarray:
    """The palm targets as one vector (positions, then rotation matrices where given)."""
    parts = [np.asarray(t.pos, float).ravel() for t in aims]
    parts += [np.asarray(t.rot, float).ravel() for t in aims if t.rot is not None]
    return np.concatenate(parts) if parts else np.zeros(0)


def _side(site: str) -> str:
    return "left" if site.startswith("left") else "right"


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
