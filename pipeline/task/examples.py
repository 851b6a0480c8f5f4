"""Constructed example states of a task (``examples:`` in the task YAML).

An example starts from the nominal reset (``env.reset(None)``) and changes only what it lists:
the robot's base and joint angles, task joints, then the objects in the order listed. An
object ``relative_to`` a site is placed at that site's world position plus ``pos`` (world
axes), with the robot and the objects listed before it already moved; this keeps "held in the
right palm" examples valid when the robot model changes. The success predicate must evaluate
to the example's ``success`` on the result (see ``tests/pipeline/task/test_benchmark_tasks.py``).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pipeline.errors import ConfigError
from pipeline.spatial import euler_deg_quat, mj_id, yaw_quat
from pipeline.task.schema import ExamplePose, TaskExample


def apply_example(env, example: TaskExample) -> None:
    """Set ``env`` (a ``SimEnv`` just reset with ``seed=None``) to an example state and run
    ``mj_forward``. Errors name the task file, the example and the unknown name."""
    scene, m, d = env.scene, env.model, env.data
    where = f"tasks/{scene.task.name}.yaml: example '{example.name}'"
    r = scene.robot
    a = r.base_qpos_adr
    if example.robot.pos is not None:
        d.qpos[a : a + 2] = example.robot.pos
    if example.robot.yaw_deg is not None:
        d.qpos[a + 3 : a + 7] = yaw_quat(math.radians(example.robot.yaw_deg))
    for name, value in example.robot.joints.items():
        if name not in r.joint_names:
            raise ConfigError(f"{where}: unknown robot joint '{name}'")
        d.qpos[r.qpos_adr[r.joint_names.index(name)]] = value
    for name, value in example.joints.items():
        d.qpos[m.jnt_qposadr[mj_id(m, "joint", name, where=f"{where}: joints")]] = value
    d.qvel[:] = 0.0
    for name, pose in example.objects.items():
        ent = scene.entities.get(name)
        if ent is None or ent.free_qpos_adr is None:
            raise ConfigError(f"{where}: '{name}' is not an object of the task")
        mujoco.mj_kinematics(m, d)
        q, v = ent.free_qpos_adr, ent.free_dof_adr
        d.qpos[q : q + 3] = _position(m, d, pose, where)
        d.qpos[q + 3 : q + 7] = _orientation(pose)
        d.qvel[v : v + 3] = pose.lin_vel
        d.qvel[v + 3 : v + 6] = pose.ang_vel
    mujoco.mj_forward(m, d)


def _position(m, d, pose: ExamplePose, where: str) -> np.ndarray:
    pos = np.asarray(pose.pos, dtype=float)
    if pose.relative_to is None:
        return pos
    return d.site_xpos[mj_id(m, "site", pose.relative_to, where=f"{where}: relative_to")] + pos


def _orientation(pose: ExamplePose) -> np.ndarray:
    if pose.euler_deg is not None:
        return euler_deg_quat(pose.euler_deg)
    return yaw_quat(math.radians(pose.yaw_deg))
