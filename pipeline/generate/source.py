"""What a trial takes from the source demonstration's recorded streams, beyond the adapted palm
poses: where a skill really starts when the source was still walking, the source's transfer
walk (its speed caps and turn) before a skill, its palm motion after the last skill (the tail),
its grasp signals along a replayed segment and the tilt it left an object at after a release."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence

import mujoco
import numpy as np

from pipeline.artifacts.episode import Stream
from pipeline.generate.adapt import SkillPlan
from pipeline.sim.env import SimEnv
from pipeline.spatial import mat_yaw, mj_id, quat_yaw, site_side

# A transfer walk (the source walked holding an object) is capped at the source walk's own
# command magnitudes, but at least this share of the facade's caps in each component, so that
# a correction the source never needed (a sideways step, a turn) stays possible.
SOURCE_SPEED_FLOOR = 0.25
# The source's palm motion after the last skill (a retreat after a release) is replayed up to
# its last sample faster than this (m/s); the standing still after it is the settle's.
TAIL_SPEED = 0.02
# A released object is at rest once it turns less than this in this long (its settled tilt).
REST_TURN_DEG = 0.2
REST_WINDOW_S = 0.2


class SourceReplay:
    """The source demonstration's streams, read for one task's trials.

    Args:
        env: The task's environment (its model and robot; its state is never read).
        action: The source's ``/action`` stream: the walk command in columns -6:-3 (vx, vy,
            yaw rate) and the grasp signals in the last two.
        qpos: The source's ``/state/qpos`` stream, one row per state frame, or None (an
            episode recorded without states: the methods that need it change nothing).
        state_hz: The rate of the source's state frames (the skills' ``frames``).
        max_speed: The facade's walk speed caps [vx, vy, yaw rate].
    """

    def __init__(self, env: SimEnv, action: Stream, qpos: Stream | None, state_hz: float, max_speed: Sequence[float]):
        self.env, self.action, self.qpos, self.state_hz = env, action, qpos, state_hz
        self.max_speed = max_speed

    def after_walk(self, plan: SkillPlan) -> SkillPlan:
        """``plan`` from where the source stopped walking, when its segment starts while the
        source still walks (the end of a carry's turn: the annotation starts the place where
        the palms start moving in the target's frame). The replay stands still, so the walk's
        rest is the walk to the stance: the stance is the source's pelvis at the walk's last
        command, in the object's frame at the segment's start (the frame of ``poses``), and the
        replay starts there. Unchanged without the source's states."""
        a, src = self.action, self.qpos
        if src is None:
            return plan
        t0, t1 = plan.frames[0] / self.state_hz, plan.frames[1] / self.state_hz
        walking = (a.t >= t0) & (a.t <= t1) & np.any(np.abs(a.data[:, -6:-3]) > 1e-6, axis=1)
        if not walking.any():
            return plan
        last = min(round(float(a.t[np.flatnonzero(walking)[-1]]) * self.state_hz), plan.frames[1] - 1)
        k = last - plan.frames[0]
        if k <= 0:
            return plan
        m = self.env.model
        d = mujoco.MjData(m)  # a scratch state: the trial's own is left alone
        body = mj_id(m, "body", plan.object)
        d.qpos[:] = src.data[plan.frames[0]]
        mujoco.mj_kinematics(m, d)
        p_o, r_o = d.xpos[body].copy(), d.xmat[body].reshape(3, 3).copy()
        base = self.env.scene.robot.base_qpos_adr
        q = src.data[last]
        yaw_o = mat_yaw(r_o)
        c, s = math.cos(-yaw_o), math.sin(-yaw_o)
        dx, dy = q[base] - p_o[0], q[base + 1] - p_o[1]
        yaw_p = quat_yaw(q[base + 3 : base + 7])
        stance = np.array([c * dx - s * dy, s * dx + c * dy, (yaw_p - yaw_o + math.pi) % (2 * math.pi) - math.pi])
        return dataclasses.replace(
            plan,
            stance=stance,
            poses={ee: p[k:] for ee, p in plan.poses.items()},
            frames=(last, plan.frames[1]),
            measured={ee: p[k:] for ee, p in plan.measured.items()} if plan.measured else None,
        )

    def walk_speed(self, plan: SkillPlan, plans: Iterable[SkillPlan]) -> list[float] | None:
        """Speed caps [vx, vy, yaw rate] for the walk to ``plan``'s stance when the source made
        that walk holding an object (a carry, a push: part of the skill, HumanoidMimicGen's
        transfer), else None (the facade's caps). The walk is the source's between the end of
        the skill before ``plan`` (among ``plans``, the task's skills) and ``plan``'s start;
        the caps are its largest commands."""
        a, window = self.action, self.walk_window(plan, plans)
        if not window.any():
            return None
        cmd, grasp = np.abs(a.data[window, -6:-3]), a.data[window, -2:]
        walking = np.any(cmd > 1e-6, axis=1)
        if not walking.any() or not np.any(grasp[walking] > 0):
            return None
        default = np.asarray(self.max_speed, float)
        return np.clip(cmd[walking].max(axis=0), SOURCE_SPEED_FLOOR * default, default).tolist()

    def walk_window(self, plan: SkillPlan, plans: Iterable[SkillPlan]) -> np.ndarray:
        """Mask of the source's action samples between the skill before ``plan`` (the latest of
        ``plans`` to end before it starts) and ``plan``."""
        before = [p.frames[1] for p in plans if p.frames[1] < plan.frames[0]]
        t0, t1 = (max(before) if before else 0) / self.state_hz, plan.frames[0] / self.state_hz
        return (self.action.t >= t0) & (self.action.t <= t1)

    def turn(self, plan: SkillPlan, plans: Iterable[SkillPlan]) -> float:
        """The source walk's turn before ``plan`` (rad): its yaw-rate commands, integrated."""
        a, window = self.action, self.walk_window(plan, plans)
        dt = float(np.median(np.diff(a.t))) if len(a.t) > 1 else 0.0
        return float(np.sum(a.data[window, -4]) * dt)

    def tail(self, plan: SkillPlan) -> dict[str, np.ndarray]:
        """The source's palm motion after ``plan`` ends, per end-effector: [T, 3] displacements
        from the palm at the end, in the object's frame at the skill's start (as ``poses``),
        one per source state frame, up to the last frame the palms still moved (empty without
        the source's states, or when nothing moved)."""
        src = self.qpos
        end = plan.frames[1]
        if src is None or end + 1 >= len(src.t):
            return {}
        m = self.env.model
        d = mujoco.MjData(m)  # a scratch state: the trial's own is left alone
        sites = self.env.scene.robot.palm_site_ids
        body = mj_id(m, "body", plan.object)
        palms = {ee: [] for ee in plan.end_effectors}
        rot0 = None
        for f in [plan.frames[0], *range(end, len(src.t))]:
            d.qpos[:] = src.data[f]
            mujoco.mj_kinematics(m, d)
            if rot0 is None:
                rot0 = d.xmat[body].reshape(3, 3).copy()
                continue
            for ee in palms:
                palms[ee].append(d.site_xpos[sites[site_side(ee)]].copy())
        out = {ee: (np.asarray(p) - p[0]) @ rot0 for ee, p in palms.items()}  # rot0.T @ each row
        speed = np.max([np.linalg.norm(np.diff(p, axis=0), axis=1) for p in out.values()], axis=0) * self.state_hz
        moving = np.flatnonzero(speed > TAIL_SPEED)
        if not len(moving):
            return {}
        return {ee: p[: moving[-1] + 2] for ee, p in out.items()}

    def rest_up(self, obj: str, t: float) -> np.ndarray | None:
        """The world vertical in object ``obj``'s frame in the source once the object came to
        rest after time ``t`` (s; a release: how the source left it standing), None without
        the source's states or for an object without a free joint. At rest: the first frame
        from which it stays within ``REST_TURN_DEG`` for ``REST_WINDOW_S``, else the last.
        Fixtures only turn about the vertical, so a tilt in the world is a tilt on the place's
        target."""
        src, entity = self.qpos, self.env.scene.entities[obj]
        if src is None or entity.free_qpos_adr is None:
            return None
        a = entity.free_qpos_adr + 3
        quats = src.data[:, a : a + 4]
        window = max(1, round(REST_WINDOW_S * self.state_hz))
        f = min(max(round(t * self.state_hz), 0), len(src.t) - 1)
        still = math.cos(math.radians(REST_TURN_DEG) / 2.0)  # |q0 . q1| of that turn
        while f + window < len(src.t) and np.min(np.abs(quats[f + 1 : f + window + 1] @ quats[f])) < still:
            f += 1
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, quats[f])
        return r.reshape(3, 3)[2].copy()  # R.T @ e_z

    def grasp_at(self, plan: SkillPlan, k: int) -> np.ndarray:
        """Source grasp signals at segment step ``k`` (the dataset rate, from the segment start)."""
        return self.grasp_at_time((plan.frames[0] / self.state_hz) + k / self.env.scene.sim_cfg.dataset_hz)

    def grasp_at_time(self, t: float) -> np.ndarray:
        """Source grasp signals [left, right] of the first action sample at or after ``t`` (s),
        the last one past the stream's end."""
        g = self.action
        i = min(int(np.searchsorted(g.t, t)), len(g.t) - 1)
        return g.data[i, -2:]
