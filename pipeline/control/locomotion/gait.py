"""Gait: placo's WalkPatternGenerator behind a velocity command, replanned incrementally.

A walk is planned ``planned_steps`` footsteps ahead from the current feet and CoM, then
replanned in single support from the running trajectory (placo keeps the CoM state and the
swing foot continuous). Replanning is the expensive part (a LIPM QP over the whole horizon,
about 5 ms for 8 steps), so it runs at most every ``replan_period_s`` and only when it can
change something: the command changed, the DCM error asks for a footstep correction, or the
horizon has shrunk by a step.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

from pipeline.control.locomotion.com_plan import CoMPlan
from pipeline.control.locomotion.config import GaitConfig

SIDES = ("left", "right")


@dataclass
class GaitSample:
    """Planned references at one instant."""

    feet: dict[str, np.ndarray]  # side -> 4x4 world pose
    feet_vel: dict[str, np.ndarray]  # side -> linear velocity (world)
    support: dict[str, bool]  # side -> in contact
    com: np.ndarray  # planned CoM position (world; z = LIPM height)
    com_vel: np.ndarray
    com_acc: np.ndarray  # planned CoM acceleration fed forward to the CoM task (its lateral part)
    dcm: np.ndarray  # planned DCM (x, y)
    yaw: float  # planned trunk yaw


def make_parameters(cfg: GaitConfig, foot_length: float, foot_width: float):
    import placo

    p = placo.HumanoidParameters()
    p.single_support_duration = cfg.single_support_s
    p.single_support_timesteps = cfg.single_support_timesteps
    p.double_support_ratio = cfg.double_support_ratio
    p.startend_double_support_ratio = cfg.startend_double_support_ratio
    p.walk_com_height = cfg.com_height
    p.walk_foot_height = cfg.foot_height
    p.walk_foot_rise_ratio = cfg.foot_rise_ratio
    p.feet_spacing = cfg.feet_spacing
    p.zmp_margin = cfg.zmp_margin
    p.foot_length, p.foot_width = foot_length, foot_width
    p.walk_max_dx_forward = cfg.max_step_forward
    p.walk_max_dx_backward = cfg.max_step_backward
    p.walk_max_dy = cfg.max_step_lateral
    p.walk_max_dtheta = cfg.max_step_yaw
    return p


class GaitPlanner:
    """Footsteps and CoM trajectory for a per-step displacement ``(dx, dy, dyaw)``.

    Args:
        robot: the placo robot (only its model; plans take the CoM explicitly).
        cfg: gait parameters.
        foot_length, foot_width: support rectangle the ZMP must stay in (m).
    """

    def __init__(self, robot, cfg: GaitConfig, foot_length: float, foot_width: float):
        import placo

        self._placo = placo
        self.cfg = cfg
        self.params = make_parameters(cfg, foot_length, foot_width)
        self.wpg = placo.WalkPatternGenerator(robot, self.params)
        self.footsteps = placo.FootstepsPlannerRepetitive(self.params)
        self.omega = float(np.sqrt(9.81 / cfg.com_height))
        self.step_period = self.params.single_support_duration + self.params.double_support_duration()
        self.trajectory = None
        self.step = np.zeros(3)
        self.stopping = False
        self._last_replan = -np.inf
        self._planned_for = None  # (step, stopping) the trajectory was last planned with
        self.replans = 0
        # CoM reference re-solved from a given (measured) state; None: placo's CoM plan
        self.com_plan: CoMPlan | None = None
        # (placo trajectory planned before the push corrections, their sum (world xy)): that
        # plan moved by the corrections is the walk on the corrected footsteps, which placo's
        # own replans (from its unpushed CoM) only join over several steps; None: placo's plan
        self.anchor = None

    @property
    def active(self) -> bool:
        return self.trajectory is not None

    def start(self, t: float, T_left: np.ndarray, T_right: np.ndarray, com: np.ndarray, step) -> None:
        """Plan a walk from double support with the feet where they are."""
        placo = self._placo
        self.step, self.stopping = np.asarray(step, dtype=float), False
        self.footsteps.configure(*self.step, self.cfg.planned_steps)
        # Lead with the foot on the side of the motion (left for +y or a left turn).
        lead_left = self.step[1] > 1e-6 or (abs(self.step[1]) <= 1e-6 and self.step[2] >= 0.0)
        side = placo.HumanoidRobot_Side.left if lead_left else placo.HumanoidRobot_Side.right
        left, right = placo.flatten_on_floor(T_left), placo.flatten_on_floor(T_right)
        steps = self.footsteps.plan(side, left, right)
        supports = placo.FootstepsPlanner.make_supports(steps, t, True, self.params.has_double_support(), True)
        self.trajectory = self.wpg.plan(supports, np.asarray(com, dtype=float), t)
        self.com_plan = None
        self.anchor = None
        self._last_replan, self._planned_for = t, (tuple(self.step), False)
        self.replans += 1

    def command(self, step, stop: bool) -> None:
        """New per-step displacement; ``stop`` asks for a few steps that end feet together."""
        self.step, self.stopping = np.asarray(step, dtype=float), bool(stop)

    def finished(self, t: float) -> bool:
        return self.trajectory is None or t >= self.trajectory.t_end

    def update(self, t: float, dcm_offset: np.ndarray | None = None, com_state=None) -> bool:
        """Replan if it is allowed and useful now. Returns True when it replanned.

        Args:
            t: controller time.
            dcm_offset: world (x, y) offset to add to the next landing footstep (push recovery).
            com_state: ``(pos, vel)`` of the CoM (world xy) to replan the CoM from (the measured
                state after a push); ``None`` continues the current CoM reference.
        """
        traj = self.trajectory
        if traj is None or t - self._last_replan < self.cfg.replan_period_s:
            return False
        if not self.wpg.can_replan_supports(traj, t):
            return False
        wanted = (tuple(self.step), self.stopping)
        planned_step, planned_stop = self._planned_for
        same = planned_stop == self.stopping and np.allclose(planned_step, self.step, atol=self.cfg.step_tolerance)
        horizon_short = traj.t_end - t < (self.cfg.planned_steps - 1) * self.step_period
        if same and dcm_offset is None and not (horizon_short and not self.stopping):
            return False
        n_steps = self.cfg.stop_steps if self.stopping else self.cfg.planned_steps
        step = np.zeros(3) if self.stopping else self.step
        self.footsteps.configure(*step, n_steps)
        supports = self.wpg.replan_supports(self.footsteps, traj, t, self._last_replan)
        if dcm_offset is not None:
            _shift_future_footsteps(supports, dcm_offset)
        seed = None
        if com_state is not None:
            seed = (np.asarray(com_state[0])[:2], np.asarray(com_state[1])[:2], self.com_acc(t))
        elif self.recovering(t):
            # placo replans from its own CoM plan, which is not the reference while recovering
            seed = (self.com_plan.pos(t), self.com_plan.vel(t), self.com_plan.acc(t))
        new = self._replan(supports, traj, t)
        if (new is None or not new.replan_success) and dcm_offset is not None:
            # a large footstep shift can make placo's hard ZMP-in-support constraints infeasible
            # from its planned CoM state; its soft variant (weight 1000) still plans it
            self.wpg.soft = True
            new = self._replan(supports, traj, t)
            self.wpg.soft = False
        if new is None:  # placo raised: the plan it has stays, replanning is tried again later
            self._last_replan = t
            return False
        self.trajectory = new
        if not new.replan_success:
            # placo could not plan its CoM and returned the old trajectory, trimmed: the old
            # supports (and the CoM plan made for them) stay
            self._last_replan = t
            return False
        if dcm_offset is not None:
            anchor, shift = self.anchor or (traj, np.zeros(2))
            self.anchor = (anchor, shift + np.asarray(dcm_offset, dtype=float))
        elif not same:
            self.anchor = None  # a new command: placo's plan is the walk wanted
        self.com_plan = None
        if seed is not None and self.cfg.com_supports > 0:
            with contextlib.suppress(RuntimeError):  # infeasible from this state: placo's CoM plan
                self.com_plan = self._com_plan(t, *seed)
        self._last_replan, self._planned_for = t, wanted
        self.replans += 1
        return True

    def _replan(self, supports, traj, t: float):
        """placo's replan, or None where it raises: its trunk-yaw spline rejects a replan
        whose supports start before its last knot (seen once in 20 push_shelf_forward trials:
        "Trying to add a point in a cublic spline before a previous one"), which used to end the
        whole generation run."""
        try:
            return self.wpg.replan(supports, traj, t)
        except RuntimeError:
            return None

    def sample(self, t: float) -> GaitSample:
        placo, traj = self._placo, self.trajectory
        feet, vel, support = {}, {}, {}
        both = traj.support_is_both(t)
        stance = None if both else traj.support_side(t)
        for side in SIDES:
            s = placo.HumanoidRobot_Side.left if side == "left" else placo.HumanoidRobot_Side.right
            feet[side] = traj.get_T_world_left(t) if side == "left" else traj.get_T_world_right(t)
            support[side] = bool(both or stance == s)
            # placo's foot velocity is only defined for a swinging foot
            vel[side] = np.zeros(3) if support[side] else np.asarray(traj.get_v_world_foot(s, t))
        R = traj.get_R_world_trunk(t)
        com = np.asarray(traj.get_p_world_CoM(t))
        com_vel = np.asarray(traj.get_v_world_CoM(t))
        acc = np.asarray(traj.get_a_world_CoM(t))[:2]
        if self._own(t):
            com[:2], com_vel[:2], acc = self.com_plan.pos(t), self.com_plan.vel(t), self.com_plan.acc(t)
        # Fed forward sideways, and only in slow walks: it halves the lateral DCM lag (push
        # recovery needs that), but at 0.4 m/s it drives a growing pelvis-yaw oscillation.
        com_acc = np.zeros(3)
        if abs(self.step[0]) <= self.cfg.com_feedforward_max_speed * self.step_period:
            yaw = float(np.arctan2(R[1, 0], R[0, 0]))
            lateral = np.array([-np.sin(yaw), np.cos(yaw)])
            com_acc[:2] = lateral * float(lateral @ acc)
        return GaitSample(
            feet=feet,
            feet_vel=vel,
            support=support,
            com=com,
            com_vel=com_vel,
            com_acc=com_acc,
            dcm=com[:2] + com_vel[:2] / self.omega,
            yaw=float(np.arctan2(R[1, 0], R[0, 0])),
        )

    def _com_plan(self, t, pos, vel, acc) -> CoMPlan:
        cfg = self.cfg
        return CoMPlan(
            self.wpg, self.params, self.trajectory, t, pos, vel, acc, cfg.com_supports, cfg.com_end_weight, self.target
        )

    def extend_com_plan(self, t: float) -> None:
        """While recovering, re-solve the CoM plan from itself before its horizon runs out: a
        plan that has not joined placo's would otherwise hand over with a jump."""
        plan = self.com_plan
        if plan is None or plan.t_end - t > self.step_period or not self.recovering(t):
            return
        with contextlib.suppress(RuntimeError):  # infeasible: keep the plan it has
            self.com_plan = self._com_plan(t, plan.pos(t), plan.vel(t), plan.acc(t))

    def rebase(self, t: float) -> None:
        """Drop the anchor once placo's plan has joined it, or before the stop that ends the
        anchor's own horizon comes within reach of the CoM plan (its horizon plus two steps)."""
        if self.anchor is None:
            return
        anchor, shift = self.anchor
        if anchor.t_end - t < (self.cfg.com_supports // 2 + 2) * self.step_period:
            self.anchor = None
            return
        traj, w = self.trajectory, self.omega
        apart = np.asarray(traj.get_p_world_DCM(t, w)) - np.asarray(anchor.get_p_world_DCM(t, w)) - shift
        if np.linalg.norm(apart) < self.cfg.com_join_tolerance:
            self.anchor = None

    def anchored_dcm(self, t: float):
        """The DCM of the walk on the corrected footsteps as a function of time, frozen now (the
        anchor dropped first if placo's plan has joined it)."""
        self.rebase(t)
        traj, shift = (self.trajectory, np.zeros(2)) if self.anchor is None else self.anchor
        w = self.omega
        return lambda s: np.asarray(traj.get_p_world_DCM(s, w)) + shift

    def target(self, t: float):
        """Planned CoM state (xy position, velocity, acceleration) the walk returns to at ``t``:
        the anchor moved by the corrections, or placo's plan."""
        traj, shift = (self.trajectory, np.zeros(2)) if self.anchor is None else self.anchor
        return (
            np.asarray(traj.get_p_world_CoM(t))[:2] + shift,
            np.asarray(traj.get_v_world_CoM(t))[:2],
            np.asarray(traj.get_a_world_CoM(t))[:2],
        )

    def _own(self, t: float) -> bool:
        return self.com_plan is not None and self.com_plan.covers(t)

    def recovering(self, t: float) -> bool:
        """Whether the CoM reference is a plan from a measured state that has not yet joined
        placo's (a push is being recovered)."""
        if not self._own(t):
            return False
        traj, plan = self.trajectory, self.com_plan
        dp = np.linalg.norm(plan.pos(t) - np.asarray(traj.get_p_world_CoM(t))[:2])
        dv = np.linalg.norm(plan.vel(t) - np.asarray(traj.get_v_world_CoM(t))[:2])
        return dp + dv / self.omega > self.cfg.com_join_tolerance

    def dcm_reference(self, t: float):
        """The DCM plan the CoM follows from ``t`` on, as a function of time: the plan from the
        measured state while it covers, then placo's trajectory (as they are now)."""
        traj, plan, w = self.trajectory, self.com_plan if self._own(t) else None, self.omega

        def dcm(s: float) -> np.ndarray:
            if plan is not None and plan.covers(s):
                return plan.dcm(s)
            return np.asarray(traj.get_p_world_DCM(s, w))

        return dcm

    def settled(self, t: float) -> bool:
        """Whether the CoM reference is on the walk it returns to (no push being recovered)."""
        if not self._own(t):
            return self.anchor is None
        pos, vel, _ = self.target(t)
        plan = self.com_plan
        dp = np.linalg.norm(plan.pos(t) - pos) + np.linalg.norm(plan.vel(t) - vel) / self.omega
        return dp <= self.cfg.com_join_tolerance

    def com_acc(self, t: float) -> np.ndarray:
        if self._own(t):
            return self.com_plan.acc(t)
        return np.asarray(self.trajectory.get_a_world_CoM(t))[:2]

    def dcm(self, t: float) -> np.ndarray:
        """Planned DCM (world xy)."""
        if self._own(t):
            return self.com_plan.dcm(t)
        return np.asarray(self.trajectory.get_p_world_DCM(t, self.omega))

    def zmp(self, t: float) -> np.ndarray:
        """Planned ZMP (world xy)."""
        if self._own(t):
            return self.com_plan.zmp(t)
        return np.asarray(self.trajectory.get_p_world_ZMP(t, self.omega))

    def next_landing_time(self, t: float) -> float:
        return float(self.trajectory.get_part_t_end(t))


def _shift_future_footsteps(supports, offset: np.ndarray) -> None:
    """Move every footstep after the current stance by ``offset`` (x, y): the landing foot goes
    where the DCM is heading and the rest of the walk follows from there."""
    stance = supports[0]
    stance_frames = {(str(f.side), tuple(np.round(f.frame[:2, 3], 6))) for f in stance.footsteps}
    # index, never slice: a slice of placo's Supports is a copy and edits to it are lost
    for i in range(1, len(supports)):
        for footstep in supports[i].footsteps:
            key = (str(footstep.side), tuple(np.round(footstep.frame[:2, 3], 6)))
            if key in stance_frames:
                continue  # the stance foot itself stays where it is
            x, y = footstep.frame[:2, 3]
            footstep.set_frame_xy(float(x + offset[0]), float(y + offset[1]))
