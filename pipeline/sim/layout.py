"""Sampling a task's initial layout: entity poses and the robot's base pose."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pipeline.errors import ConfigError
from pipeline.spatial import rotate_z
from pipeline.task.schema import EntitySpec, Randomization, TaskConfig


@dataclass
class PlanarPose:
    pos: np.ndarray  # world xyz
    yaw: float  # rad


def _offset(rand: Randomization, rng: np.random.Generator, nominal: bool) -> tuple[np.ndarray, float]:
    if nominal:
        return np.zeros(3), 0.0
    d = np.array([rng.uniform(*rand.x), rng.uniform(*rand.y), rng.uniform(*rand.z)])
    return d, math.radians(rng.uniform(*rand.yaw_deg))


def sample_layout(task: TaskConfig, rng: np.random.Generator | None) -> dict[str, PlanarPose]:
    """Poses of all fixtures and objects, in declaration order (``rng=None``: nominal).

    An entity placed ``relative_to: other/site`` starts from that site's world position (the
    other entity's sampled pose applied to the site) and adds its offset in world axes.
    """
    poses: dict[str, PlanarPose] = {}
    sites = {
        f"{e.name}/{s.name}": (e.name, np.asarray(s.pos, float))
        for e in [*task.fixtures, *task.objects]
        for s in e.sites
    }
    for entity in [*task.fixtures, *task.objects]:
        poses[entity.name] = _place(entity, poses, sites, rng, task.name)
    return poses


def _place(entity: EntitySpec, poses, sites, rng, task_name: str) -> PlanarPose:
    base = np.zeros(3)
    ref = entity.placement.relative_to
    if ref is not None:
        if ref not in sites or sites[ref][0] not in poses:
            raise ConfigError(
                f"tasks/{task_name}.yaml: {entity.name}.placement.relative_to: '{ref}' is not a "
                f"site of an entity declared before it"
            )
        owner, local = sites[ref]
        base = poses[owner].pos + rotate_z(local, poses[owner].yaw)
    d, dyaw = _offset(entity.randomize, rng, rng is None)
    pos = base + np.asarray(entity.placement.pos, float) + d
    return PlanarPose(pos=pos, yaw=math.radians(entity.placement.yaw_deg) + dyaw)


def sample_robot_pose(task: TaskConfig, rng: np.random.Generator | None) -> PlanarPose:
    start = task.robot
    d, dyaw = _offset(start.randomize, rng, rng is None)
    pos = np.array([start.pos[0] + d[0], start.pos[1] + d[1], 0.0])
    return PlanarPose(pos=pos, yaw=math.radians(start.yaw_deg) + dyaw)


def apply_entity_pose(scene, qpos: np.ndarray, name: str, pose: PlanarPose) -> None:
    """Objects move through their free joint (in ``qpos``); fixtures through the model's
    body pose (they have no joint), which is why episodes record the layout."""
    from pipeline.spatial import yaw_quat

    ent = scene.entities[name]
    quat = yaw_quat(pose.yaw)
    if ent.free_qpos_adr is not None:
        qpos[ent.free_qpos_adr : ent.free_qpos_adr + 3] = pose.pos
        qpos[ent.free_qpos_adr + 3 : ent.free_qpos_adr + 7] = quat
    else:
        scene.model.body_pos[ent.body_id] = pose.pos
        scene.model.body_quat[ent.body_id] = quat
