"""The controller facade: what later stages drive the robot through.

Give it a base goal (``walk_to``), palm targets (``reach``), or a full hybrid action
(``act``); it steps MuJoCo physics through the lower-body controller (which also computes the
upper body's torques from its joint targets) and the palm adhesion actuators, and reports a
``MotionResult``: done, fell, collided, timeout or unreachable, with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from pipeline.control.facade import tracking
from pipeline.control.facade.config import ControllerConfig
from pipeline.control.facade.contacts import ContactRule
from pipeline.control.facade.result import MotionResult
from pipeline.control.ik.solver import PalmTarget, WholeBodyIK
from pipeline.control.locomotion import LocomotionController
from pipeline.control.status import COLLIDED, DONE, FELL, TIMEOUT, UNREACHABLE
from pipeline.robot.action import ACTION_DIM, UPPER_BODY_JOINTS, HybridAction
from pipeline.sim.env import SimEnv
from pipeline.spatial import quat_yaw


class WholeBodyController:
    """Drives one ``SimEnv`` with the hybrid action interface.

    Args:
        env: the environment (already reset).
        cfg: the facade's settings and what it drives (``ControllerConfig.of(root)``).
        checker: optional world-only ``CollisionChecker`` of the scene: ``follow`` then prefers
            IK solutions its sphere model finds free of the contacts this facade reports.
    """

    def __init__(self, env: SimEnv, cfg: ControllerConfig, checker=None):
        self.env, self.scene, self.cfg = env, env.scene, cfg
        self.substeps = max(1, cfg.physics_hz // cfg.control_hz)
        self.control_dt = self.substeps / cfg.physics_hz
        self.loco = LocomotionController(self.scene, cfg.locomotion, cfg.robot, cfg.control_hz)
        self._ik_args = (self.scene, cfg.ik, cfg.robot)
        self._ik: WholeBodyIK | None = None
        r = self.scene.robot
        self.upper_idx = np.array([r.joint_names.index(j) for j in UPPER_BODY_JOINTS])
        self.contacts = ContactRule(self.scene, cfg.facade)
        self.checker = checker
        self.judge = tracking.SolutionJudge(lambda: self.ik, env, cfg.ik, cfg.facade.follow, checker, self.contacts)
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
            upper_body=d.qpos[r.qpos_adr][self.upper_idx].copy(),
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
        bad = self.contacts.unexpected(env.data, self.action.grasp)
        if bad:
            return MotionResult(COLLIDED, bad)
        return None

    def advance(
        self,
        duration_s: float,
        until: Callable[[], bool] | None = None,
        update: Callable[[float], None] | None = None,
    ) -> MotionResult:
        """Run control ticks for ``duration_s``, calling ``update(t)`` before each, until
        ``until()`` holds (then done; a timeout if it never does) or a tick ends the motion."""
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
        return self.advance(duration_s)

    def stand(self, duration_s: float) -> MotionResult:
        self.action.command[:3] = 0.0
        return self.advance(duration_s)

    def walk_to(
        self,
        x: float,
        y: float,
        yaw: float,
        timeout_s: float,
        *,
        max_speed: list[float] | None = None,
        tolerance: float | None = None,
        yaw_tolerance_deg: float | None = None,
    ) -> MotionResult:
        """Walk until the pelvis is at (x, y) with heading ``yaw`` (world), then settle.

        ``max_speed`` (vx, vy, yaw rate caps), ``tolerance`` (m) and ``yaw_tolerance_deg``
        override ``walk_to``'s settings for this walk.
        """
        w = self.cfg.facade.walk_to
        vmax = np.asarray(w.max_speed if max_speed is None else max_speed, float)
        self.action.command[3] = w.pelvis_height  # knees bent: the gait needs the travel

        # These run every control tick of a walk: plain float arithmetic on the pelvis pose (the
        # same operations as on numpy scalars, so the same commands) at a fifth of the cost.
        vx, vy, vyaw = (float(v) for v in vmax)
        tol = w.position_tolerance if tolerance is None else tolerance
        tol_yaw = math.radians(w.yaw_tolerance_deg if yaw_tolerance_deg is None else yaw_tolerance_deg)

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

        result = self.advance(timeout_s, until=settled, update=update)
        self.action.command[:3] = 0.0
        if result.ok:
            settle = self.advance(w.settle_s)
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
        r, rc = self.scene.robot, self.cfg.facade.reach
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
        (``SolutionJudge.fresh_solve``): a tracked solution that drives a link into the world escalates.
        """
        return tracking.follow(self, self.judge, targets, grasp, steps, rate_hz, noise)

    def _move_to(self, qpos: np.ndarray, settle_s: float) -> MotionResult:
        """Interpolate the upper-body targets and pelvis height to those of ``qpos``."""
        r, rc = self.scene.robot, self.cfg.facade.reach
        start = self.action.upper_body.copy()
        goal = qpos[r.qpos_adr][self.upper_idx]
        h0, h1 = float(self.action.command[3]), float(qpos[r.base_qpos_adr + 2])
        span = float(np.max(np.abs(goal - start))) if len(goal) else 0.0
        duration = max(rc.min_duration_s, span / rc.joint_speed, abs(h1 - h0) / rc.height_speed)

        def update(t: float) -> None:
            s = min(1.0, t / duration)
            s = s * s * (3 - 2 * s)  # smoothstep: no velocity jumps at the ends
            self.action.upper_body = start + s * (goal - start)
            self.action.command[3] = h0 + s * (h1 - h0)

        return self.advance(duration + settle_s, update=update)


def _side(site: str) -> str:
    return "left" if site.startswith("left") else "right"


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
