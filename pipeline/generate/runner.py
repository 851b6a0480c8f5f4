"""A task's ``TrialRunner`` built from the root config and the annotated source demo: the
scene's environment, the skill plans and DAG, the source's grasp and state streams and,
with ``generate_demos.collision_check``, the walk's world-only collision checker."""

from __future__ import annotations

import dataclasses

from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.skills_file import read_skills
from pipeline.generate.adapt import plans_from_skills
from pipeline.generate.trial import TrialRunner
from pipeline.sim.env import SimEnv
from pipeline.sim.scene import build_scene
from pipeline.task.dag import build_dag


def build_runner(cfg, skills_path: str, source_path: str) -> TrialRunner:
    """The runner of ``cfg``'s task from its ``skills.json`` and annotated source episode
    (paths as strings: a worker process builds its own from them)."""
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    env.reset(None)
    doc = read_skills(skills_path)
    dag = build_dag(cfg.task.skills, f"tasks/{cfg.task.name}.yaml")
    source = read_episode(source_path)
    checker = None
    if cfg.generate_demos.collision_check:
        from pipeline.control.collision.checker import CollisionChecker

        entities = {n: e.subtree_body_ids for n, e in scene.entities.items()}
        # The walk slides the current pose along the path: only the world can collide with it.
        world_only = dataclasses.replace(cfg.control.collision, self_collision=False)
        checker = CollisionChecker(scene.model, scene.robot.body_ids, world_only, entities, env.data)
    return TrialRunner(env, cfg, cfg.generate_demos, plans_from_skills(doc), dag,
                       source.streams["/action"], cfg.sim.state_hz, checker,
                       source.streams.get("/state/qpos"))  # fmt: skip
