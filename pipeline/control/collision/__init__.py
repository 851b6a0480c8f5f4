"""Sphere collision model: spheres fitted to every collision geom, batched checks of robot
configurations and paths against the world and the robot itself (see docs/control.md)."""

from __future__ import annotations

from pipeline.control.collision.checker import CollisionChecker
from pipeline.control.collision.config import CollisionConfig
from pipeline.control.collision.path import PathResult
from pipeline.control.collision.result import CollisionResult
from pipeline.control.collision.scene import checker_for_scene, robot_qpos

__all__ = [
    "CollisionChecker",
    "CollisionConfig",
    "CollisionResult",
    "PathResult",
    "checker_for_scene",
    "robot_qpos",
]
