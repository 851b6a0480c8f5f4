"""Executing a task's scripted source demonstration in physics and recording it.

The script (``pipeline/task/demo.py``) runs through the controller facade on the sampled
layout; the state is recorded at ``sim.state_hz`` and the hybrid action at ``sim.dataset_hz``
into an MCAP episode. The script's phase labels and their frames go into the episode
metadata (``extra.script``) as ground truth for testing annotation; annotation never reads
them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.control.facade.config import ControllerConfig
from pipeline.control.facade.controller import WholeBodyController
from pipeline.control.ik.solver import PalmTarget
from pipeline.errors import ConfigError
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import RateRecorder, episode_meta
from pipeline.spatial import euler_deg_mat, mj_id, quat_yaw, rotate_z, site_side, yaw_mat
from pipeline.task.demo import DemoStep
from pipeline.task.success import SuccessEvaluator

KINDS = ("walk_to", "reach", "move", "grasp", "hold")


@dataclass
class DemoResult:
    success: bool
    status: str  # done | the failing motion's status
    reason: str
    duration_s: float
    phases: list[dict] = field(default_factory=list)  # label, step kind, start/end state frames


def check_steps(steps: list[DemoStep], where: str, entities: set[str]) -> None:
    for i, step in enumerate(steps):
        given = [k for k in KINDS if getattr(step, k) is not None]
        if len(given) != 1:
            raise ConfigError(f"{where}: demo.steps[{i}]: give exactly one of {', '.join(KINDS)} (got {given})")
        obj = getattr(getattr(step, given[0]), "object", None)
        if obj is not None and obj not in entities:
            raise ConfigError(f"{where}: demo.steps[{i}].{given[0]}.object: unknown entity '{obj}'")
        speed = step.walk_to.max_speed if step.walk_to is not None else None
        if speed is not None and (len(speed) != 3 or min(speed) <= 0):
            raise ConfigError(f"{where}: demo.steps[{i}].walk_to.max_speed: give 3 positive values [vx, vy, yaw rate]")


def _object_frame(env: SimEnv, name: str) -> tuple[np.ndarray, float]:
    """Position and yaw of an entity or a fixture's moving part (e.g. a button)."""
    body = mj_id(env.model, "body", name)
    return env.data.xpos[body].copy(), quat_yaw(env.data.xquat[body])


def run_demo(env: SimEnv, cfg, path, cfg_dict: dict, seed: int | None) -> DemoResult:
    """Reset ``env`` (``seed`` None: the nominal layout), run the task's script and record it
    to the MCAP episode ``path`` (written atomically, also when the script fails)."""
    task = env.scene.task
    where = f"tasks/{task.name}.yaml"
    parts = {b.name for e in [*task.fixtures, *task.objects] for b in e.bodies}
    check_steps(task.demo.steps, where, set(env.scene.entities) | parts)
    if not task.demo.steps:
        raise ConfigError(f"{where}: demo.steps: the task declares no scripted demonstration")
    env.reset(seed)
    meta = episode_meta(
        env, cfg_dict, -1 if seed is None else seed, extra={"stage": "source_demo", "source": "scripted"}
    )
    with EpisodeWriter(path, meta, mjcf=env.scene.xml) as writer:
        return _execute(env, cfg, writer)


def _execute(env: SimEnv, cfg, writer: EpisodeWriter) -> DemoResult:
    task = env.scene.task
    evaluator = SuccessEvaluator(env.scene)
    evaluator.reset(env.data)
    controller = WholeBodyController(env, ControllerConfig.of(cfg))
    rec = RateRecorder(writer, env, lambda: controller.action.to_vector(), lambda e: evaluator.update(e.data))
    controller.on_tick.append(rec)
    rec(env)  # the initial state
    phases, t0 = [], env.time
    status, reason = "done", ""
    for i, step in enumerate(task.demo.steps):
        start = rec.frames
        result = _run_step(controller, env, step)
        phases.append({"label": step.label, "kind": next(k for k in KINDS if getattr(step, k) is not None),
                       "start_frame": start, "end_frame": max(start, rec.frames - 1),
                       "status": result.status, "details": result.details})  # fmt: skip
        if not result.ok:
            status, reason = (
                result.status,
                f"demo.steps[{i}] ({step.label or phases[-1]['kind']}): {result.reason}",
            )
            break
        if env.time - t0 > task.demo.timeout_s:
            status, reason = "timeout", f"script longer than demo.timeout_s = {task.demo.timeout_s}"
            break
    success = evaluator.result()
    meta = writer.meta
    meta.extra.update(script=phases, success_ever=success.ever, success_final=success.final,
                      demo_status=status, demo_reason=reason)  # fmt: skip
    return DemoResult(success.ever and status == "done", status, reason, env.time - t0, phases)


def _run_step(c: WholeBodyController, env: SimEnv, step: DemoStep):
    if step.walk_to is not None:
        w = step.walk_to
        pos, yaw = _object_frame(env, w.object)
        goal = pos + rotate_z(np.array([w.pos[0], w.pos[1], 0.0]), yaw)
        speed = None if w.max_speed is None else [float(v) for v in w.max_speed]  # this walk only
        return c.walk_to(float(goal[0]), float(goal[1]), yaw + math.radians(w.yaw_deg), timeout_s=30.0,
                         max_speed=speed)  # fmt: skip
    if step.reach is not None:
        pos, yaw = _object_frame(env, step.reach.object)
        frame = yaw_mat(yaw)
        orient = step.reach.orient or {}
        targets = [PalmTarget(site, pos + rotate_z(np.asarray(p, float), yaw),
                              frame @ euler_deg_mat(orient[site]) if site in orient else None)
                   for site, p in step.reach.palms.items()]  # fmt: skip
        return c.reach(targets, tolerance=step.reach.tolerance)
    if step.move is not None:
        r = env.scene.robot

        def start(site: str) -> np.ndarray:  # from the last target: a squeeze stays a squeeze
            measured = env.data.site_xpos[r.palm_site_ids[site_side(site)]]
            return c.palm_targets.get(site, measured)

        targets = [PalmTarget(site, start(site) + np.asarray(d), c.palm_rot_targets.get(site))
                   for site, d in step.move.palms.items()]  # fmt: skip
        return c.reach(targets, tolerance=step.move.tolerance)
    if step.grasp is not None:
        c.action.grasp[:] = [step.grasp.left, step.grasp.right]
        return c.stand(0.2)
    return c.stand(float(step.hold))
