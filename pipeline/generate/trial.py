"""One HumanoidMimicGen trial in physics: sample a new initial state, then for each frontier
of the skill DAG walk to the adapted switch stance (collision-checked) and replay the
adapted skill through whole-body IK with motion noise; judge it by the task predicate.

Reading the source demonstration's streams (beyond the adapted poses) is ``source.py``'s;
planning the walk and telling what the hands carry is ``route.py``'s."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pipeline.artifacts.episode import Stream
from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.config.record import recorded_config
from pipeline.control.facade.config import ControllerConfig
from pipeline.control.facade.controller import WholeBodyController
from pipeline.control.ik.solver import PalmTarget
from pipeline.control.status import MotionStatus
from pipeline.generate.adapt import SkillPlan, object_pose, world_stance, world_targets
from pipeline.generate.config import GenerateConfig, shaping_settings
from pipeline.generate.level import STALLED, Leveller, release_step, support_points
from pipeline.generate.route import RoutePlanner
from pipeline.generate.seeds import initial_state, trial_seed
from pipeline.generate.source import SourceReplay
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import RateRecorder, episode_meta
from pipeline.spatial import site_side
from pipeline.task.dag import SkillDAG
from pipeline.task.success import SuccessEvaluator, dropped_object

MAX_TRANSFER_SHIFT = 0.10  # m: an object-centric transfer stance stays this close to the source's

# Failure reasons, as stats.json counts them.
REASONS = ("ik_infeasible", "collision_planned", "collided", "fell", "walk_timeout", "dropped",
           "predicate_false", "error")  # fmt: skip
# The reason a failed motion rejects its trial with (every status but done has one).
MOTION_FAILURES = {MotionStatus.unreachable: "ik_infeasible", MotionStatus.collided: "collided",
                   MotionStatus.fell: "fell", MotionStatus.timeout: "walk_timeout"}  # fmt: skip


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
        # What made each trial, for its episode's metadata (its seed and index are beside it).
        self.recorded = recorded_config(cfg, ("task", "robot", "sim", "control")) | {
            "generate_demos": shaping_settings(gen)
        }
        self.state_hz = state_hz
        self.checker = checker
        self.controller = WholeBodyController(env, ControllerConfig.of(cfg), checker)
        speeds = self.controller.cfg.facade.walk_to.max_speed
        self.source = SourceReplay(env, source_grasp, source_qpos, state_hz, speeds)
        self.route = RoutePlanner(env, checker, self.controller)
        self.plans = {name: self.source.after_walk(plan) for name, plan in plans.items()}
        self.evaluator = SuccessEvaluator(env.scene)
        # From the adapted plans: the source's walk before a skill ends where the skill now starts.
        adapted = list(self.plans.values())
        self.walk_speeds = {name: self.source.walk_speed(plan, adapted) for name, plan in self.plans.items()}
        self.source_turns = {name: self.source.turn(plan, adapted) for name, plan in self.plans.items()}
        self._frozen: dict[str, tuple] = {}  # each replayed skill's object pose at its start
        self._levelled: Leveller | None = None  # the last group's levelling, kept by its tail

    # ----------------------------------------------------------------- setup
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
            in_body = to_body @ (env.data.site_xpos[sites[site_side(ee)]][:2] - base)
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
        options: dict = {}
        if speed is not None:
            options["max_speed"] = list(speed)
        if stance:
            default, tol = c.cfg.facade.walk_to, self.gen.stance_tolerance
            options["tolerance"] = min(default.position_tolerance, tol.position)
            options["yaw_tolerance_deg"] = min(default.yaw_tolerance_deg, tol.yaw_deg)
        return c.walk_to(*waypoint, timeout_s=self.gen.walk_timeout_s, **options)

    # ------------------------------------------------------------------ run
    def run(self, trial: int, path) -> TrialResult:
        """Run trial ``trial`` and record it to the MCAP episode ``path``."""
        task = self.env.scene.task.name
        seed = trial_seed(task, trial)
        rng = initial_state(self.env, self.gen.init_noise, seed)
        self.controller.reset()
        self._frozen.clear()
        env, c = self.env, self.controller
        self.evaluator.reset(env.data)
        meta = episode_meta(env, self.recorded, seed, extra={"stage": "generate_demos", "trial": trial})
        result = TrialResult(trial, seed, False, "")
        t0 = env.time
        # No /joint_states in a trial (a third more messages per state): the rendered episode
        # has them, for Foxglove, like its /tf.
        with EpisodeWriter(path, meta, mjcf=env.scene.xml, joint_states=False) as writer:
            # No /tf while the trial runs: an accepted trial gets it when rendered (with its camera
            # frames, pipeline/dataset/writer.py), a kept rejected one at its end. The streams are
            # encoded once the verdict is in, and not at all for a rejected trial that is not kept
            # (the runner deletes its file).
            rec = RateRecorder(writer, env, lambda: c.action.to_vector(), lambda e: self.evaluator.update(e.data),
                               transforms=False, defer=True)  # fmt: skip
            c.on_tick[:] = [rec]
            rec(env)
            try:
                self._run_skills(rng, result)
            except (RuntimeError, FloatingPointError) as exc:
                # A solver that raises (placo's planners, MuJoCo's warnings as errors) rejects this
                # trial only: the same seed would raise again, so a run that stopped here could
                # never finish. stats.json counts these under "error".
                result.accepted, result.reason = False, "error"
                result.detail = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
            if result.accepted or self.gen.keep_rejected:
                rec.flush()
            if not result.accepted and self.gen.keep_rejected:
                rec.write_transforms()
            result.sim_s = env.time - t0
            result.frames = rec.frames
            meta.extra.update(accepted=result.accepted, reason=result.reason, detail=result.detail)
        c.on_tick.clear()
        return result

    def _run_skills(self, rng, result: TrialResult) -> None:
        """The skill DAG's frontiers in order, the tail, the settle and the verdict."""
        c, done = self.controller, set()
        while len(done) < len(self.dag.nodes):
            frontier = [n for n in self.dag.frontier(done)]
            group = next((g for g in self.dag.groups if frontier[0] in g), [frontier[0]])
            group = [n for n in group if n in frontier] or [frontier[0]]
            ok = self._run_group(group, rng, result)
            done |= set(group)
            if not ok:
                return
        if not self._run_tail(group, result):
            return
        settle = c.stand(self.gen.settle_s)
        if self.evaluator.result().ever:
            result.accepted = True
        elif not settle.ok:  # cut short (a contact, a fall): judged with the object still moving
            self._fail(settle, result, ["settle"])
        else:
            result.reason = self._why_false()

    def _why_false(self) -> str:
        """A trial that ran to the end without success: an object that started off the floor
        lies on it (dropped, ``success.dropped_object``), or just not there (predicate false)."""
        return "dropped" if dropped_object(self.env) else "predicate_false"

    def _run_group(self, names: list[str], rng, result: TrialResult) -> bool:
        env, gen = self.env, self.gen
        self._levelled = None
        plans = [self.plans[n] for n in names]
        lead = plans[0]
        pos, rot = object_pose(env.model, env.data, lead.object)
        if gen.locomotion_interleaving:
            goal = world_stance(lead, pos, rot)
            if self.walk_speeds[lead.name] is not None and self.route.held_objects():
                if self.checker is not None and not self.route.collides(lead.object):
                    # A marked zone: only its position matters (its yaw is no face to place
                    # against); the walk turns as much as the source's did, a push goes straight.
                    goal = (*goal[:2], self.controller.base_pose[1] + self.source_turns[lead.name])
                goal = self._transfer_goal(lead, pos, rot, goal)
            route = [goal]
            if gen.collision_check and self.checker is not None:
                route, blocked = self.route.plan(goal, lead.object)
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
                    err = want[ee][0] - palms[sites[site_side(ee)]]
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
                src = self.source.grasp_at(plan, k)
                for ee in plan.end_effectors:
                    side = 0 if ee.startswith("left") else 1
                    g[side] = max(g[side], src[side])
            return g

        def noise() -> np.ndarray:
            return rng.normal(0.0, gen.motion_noise, size=17) if gen.motion_noise > 0 else np.zeros(17)

        t0 = lead.frames[0] / self.state_hz
        return self._replay(targets, grasp, steps, lambda k: t0 + k / env.scene.sim_cfg.dataset_hz, names, result,
                            noise)  # fmt: skip

    def _run_tail(self, names: list[str], result: TrialResult) -> bool:
        """After the last skill, the source's palm motion that followed it (the retreat from a
        released object: without it the palm rests on what it just set down), relative to the
        replay's last palm targets, in the object's frame."""
        env = self.env
        tails = {}
        for plan in (self.plans[n] for n in names):
            pos, rot = self._frozen[plan.name]
            last = world_targets(plan, pos, rot, max(len(p) for p in plan.poses.values()) - 1)
            for ee, disp in self.source.tail(plan).items():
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
            return self.source.grasp_at_time((end + k * step) / self.state_hz)

        return self._replay(targets, grasp, steps, lambda k: (end + k * step) / self.state_hz, [*names, "tail"],
                            result)  # fmt: skip

    def _replay(self, targets, grasp, steps: int, time_of, names: list[str], result: TrialResult,
                noise=None) -> bool:  # fmt: skip
        """The facade's ``follow`` of ``steps`` replayed steps (``time_of(k)``: step ``k``'s time
        in the source); before a release among them the held object is levelled (``_level``)
        and the replay goes on from the release, its holding palms moved as the levelling moved
        them (so is the group's tail: the retreat starts where the palm is)."""
        c, hz = self.controller, self.env.scene.sim_cfg.dataset_hz
        cut = release_step(grasp, steps, c.action.grasp) if self.gen.level_release.max_s > 0 else None

        def moved(k: int) -> list[PalmTarget]:
            return targets(k) if self._levelled is None else self._levelled.apply(targets(k))

        def run(a: int, b: int, tag: list[str]) -> bool:
            follow = c.follow(lambda k: moved(a + k), lambda k: grasp(a + k), b - a, hz, noise=noise)
            result.skills.append({"skills": tag, "status": follow.status, "joint_set": follow.details.get("joint_set")})
            return follow.ok or self._fail(follow, result, tag)

        if cut is None:
            return run(0, steps, names)
        if cut > 0 and not run(0, cut, names):
            return False
        return self._level(moved(max(cut - 1, 0)), time_of(cut), names, result, noise) and run(
            cut, steps, [*names, "release"]
        )

    def _level(self, hold: list[PalmTarget], t_release: float, names: list[str], result: TrialResult,
               noise=None) -> bool:  # fmt: skip
        """Before a release: the one held object, standing on something, turned by the grasping
        palms to the tilt it came to rest at in the source after ``t_release``
        (``level.Leveller``), in follows of ``check_s`` until within ``tolerance_deg``, after
        ``max_s`` or once a check finds no progress (config: level_release). Nothing to level
        (no such object, one in the air, one within tolerance) takes no time, and an object still
        moving is released as replayed: holding a drill that is coming over on one edge while
        the palm catches up with its last target only tipped it further (2 of 20 trials)."""
        env, c, lv = self.env, self.controller, self.gen.level_release
        held = self.route.held_objects()
        up = self.source.rest_up(held[0], t_release) if len(held) == 1 else None
        if up is None or not support_points(env, held[0]):
            return True
        sides = {side for side, g in zip(("left", "right"), c.action.grasp, strict=True) if g > 0}
        grip = c.action.grasp.copy()
        leveller = Leveller(env, held[0], up, hold, sides, lv.gain, math.radians(lv.max_angle_deg))
        if not leveller.still():  # still coming down or swinging: released as replayed
            return True
        hz = env.scene.sim_cfg.dataset_hz
        chunk, spent, tol = max(1, round(lv.check_s * hz)), 0, math.radians(lv.tolerance_deg)
        follow, self._levelled = None, leveller
        tilted, last = float(np.linalg.norm(leveller.error())), math.inf
        while spent < round(lv.max_s * hz) and tol < tilted < STALLED * last:
            turned = leveller.turned
            follow = c.follow(leveller, lambda k: grip, chunk, hz, noise=noise)
            spent += chunk
            if not follow.ok:
                break
            if leveller.turned > turned:  # progress is judged over checks that turned it
                tilted, last = float(np.linalg.norm(leveller.error())), tilted
        if follow is None:
            return True
        result.skills.append({"skills": [*names, "level"], "status": follow.status,
                              "joint_set": follow.details.get("joint_set"), "level_s": spent / hz,
                              "tilt_deg": math.degrees(float(np.linalg.norm(leveller.error())))})  # fmt: skip
        return follow.ok or self._fail(follow, result, [*names, "level"])

    def _fail(self, motion, result: TrialResult, names: list[str]) -> bool:
        result.reason = MOTION_FAILURES[motion.status]
        result.detail = f"{'+'.join(names)}: {motion.reason}"
        return False
