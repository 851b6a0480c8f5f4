"""The facade's tracking of a palm-target sequence (``follow``, a replayed skill) and how it
picks the IK solution it tracks: escalating fresh solves, judged with an optional world-only
collision checker under the facade's contact rule (``contacts``), ranked by ``rank``."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from pipeline.control.facade.config import FollowConfig
from pipeline.control.facade.contacts import ContactRule
from pipeline.control.facade.result import MotionResult
from pipeline.control.ik.config import IKConfig
from pipeline.control.ik.solver import IKResult, PalmTarget, WholeBodyIK
from pipeline.control.status import DONE, UNREACHABLE
from pipeline.sim.env import SimEnv


class SolutionJudge:
    """IK solutions for ``follow``: fresh solves with escalation, their collision check and
    their ranking.

    Args:
        ik: the facade's whole-body IK (a callable: it is built on first use).
        env: the environment (the checker takes the world's state from it).
        ik_cfg: ``conf/control/ik`` (the joint sets, in escalation order).
        cfg: ``conf/control/facade/follow``.
        checker: optional world-only ``CollisionChecker`` of the scene.
        rule: the facade's contact rule (what the checker reports as a collision).
    """

    def __init__(
        self,
        ik: Callable[[], WholeBodyIK],
        env: SimEnv,
        ik_cfg: IKConfig,
        cfg: FollowConfig,
        checker=None,
        rule: ContactRule | None = None,
    ):
        self._ik, self.env, self.cfg, self.checker = ik, env, cfg, checker
        self.floating = {s.name: s.floating_base for s in ik_cfg.joint_sets}
        if checker is not None:
            self._free_hands, self._carrying = rule.checker_rules(checker)
            # A tracked IK solution at least this far (m) from the world clears the next step's
            # check too (``follow``): the checker resolves distances up to two grid cells beyond
            # its largest sphere (2 cm with control.collision.grid_resolution 0.01), the most it
            # can see for every link.
            self.clearance = 2.0 * checker.cfg.grid_resolution

    @property
    def ik(self) -> WholeBodyIK:
        return self._ik()

    def fresh_solve(
        self,
        qpos: np.ndarray,
        aims: list[PalmTarget],
        carrying: bool,
        keep_legs: bool = False,
    ) -> tuple[IKResult, bool]:
        """The IK's escalation from ``qpos``, and whether its solution collides with the world
        (``collides``).

        Without a checker, the IK's own: the first set that reaches. With one, the first set
        that reaches collision-free (and, with ``keep_legs``, keeps the legs still); failing
        that the best by ``rank``.
        """
        if self.checker is None:
            return self.ik.solve(qpos, aims), False
        best, tried = None, []
        for joint_set in self.ik.cfg.joint_sets:
            tried.append(joint_set.name)
            sol = self.ik.solve(qpos, aims, joint_sets=[joint_set.name])
            hit = self.collides(sol.qpos, carrying)
            if sol.success and not hit and not (keep_legs and joint_set.floating_base):
                sol.tried = list(tried)
                return sol, False
            if best is None or self.rank(sol, hit, keep_legs) < self.rank(*best, keep_legs):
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

    def rank(self, sol: IKResult, hit: bool, keep_legs: bool) -> tuple[bool, bool, bool, float]:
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
        usable = sol.success or (sol.missed and worst <= self.cfg.max_ik_error)
        return (not usable, hit, keep_legs and self.floating[sol.joint_set], worst)

    def collides(self, qpos: np.ndarray, carrying: bool) -> bool:
        """Whether the sphere model puts the robot in ``qpos`` deeper than
        ``follow.collision_depth`` into the world in its current state, under the facade's
        contact rule (False without a checker)."""
        return self.check(qpos, carrying)[0]

    def check(self, qpos: np.ndarray, carrying: bool) -> tuple[bool, bool]:
        """``collides``, and whether nothing the rule checks is within ``clearance``."""
        if self.checker is None:
            return False, False
        self.checker.set_world(self.env.data)
        result = self.checker.check(qpos, self._carrying if carrying else self._free_hands)
        d = float(result.min_distance[0])
        return bool(result.collides[0]) and -d > self.cfg.collision_depth, d >= self.clearance


def follow(
    c,
    judge: SolutionJudge,
    targets: Callable[[int], list[PalmTarget]],
    grasp: Callable[[int], np.ndarray],
    steps: int,
    rate_hz: float,
    noise: Callable[[], np.ndarray] | None = None,
) -> MotionResult:
    """Track a sequence of palm targets with the facade ``c`` (``WholeBodyController.follow``,
    which documents it), its solutions picked by ``judge``."""
    r, rf = c.scene.robot, judge.cfg
    plan, joint_set = c.env.data.qpos.copy(), None
    dt = 1.0 / rate_hz
    # tracking: each solution's pelvis height within what the controller's slew rate covers
    # in a step (step 0 and an escalation are fresh solves, unbounded)
    step_z = c.loco.cfg.stand.pelvis_height_rate * dt
    tol, retry_at, blocked = c.ik.cfg.position_tolerance, 0.0, None
    clear = False  # the last tracked solution's check found nothing within judge.clearance
    solved_for = None  # the targets (``_target_vector``) the solution in use was solved for
    for k in range(steps):
        aims, g = targets(k), np.clip(grasp(k), 0.0, 1.0)
        carrying = bool(np.any(g > 0))
        wanted = _target_vector(aims)
        if joint_set is None:
            solved_for = wanted
            sol, hit = judge.fresh_solve(plan, aims, carrying, carrying)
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
                sol = c.ik.solve(plan, aims, joint_sets=[joint_set], pelvis_step=step_z,
                                 iterations=rf.iterations)  # fmt: skip
            # A tracked solution right after one with nothing within clearance (2 cm) of the world
            # is not checked (every other step at most): a link would have to close 3 cm in
            # one step (0.75 m/s at 25 Hz) to be 1 cm deep, and the fastest closing from a
            # clear step seen in three trials of each task was 1.1 cm (box_table_to_shelf;
            # under 2 mm elsewhere). Physics still reports any contact.
            if clear:
                hit, clear = False, False
            else:
                hit, clear = judge.check(sol.qpos, carrying)
            blocked = blocked if hit else None
            worst = max(sol.position_errors.values(), default=0.0)
            # The set that sufficed so far misses the targets (or misses by more than
            # max_ik_error), or its solution now drives a link into the world (an elbow
            # tracked up into the board above a shelf place): escalate, a fresh solve as
            # step 0's, and keep the better by ``rank``. Waiting for max_ik_error left a
            # press 1 cm short with the arm alone, where the waist reaches it. A failed
            # escalation is retried once the miss has grown by another tolerance, or for a
            # collision once the tracking has been collision-free or the set has changed.
            if (worst > tol and worst > retry_at) or worst > rf.max_ik_error or (hit and blocked != joint_set):
                keep = carrying and not judge.floating[joint_set]
                fresh, fresh_hit = judge.fresh_solve(plan, aims, carrying, keep)
                if judge.rank(fresh, fresh_hit, keep) < judge.rank(sol, hit, keep):
                    sol, hit, joint_set, solved_for = fresh, fresh_hit, fresh.joint_set, wanted
                    worst = max(sol.position_errors.values(), default=math.inf)
                retry_at = 0.0 if worst <= tol else worst + tol
                blocked = joint_set if hit else None
        if worst > rf.max_ik_error:
            return MotionResult(UNREACHABLE, f"step {k}: IK error {worst:.3f} m with every joint set",
                                details={"step": k, "joint_set": joint_set})  # fmt: skip
        plan = sol.qpos
        upper = plan[r.qpos_adr][c.upper_idx]
        c.action.upper_body = upper + (noise() if noise is not None else 0.0)
        c.action.command[3] = float(plan[r.base_qpos_adr + 2])
        c.action.grasp[:] = g
        result = c.advance(dt)
        if not result.ok:
            result.details = {"step": k, "joint_set": joint_set}
            return result
    return MotionResult(DONE, duration_s=steps * dt, details={"joint_set": joint_set})


def _target_vector(aims: list[PalmTarget]) -> np.ndarray:
    """The palm targets as one vector (positions, then rotation matrices where given)."""
    parts = [np.asarray(t.pos, float).ravel() for t in aims]
    parts += [np.asarray(t.rot, float).ravel() for t in aims if t.rot is not None]
    return np.concatenate(parts) if parts else np.zeros(0)
