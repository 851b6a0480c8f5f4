"""The collision checker of a built ``Scene``, and robot configurations as full ``qpos``."""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.control.collision.checker import CollisionChecker
from pipeline.control.collision.config import CollisionConfig
from pipeline.sim.scene import Scene


def checker_for_scene(scene: Scene, cfg: CollisionConfig, data: mujoco.MjData | None = None) -> CollisionChecker:
    """Checker for ``scene``'s robot; entity names (``table``, ``box``) work in
    ``allow_contact``/``shrink``. ``data``: the world state (e.g. ``SimEnv.data`` after reset);
    ``None``: the nominal layout."""
    if data is None:
        from pipeline.sim.env import SimEnv  # the nominal layout is the env's to place

        env = SimEnv(scene)
        env.reset(None)
        data = env.data
    entities = {name: e.subtree_body_ids for name, e in scene.entities.items()}
    return CollisionChecker(scene.model, scene.robot.body_ids, cfg, entities=entities, data=data)


def robot_qpos(
    template: np.ndarray, scene: Scene, joints: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray
) -> np.ndarray:
    """Full (B, nq) qpos from 29 joint angles (B, 29), base positions (B, 3) and wxyz base
    quaternions (B, 4); everything else (objects) from ``template``."""
    joints = np.atleast_2d(joints)
    qpos = np.tile(template, (len(joints), 1))
    a = scene.robot.base_qpos_adr
    qpos[:, scene.robot.qpos_adr] = joints
    qpos[:, a : a + 3] = base_pos
    qpos[:, a + 3 : a + 7] = base_quat
    return qpos
