"""Trial seeds, shards and initial states: trial i's seed depends only on (task, i), so any
split of the trials over workers or shards generates the same episodes, and anything that
resets episode i with ``initial_state`` (the evaluation harness) starts where trial i did."""

from __future__ import annotations

import hashlib
import math

import mujoco
import numpy as np

from pipeline.spatial import yaw_quat


def trial_seed(task: str, trial: int) -> int:
    return int.from_bytes(hashlib.sha256(f"{task}:{trial}".encode()).digest()[:4], "little")


def shard_trials(max_trials: int, shard: int, num_shards: int) -> list[int]:
    if not 0 <= shard < num_shards:
        raise ValueError(f"shard {shard} not in [0, {num_shards})")
    return list(range(shard, max_trials, num_shards))


def initial_state(env, init_noise, seed: int) -> np.random.Generator:
    """Reset ``env`` with the task's randomization for ``seed``, then perturb the robot by
    ``init_noise`` (joint, base_xy, base_yaw_deg; generate_demos' ``init_noise``). Returns the
    generator, drawn from as a trial draws from it, for what the trial samples next."""
    rng = np.random.default_rng(seed)
    n, r = init_noise, env.scene.robot
    env.reset(seed)
    q = env.data.qpos
    a = r.base_qpos_adr
    q[r.qpos_adr] += rng.uniform(-n.joint, n.joint, size=len(r.qpos_adr))
    q[a : a + 2] += rng.uniform(-n.base_xy, n.base_xy, size=2)
    yaw = math.atan2(2 * (q[a + 3] * q[a + 6]), 1 - 2 * q[a + 6] ** 2)
    q[a + 3 : a + 7] = yaw_quat(yaw + math.radians(rng.uniform(-n.base_yaw_deg, n.base_yaw_deg)))
    mujoco.mj_forward(env.model, env.data)
    return rng
