"""CoM plan seeded from a given CoM state: placo's LIPM QP over the next few supports.

placo's ``WalkPatternGenerator.replan`` restarts the LIPM from the *planned* CoM state of the
old trajectory (``plan`` takes a position only, at rest), so after a push the CoM reference
does not contain the push: the stiff CoM task pulls the body back toward a plan it cannot
reach with the CoP inside the stance foot and the DCM error grows step after step. This module
solves the same LIPM problem as placo's ``plan_com`` (jerk-controlled LIPM per support, ZMP in
the support polygon, ZMP pulled to the support centre) with the initial state given by the
caller (the measured CoM), over the first ``n_supports`` supports only, and ends it softly
on the walk it returns to (the placo trajectory planned over the same supports, or after a
footstep correction the plan from before it moved by the correction; the CoP stays in the feet,
so a push the footsteps did not absorb remains in the plan rather than in an unreachable CoP).
It is cheap (a few LIPM timesteps: ~0.5 ms) and its CoM reference joins that walk at the horizon.
"""

from __future__ import annotations

import bisect

import numpy as np


class CoMPlan:
    """LIPM CoM trajectory from a given state over the next supports of a placo trajectory.

    Args:
        wpg: placo ``WalkPatternGenerator`` (support durations and timesteps).
        params: its ``HumanoidParameters`` (ZMP margin, CoM height).
        traj: placo trajectory: its supports and their times; the plan ends on it.
        t: start time (s), the replan time.
        pos, vel, acc: initial horizontal CoM state (world, m, m/s, m/s^2).
        n_supports: supports covered (the rest of the walk follows ``traj``).
        end_weight: weight of the soft end-state constraint (ZMP tracking weighs 1).
        target: time -> (position, velocity, acceleration) the plan ends on; default ``traj``'s CoM.
    """

    def __init__(self, wpg, params, traj, t, pos, vel, acc, n_supports: int, end_weight: float, target=None):
        import placo

        self.omega = float(np.sqrt(9.81 / params.walk_com_height))
        w2 = self.omega**2
        problem = placo.Problem()
        lipms, self.starts, self.ends = [], [], []
        start = t
        for k in range(n_supports):
            if start >= traj.t_end - 1e-6:
                break
            probe = start + 1e-6  # the part that begins here (parts are found by time)
            support = traj.get_support(probe)
            end = float(traj.get_part_t_end(probe))
            # placo's LIPM resolution for this kind of support, over what is left of it
            dt = wpg.support_default_duration(support) / wpg.support_default_timesteps(support)
            steps = max(1, round((end - start) / dt))
            if k == 0:
                lipm = placo.LIPM(problem, (end - start) / steps, steps, start, pos, vel, acc)
            else:
                lipm = placo.LIPM.build_LIPM_from_previous(problem, (end - start) / steps, steps, start, lipms[-1])
            polygon = support.support_polygon()
            centre = np.asarray(support.frame())[:2, 3]
            for i in range(1, steps + 1):
                zmp = lipm.zmp(i, w2)
                problem.add_constraint(placo.PolygonConstraint.in_polygon_xy(zmp, polygon, params.zmp_margin))
                problem.add_constraint(zmp == centre).configure("soft", 1.0)
            lipms.append(lipm)
            self.starts.append(start)
            self.ends.append(end)
            start = end
        self.t_end = start
        last = lipms[-1]
        n = last.timesteps
        # join the walk it returns to (position, velocity, acceleration) where the horizon ends
        if target is None:
            targets = (traj.get_p_world_CoM(start), traj.get_v_world_CoM(start), traj.get_a_world_CoM(start))
        else:
            targets = target(start)
        for expr, target in zip((last.pos(n), last.vel(n), last.acc(n)), targets, strict=True):
            problem.add_constraint(expr == np.asarray(target)[:2]).configure("soft", end_weight)
        problem.solve()  # raises when infeasible: the caller keeps placo's plan
        self.parts = [lipm.get_trajectory() for lipm in lipms]

    def covers(self, t: float) -> bool:
        return t < self.t_end

    def _part(self, t: float):
        return self.parts[min(len(self.parts) - 1, max(0, bisect.bisect_right(self.starts, t) - 1))]

    def pos(self, t: float) -> np.ndarray:
        return np.asarray(self._part(t).pos(t))

    def vel(self, t: float) -> np.ndarray:
        return np.asarray(self._part(t).vel(t))

    def acc(self, t: float) -> np.ndarray:
        return np.asarray(self._part(t).acc(t))

    def dcm(self, t: float) -> np.ndarray:
        return self.pos(t) + self.vel(t) / self.omega

    def zmp(self, t: float) -> np.ndarray:
        return self.pos(t) - self.acc(t) / self.omega**2
