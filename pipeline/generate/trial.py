"""One HumanoidMimicGen trial in physics: sample a new initial state, then for each frontier
of the skill DAG walk to the adapted switch stance (collision-checked) and replay the
adapted skill through whole-body IK with motion noise; judge it by the task predicate."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from pipeline.artifacts.episode import Stream
from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.control.facade.controller import COLLIDED, FELL, TIMEOUT, UNREACHABLE, WholeBodyController
from pipeline.control.ik.solver import PalmTarget
from pipeline.generate.adapt import SkillPlan, object_pose, world_stance, world_targets
from pipeline.generate.config import GenerateConfig
from pipeline.generate.seeds import trial_seed
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import RateRecorder, episode_meta
from pipeline.sim.spatial import quat_yaw, yaw_quat
from pipeline.skills.dag import SkillDAG
from pipeline.skills.timeline import hand_geoms, subtree_geoms
from pipeline.task.success import SuccessEvaluator

# Lateral offsets (m) of the one detour waypoint tried when the straight walk collides, nearest
# first: a shelf-sized obstacle (0.6-0.9 m wide) is passed with room for the walk's sway
DETOUR_OFFSETS = (0.8, -0.8, 1.1, -1.1, 1.4, -1.4)

HOLD_DIST = 0.03  # m: a grasping hand this close to an object holds it (path checks carry it)

# A transfer walk (the source walked holding an object) is capped at the source walk's own
# command magnitudes, but at least this share of the facade's caps in each component, so that
# a correction the source never needed (a sideways step, a turn) stays possible.
SOURCE_SPEED_FLOOR = 0.25
MAX_TRANSFER_SHIFT = 0.10  # m: an object-centric transfer stance stays this close to the source's
# The source's palm motion after the last skill (a retreat after a release) is replayed up to
# its last sample faster than this (m/s); the standing still after it is the settle's.
TAIL_SPEED = 0.02

# Failure reasons, as stats.json counts them.
REASONS = ("ik_infeasible", "collision_planned", "collided", "fell", "walk_timeout", "dropped",
           "predicate_false")  # fmt: skip


@dataclass
class TrialResult:
    trial: int
    seed: int
    accepted: bool
    reason: str  # "" or one of REASONS
    detail: str = ""
    sim_s: float = 0.0
    physics_wall_s: float = 0.0
    frames: int = 0
    skills: list[dict] = field(default_factory=list)
    wall_s: float = 0.0


class TrialRunner:
    """Runs trials of one task; built once per worker (the controller and IK are reused)."""

    def __init__(
        self,
        env: SimEnv,
        cfg,
        gen: GenerateConfig,
        plans: dict[str, SkillPlan],
        dag: SkillDAG,
        source_grasp: Stream,
        state_hz: float,
        checker=None,
        source_qpos: Stream | None = None,
    ):
        self.env, self.cfg, self.gen, self.dag = env, cfg, gen, dag
        self.grasp_src = source_grasp
        self.state_hz = state_hz
        self.source_qpos = source_qpos
        self.plans = {name: self._after_source_walk(plan) for name, plan in plans.items()}
        self.checker = checker
        self.controller = WholeBodyController(env, cfg)
        self.evaluator = SuccessEvaluator(env.scene)
        self.walk_speeds = {name: self._source_walk_speed(plan) for name, plan in self.plans.items()}
        self.source_turns = {name: self._source_turn(plan) for name, plan in self.plans.items()}
        self._frozen: dict[str, tuple] = {}  # each replayed skill's object pose at its start

    # ----------------------------------------------------------------- setup
    def _initial_state(self, seed: int, rng: np.random.Generator) -> None:
        env, n, r = self.env, self.gen.init_noise, self.env.scene.robot
        env.reset(seed)
        q = env.data.qpos
        a = r.base_qpos_adr
        q[r.qpos_adr] += rng.uniform(-n.joint, n.joint, size=len(r.qpos_adr))
        q[a : a + 2] += rng.uniform(-n.base_xy, n.base_xy, size=2)
        yaw = math.atan2(2 * (q[a + 3] * q[a + 6]), 1 - 2 * q[a + 6] ** 2)
        q[a + 3 : a + 7] = yaw_quat(yaw + math.radians(rng.uniform(-n.base_yaw_deg, n.base_yaw_deg)))
        mujoco.mj_forward(env.model, env.data)
        self.controller.reset()

    def _after_source_walk(self, plan: SkillPlan) -> SkillPlan:
        """``plan`` from where the source stopped walking, when its segment starts while the
        source still walks (the end of a carry's turn: the annotation starts the place where
        the palms start moving in the target's frame). The replay stands still, so the walk's
        rest is the walk to the stance: the stance is the source's pelvis at the walk's last
        command, in the object's frame at the segment's start (the frame of ``poses``), and the
        replay starts there. Unchanged without the source's states."""
        a, src = self.grasp_src, self.source_qpos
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
        d = mujoco.MjData(m)
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, plan.object)
        d.qpos[:] = src.data[plan.frames[0]]
        mujoco.mj_kinematics(m, d)
        p_o, r_o = d.xpos[body].copy(), d.xmat[body].reshape(3, 3).copy()
        base = self.env.scene.robot.base_qpos_adr
        q = src.data[last]
        yaw_o = math.atan2(r_o[1, 0], r_o[0, 0])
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

    def _source_walk_speed(self, plan: SkillPlan) -> list[float] | None:
        """Speed caps [vx, vy, yaw rate] for the walk to ``plan``'s stance when the source made
        that walk holding an object (a carry, a push: part of the skill, HumanoidMimicGen's
        transfer), else None (the facade's caps). The walk is the source's between the end of
        the skill before ``plan`` and ``plan``'s start; the caps are its largest commands."""
        a, window = self.grasp_src, self._source_walk_window(plan)
        if not window.any():
            return None
        cmd, grasp = np.abs(a.data[window, -6:-3]), a.data[window, -2:]
        walking = np.any(cmd > 1e-6, axis=1)
        if not walking.any() or not np.any(grasp[walking] > 0):
            return None
        default = np.asarray(self.controller.cfg.walk_to.max_speed, float)
        return np.clip(cmd[walking].max(axis=0), SOURCE_SPEED_FLOOR * default, default).tolist()

    def _source_walk_window(self, plan: SkillPlan) -> np.ndarray:
        """Mask of the source's action samples between the skill before ``plan`` and ``plan``."""
        before = [p.frames[1] for p in self.plans.values() if p.frames[1] < plan.frames[0]]
        t0, t1 = (max(before) if before else 0) / self.state_hz, plan.frames[0] / self.state_hz
        return (self.grasp_src.t >= t0) & (self.grasp_src.t <= t1)

    def _source_turn(self, plan: SkillPlan) -> float:
        """The source walk's turn before ``plan`` (rad): its yaw-rate commands, integrated."""
        a, window = self.grasp_src, self._source_walk_window(plan)
        dt = float(np.median(np.diff(a.t))) if len(a.t) > 1 else 0.0
        return float(np.sum(a.data[window, -4]) * dt)

    def _transfer_goal(self, plan: SkillPlan, pos: np.ndarray, rot: np.ndarray, stance) -> tuple:
        """The stance of a transfer walk, object-centric: the held palms (and so the object in
        them) arrive where the source's were at the transfer's start, in the target's frame.
        The pelvis keeps ``stance``'s heading; its position absorbs how differently this trial
        holds the object (a grip a few cm further out moves the stance back by as much), at
        most ``MAX_TRANSFER_SHIFT`` m from ``stance``."""
        env = self.env
        a = env.scene.robot.base_qpos_adr
        base, heading = env.data.qpos[a : a + 2].copy(), self.controller.base_pose[1]
        c, s = math.cos(stance[2]), math.sin(stance[2])
        to_goal = np.array([[c, -s], [s, c]])
        c0, s0 = math.cos(heading), math.sin(heading)
        to_body = np.array([[c0, s0], [-s0, c0]])
        sites = env.scene.robot.palm_site_ids
        shifts = []
        for ee, poses in (plan.measured or plan.poses).items():
            want = (pos + rot @ poses[0][:3])[:2]
            in_body = to_body @ (env.data.site_xpos[sites[ee.split("_")[0]]][:2] - base)
            shifts.append(want - to_goal @ in_body - np.asarray(stance[:2]))
        shift = np.mean(shifts, axis=0)
        norm = float(np.linalg.norm(shift))
        if norm > MAX_TRANSFER_SHIFT:
            shift *= MAX_TRANSFER_SHIFT / norm
        return float(stance[0] + shift[0]), float(stance[1] + shift[1]), float(stance[2])

    def _walk(self, waypoint, speed: list[float] | None, stance: bool = False):
        """The facade's walk to ``waypoint``, under the ``speed`` caps if given and, to a skill's
        ``stance``, within ``stance_tolerance`` (this walk only)."""
        c = self.controller
        default = c.cfg.walk_to
        changes: dict = {}
        if speed is not None:
            changes["max_speed"] = list(speed)
        if stance:
            tol = self.gen.stance_tolerance
            changes["position_tolerance"] = min(default.position_tolerance, tol.position)
            changes["yaw_tolerance_deg"] = min(default.yaw_tolerance_deg, tol.yaw_deg)
        if changes:
            c.cfg.walk_to = dataclasses.replace(default, **changes)
        try:
            return c.walk_to(*waypoint, timeout_s=self.gen.walk_timeout_s)
        finally:
            c.cfg.walk_to = default

    def _grasp_at(self, plan: SkillPlan, k: int) -> np.ndarray:
        """Source grasp signals at segment step ``k`` (the dataset rate, from the segment start)."""
        t = (plan.frames[0] / self.state_hz) + k / self.env.scene.sim_cfg.dataset_hz
        g = self.grasp_src
        i = min(int(np.searchsorted(g.t, t)), len(g.t) - 1)
        return g.data[i, -2:]

    # ------------------------------------------------------------------ run
    def run(self, trial: int, path) -> TrialResult:
        """Run trial ``trial`` and record it to the MCAP episode ``path``."""
        task = self.env.scene.task.name
        seed = trial_seed(task, trial)
        rng = np.random.default_rng(seed)
        self._initial_state(seed, rng)
        self._frozen.clear()
        env, c = self.env, self.controller
        self.evaluator.reset(env.data)
        meta = episode_meta(env, {}, seed, extra={"stage": "generate_demos", "trial": trial})
        result = TrialResult(trial, seed, False, "")
        t0 = env.time
        with EpisodeWriter(path, meta, mjcf=env.scene.xml) as writer:
            rec = RateRecorder(writer, env, lambda: c.action.to_vector(), lambda e: self.evaluator.update(e.data))
            c.on_tick[:] = [rec]
            rec(env)
            done: set[str] = set()
            while len(done) < len(self.dag.nodes):
                frontier = [n for n in self.dag.frontier(done)]
                group = next((g for g in self.dag.groups if frontier[0] in g), [frontier[0]])
                group = [n for n in group if n in frontier] or [frontier[0]]
                ok = self._run_group(group, rng, result)
                done |= set(group)
                if not ok:
                    break
            if not result.reason:
                self._run_tail(group, result)
            if not result.reason:
                settle = c.stand(self.gen.settle_s)
                success = self.evaluator.result()
                if success.ever:
                    result.accepted = True
                elif not settle.ok:  # cut short (a contact, a fall): judged with the object still moving
                    self._fail(settle, result, ["settle"])
                else:
                    result.reason = self._why_false()
            result.sim_s = env.time - t0
            result.frames = rec.frames
            meta.extra.update(accepted=result.accepted, reason=result.reason, detail=result.detail)
        c.on_tick.clear()
        return result

    def _why_false(self) -> str:
        """A trial that ran to the end without success: dropped object, or just not there."""
        m, d = self.env.model, self.env.data
        for obj in self.env.scene.task.objects:
            body = self.env.scene.entities[obj.name].body_id
            if d.xpos[body][2] < 0.08 and self.env.initial_xpos[body][2] > 0.2:
                return "dropped"
        del m
        return "predicate_false"

    def _run_group(self, names: list[str], rng, result: TrialResult) -> bool:
        env, c, gen = self.env, self.controller, self.gen
        plans = [self.plans[n] for n in names]
        lead = plans[0]
        pos, rot = object_pose(env.model, env.data, lead.object)
        if gen.locomotion_interleaving:
            goal = world_stance(lead, pos, rot)
            if self.walk_speeds[lead.name] is not None and self._held_objects():
                if self.checker is not None and not self._collides(lead.object):
                    # A marked zone: only its position matters (its yaw is no face to place
                    # against); the walk turns as much as the source's did, a push goes straight.
                    goal = (*goal[:2], self.controller.base_pose[1] + self.source_turns[lead.name])
                goal = self._transfer_goal(lead, pos, rot, goal)
            route = [goal]
            if gen.collision_check and self.checker is not None:
                route, blocked = self._plan_route(goal, lead.object)
                if blocked:
                    result.reason, result.detail = "collision_planned", blocked
                    return False
            for k, waypoint in enumerate(route):
                walk = self._walk(waypoint, self.walk_speeds[lead.name], stance=k == len(route) - 1)
                if not walk.ok:
                    return self._fail(walk, result, names)
            pos, rot = object_pose(env.model, env.data, lead.object)
        frames = max(len(p) for plan in plans for p in plan.poses.values())
        step = max(1, round(self.state_hz / env.scene.sim_cfg.dataset_hz))
        steps = max(1, (frames - 1) // step + 1)
        frozen = {plan.name: object_pose(env.model, env.data, plan.object) for plan in plans}
        self._frozen.update(frozen)
        palms = env.data.site_xpos
        sites = env.scene.robot.palm_site_ids
        offset: dict[str, np.ndarray] = {}

        def targets(k: int) -> list[PalmTarget]:
            """The source's commanded palm poses in the object's frame, shifted by the integrated
            error of the measured palms against the source's measured ones: the replay then
            makes the source's contacts, whatever the arm's sag from this stance."""
            out = []
            for plan in plans:
                p, r = frozen[plan.name]
                want = world_targets(plan, p, r, k * step, measured=True)
                for ee, (tp, tr) in world_targets(plan, p, r, k * step).items():
                    err = want[ee][0] - palms[sites[ee.split("_")[0]]]
                    o = offset.get(ee, np.zeros(3)) + gen.palm_feedback.gain * err
                    norm = float(np.linalg.norm(o))
                    if norm > gen.palm_feedback.max_offset:
                        o *= gen.palm_feedback.max_offset / norm
                    offset[ee] = o
                    out.append(PalmTarget(ee, tp + o, tr if gen.track_orientation else None))
            return out

        def grasp(k: int) -> np.ndarray:
            g = np.zeros(2)
            for plan in plans:
                src = self._grasp_at(plan, k)
                for ee in plan.end_effectors:
                    side = 0 if ee.startswith("left") else 1
                    g[side] = max(g[side], src[side])
            return g

        def noise() -> np.ndarray:
            return rng.normal(0.0, gen.motion_noise, size=17) if gen.motion_noise > 0 else np.zeros(17)

        follow = c.follow(targets, grasp, steps, env.scene.sim_cfg.dataset_hz, noise=noise)
        result.skills.append({"skills": names, "status": follow.status, "joint_set": follow.details.get("joint_set")})
        if not follow.ok:
            return self._fail(follow, result, names)
        return True

    def _source_tail(self, plan: SkillPlan) -> dict[str, np.ndarray]:
        """The source's palm motion after ``plan`` ends, per end-effector: [T, 3] displacements
        from the palm at the end, in the object's frame at the skill's start (as ``poses``),
        one per source state frame, up to the last frame the palms still moved (empty without
        the source's states, or when nothing moved)."""
        src = self.source_qpos
        end = plan.frames[1]
        if src is None or end + 1 >= len(src.t):
            return {}
        m = self.env.model
        d = mujoco.MjData(m)
        sites = self.env.scene.robot.palm_site_ids
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, plan.object)
        palms = {ee: [] for ee in plan.end_effectors}
        rot0 = None
        for f in [plan.frames[0], *range(end, len(src.t))]:
            d.qpos[:] = src.data[f]
            mujoco.mj_kinematics(m, d)
            if rot0 is None:
                rot0 = d.xmat[body].reshape(3, 3).copy()
                continue
            for ee in palms:
                palms[ee].append(d.site_xpos[sites[ee.split("_")[0]]].copy())
        out = {ee: (np.asarray(p) - p[0]) @ rot0 for ee, p in palms.items()}  # rot0.T @ each row
        speed = np.max([np.linalg.norm(np.diff(p, axis=0), axis=1) for p in out.values()], axis=0) * self.state_hz
        moving = np.flatnonzero(speed > TAIL_SPEED)
        if not len(moving):
            return {}
        return {ee: p[: moving[-1] + 2] for ee, p in out.items()}

    def _run_tail(self, names: list[str], result: TrialResult) -> bool:
        """After the last skill, the source's palm motion that followed it (the retreat from a
        released object: without it the palm rests on what it just set down), relative to the
        replay's last palm targets, in the object's frame."""
        env, c = self.env, self.controller
        tails = {}
        for plan in (self.plans[n] for n in names):
            pos, rot = self._frozen[plan.name]
            last = world_targets(plan, pos, rot, max(len(p) for p in plan.poses.values()) - 1)
            for ee, disp in self._source_tail(plan).items():
                tails[ee] = (last[ee][0], last[ee][1], disp @ rot.T)
        if not tails:
            return True
        step = max(1, round(self.state_hz / env.scene.sim_cfg.dataset_hz))
        frames = max(len(t[2]) for t in tails.values())
        steps = max(1, (frames - 1) // step + 1)
        end = max(self.plans[n].frames[1] for n in names)

        def targets(k: int) -> list[PalmTarget]:
            out = []
            for ee, (p, r, disp) in tails.items():
                out.append(PalmTarget(ee, p + disp[min(k * step, len(disp) - 1)],
                                      r if self.gen.track_orientation else None))  # fmt: skip
            return out

        def grasp(k: int) -> np.ndarray:
            g = self.grasp_src
            i = min(int(np.searchsorted(g.t, (end + k * step) / self.state_hz)), len(g.t) - 1)
            return g.data[i, -2:]

        follow = c.follow(targets, grasp, steps, env.scene.sim_cfg.dataset_hz)
        result.skills.append(
            {"skills": ["tail"], "status": follow.status, "joint_set": follow.details.get("joint_set")}
        )
        if not follow.ok:
            return self._fail(follow, result, [*names, "tail"])
        return True

    def _fail(self, motion, result: TrialResult, names: list[str]) -> bool:
        result.reason = {UNREACHABLE: "ik_infeasible", COLLIDED: "collided", FELL: "fell",
                         TIMEOUT: "walk_timeout"}.get(motion.status, "predicate_false")  # fmt: skip
        result.detail = f"{'+'.join(names)}: {motion.reason}"
        return False

    def _carried_objects(self) -> list[str]:
        """The held objects and, transitively, the task objects resting on or against them (a
        box on a pushed cart goes along with it)."""
        env = self.env
        m, d = env.model, env.data
        carried = self._held_objects()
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

    def _held_objects(self) -> list[str]:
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

    def _plan_route(self, goal, target: str) -> tuple[list[tuple[float, float, float]], str]:
        """Waypoints to ``goal``: the straight walk if the sphere model finds it free, else a
        detour through one point beside the path's middle (the nearest free one), else the
        straight walk's collision as the reason."""
        blocked = self._path_blocked(goal, target=target)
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
            if not self._path_blocked(via, target=target) and not self._path_blocked(goal, (x, y), target):
                return [via, goal], ""
        return [goal], blocked

    def _collides(self, entity: str) -> bool:
        """Whether the sphere model has world spheres of ``entity`` (a marked zone has none)."""
        bodies = set(self.checker.entities.get(entity, ()))
        return any(b in bodies for b in self.checker.world_bodies)

    def _path_blocked(self, goal, start_xy=None, target: str | None = None) -> str:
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
        held = self._carried_objects()
        for obj in held:  # carried along: the straight-slide check would leave it behind
            self.checker.allowed[:, self.checker._targets(obj)] = True
        if held and target is not None and self._collides(target):  # a zone has nothing to touch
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
