"""One closed-loop rollout in MuJoCo physics (the HumanoidMimicGen protocol).

Episode ``i`` starts where generate_demos' trial ``i`` started (``seeds.initial_state``: its
seed, the task's randomization, ``generate_demos.init_noise``). Every dataset step (25 Hz) the
policy sees what the dataset recorded (the 70-D state, the cameras it was trained on rendered
at the dataset's size, the prompt) and returns a 23-D hybrid action; the controller facade
holds it for the step's control ticks (walk command to the closed-loop locomotion controller,
upper-body joint targets, grasp signals to the palm adhesion). The task predicate is evaluated
at every recorded state, as in generation: success "ever" (held at some step, the published
protocol) and "final" (holding at the end of the horizon). A fall ends the episode.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.artifacts.paths import EvaluatePaths
from pipeline.control.facade.config import ControllerConfig
from pipeline.control.facade.controller import COLLIDED, FELL, WholeBodyController
from pipeline.evaluate.policies import IMAGE_PREFIX, STATE_KEY, TASK_KEY, make_policy
from pipeline.evaluate.video import write_mp4
from pipeline.generate.seeds import initial_state, trial_seed
from pipeline.robot.action import ACTION_DIM, HybridAction
from pipeline.robot.observation import proprioception
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import RateRecorder, episode_meta
from pipeline.sim.scene import build_scene
from pipeline.task.success import SuccessEvaluator, dropped_object

# Failure reasons (eval_info.json's per-episode ``reason``): the robot fell; an object that
# started off the floor lies on it; the horizon ran out without the predicate; the policy
# returned an action that is not a finite 23-vector.
REASONS = ("fell", "dropped", "timeout", "invalid_action")


@dataclass
class EpisodeResult:
    episode_ix: int
    seed: int
    success: bool  # the predicate held at some step ("ever")
    success_final: bool  # and at the end
    reason: str  # "" or one of REASONS: why not "ever"
    reason_final: str  # "" or why not "final" (REASONS or "undone": it held, then stopped)
    prompt: str
    first_success_t: float | None
    sum_reward: float  # reward: 1 at each policy step the predicate holds after
    max_reward: float
    steps: int
    sim_s: float
    wall_s: float
    policy_s: float  # inside select_action (policy inference)
    render_s: float  # the policy's cameras and the videos
    physics_wall_s: float
    collision_ticks: int  # control ticks with a robot-object contact the facade calls unexpected
    first_collision: str
    detail: str = ""
    video_paths: list[str] = field(default_factory=list)


class Harness:
    """Rolls out the configured policy; built once per worker (scene, controller, policy)."""

    def __init__(self, cfg, paths):
        self.cfg, self.ev = cfg, cfg.evaluate
        scene = build_scene(cfg.robot, cfg.task, cfg.sim)
        self.policy = make_policy(cfg, paths, scene)  # first: a bad checkpoint fails before the rest
        self.env = SimEnv(scene)
        self.env.reset(None)
        self.controller = WholeBodyController(self.env, ControllerConfig.of(cfg))
        self.evaluator = SuccessEvaluator(scene)
        sim = cfg.sim
        self.hz = sim.dataset_hz
        self.ticks = max(1, round(sim.control_hz / sim.dataset_hz))
        horizon = self.ev.horizon_s if self.ev.horizon_s is not None else cfg.task.horizon_s
        self.steps = max(1, round(horizon * self.hz))

    def run(self, episode: int, out: EvaluatePaths, video: bool) -> EpisodeResult:
        """Episode ``episode`` into ``out`` (its MCAP; with ``video`` its MP4s and camera frames)."""
        cfg, env, c, ev, policy = self.cfg, self.env, self.controller, self.evaluator, self.policy
        task = cfg.task.name
        seed = trial_seed(task, episode)
        initial_state(env, cfg.generate_demos.init_noise, seed)
        c.reset()
        ev.reset(env.data)
        prompt = cfg.task.prompts[seed % len(cfg.task.prompts)]  # as the dataset writer picks it
        policy.reset(episode, seed)
        vcfg = self.ev.video
        frames: dict[str, list[np.ndarray]] = {cam: [] for cam in vcfg.cameras} if video else {}
        meta = episode_meta(env, {}, seed, extra={"stage": "evaluate", "episode": episode, "prompt": prompt,
                                                  "policy": policy.describe()})  # fmt: skip
        wall0, physics0, t0 = time.perf_counter(), env.physics_wall_s, env.time
        policy_s = render_s = 0.0
        sum_reward = max_reward = 0.0
        collision_ticks, first_collision, fell, detail, invalid = 0, "", False, "", False
        steps = 0
        with EpisodeWriter(out.episode(episode), meta, mjcf=env.scene.xml, image_format="jpeg") as writer:
            # States kept and encoded after the rollout, /tf by forward kinematics of them: the
            # same file as encoding at every tick, at a fraction of the cost (StateRecorder).
            rec = RateRecorder(writer, env, lambda: c.action.to_vector(), lambda e: ev.update(e.data),
                               transforms=False, defer=True)  # fmt: skip
            c.on_tick[:] = [rec]
            rec(env)
            for _ in range(self.steps):
                d = env.data
                obs = {STATE_KEY: proprioception(d.qpos, d.qvel, d.ctrl, env.scene).astype(np.float32),
                       TASK_KEY: prompt}  # fmt: skip
                r0 = time.perf_counter()
                for cam, (h, w) in policy.cameras.items():
                    obs[IMAGE_PREFIX + cam] = env.render(cam, w, h)
                for cam in frames:
                    frame = env.render(cam, vcfg.width, vcfg.height)
                    frames[cam].append(frame)
                    writer.add_image(cam, env.time, frame)
                p0 = time.perf_counter()
                render_s += p0 - r0
                action = policy.select_action(obs)
                policy_s += time.perf_counter() - p0
                if action is None:
                    c.action.command[:3] = 0.0  # stand, the upper body where it was commanded
                else:
                    a = np.asarray(action, dtype=np.float64).reshape(-1)
                    if a.shape != (ACTION_DIM,) or not np.all(np.isfinite(a)):
                        invalid, detail = (
                            True,
                            f"step {steps}: action of shape {a.shape}, finite {np.isfinite(a).all()}",
                        )
                        break
                    c.action = HybridAction.from_vector(a)
                for _ in range(self.ticks):
                    result = c.tick()
                    if result is None:
                        continue
                    if result.status == FELL:
                        fell, detail = True, result.reason
                        break
                    if result.status == COLLIDED:
                        collision_ticks += 1
                        first_collision = first_collision or f"t={env.time:.2f}s {result.reason}"
                steps += 1
                reward = float(ev.result().final)
                sum_reward += reward
                max_reward = max(max_reward, reward)
                if fell:
                    break
            c.on_tick.clear()
            rec.flush()
            rec.write_transforms()
            outcome = ev.result()
            reason = reason_final = ""
            if not outcome.final:
                dropped = dropped_object(env)
                why = "invalid_action" if invalid else "fell" if fell else "dropped" if dropped else "timeout"
                reason_final = why if (why != "timeout" or not outcome.ever) else "undone"
                reason = "" if outcome.ever else why
            meta.extra.update(success=outcome.ever, success_final=outcome.final, reason=reason,
                              reason_final=reason_final)  # fmt: skip
        paths = []
        if video and frames:
            r0 = time.perf_counter()
            for cam, fr in frames.items():
                if fr:
                    paths.append(str(write_mp4(out.video(episode, cam), fr, self.hz).relative_to(out.root)))
            render_s += time.perf_counter() - r0
        return EpisodeResult(
            episode_ix=episode, seed=seed, success=outcome.ever, success_final=outcome.final, reason=reason,
            reason_final=reason_final, prompt=prompt, first_success_t=outcome.first_success_t,
            sum_reward=sum_reward, max_reward=max_reward, steps=steps, sim_s=env.time - t0,
            wall_s=time.perf_counter() - wall0, policy_s=policy_s, render_s=render_s,
            physics_wall_s=env.physics_wall_s - physics0, collision_ticks=collision_ticks,
            first_collision=first_collision, detail=detail, video_paths=paths,
        )  # fmt: skip
