"""One episode of a LeRobot v3 dataset the project wrote, as a kinematic MCAP episode.

The dataset holds ``observation.state`` (``pipeline/robot/observation.py``) and ``action``
(``pipeline/robot/action.py``) at the dataset rate, not the full simulation state. The
importer rebuilds the robot's qpos from it: joint angles and pelvis height directly, roll and
pitch from the gravity direction, yaw and planar position by integrating the recorded base
velocities from the task's start pose. Objects stay at the task's nominal layout (the dataset
does not carry them). Imports are flagged ``kinematic`` and ``reconstructed``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from pipeline.artifacts.episode import Episode, EpisodeMeta, Stream
from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.lerobot_io import open_lerobot_dataset
from pipeline.paths import portable
from pipeline.robot.action import ACTION_DIM, ACTION_NAMES
from pipeline.sim.recorder import ACTION, CTRL, QPOS, QVEL, qpos_names, qvel_names
from pipeline.spatial import rotate_z, yaw_quat

STATE_DIM = 70


def _quat_from_gravity_yaw(gravity: np.ndarray, yaw: float) -> np.ndarray:
    """Base orientation (wxyz) whose frame sees world-down as ``gravity`` and has ``yaw``."""
    gx, gy, gz = gravity / np.linalg.norm(gravity)
    pitch = math.asin(max(-1.0, min(1.0, gx)))
    roll = math.atan2(-gy, -gz)
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    q_rp = np.array([cr * cp, sr * cp, cr * sp, -sr * sp])  # R = Ry(pitch) Rx(roll)
    qy = yaw_quat(yaw)
    w1, x1, y1, z1 = qy
    w2, x2, y2, z2 = q_rp
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])  # fmt: skip


def import_lerobot_episode(root: str | Path, episode_index: int, scene, meta: EpisodeMeta) -> Episode:
    """Read ``episode_index`` of the dataset at ``root`` into an episode on ``scene``."""
    ds = open_lerobot_dataset(root)
    if not 0 <= episode_index < ds.meta.total_episodes:
        raise ArtifactError(root, f"episode {episode_index} out of range (0..{ds.meta.total_episodes - 1})")
    for key, dim in (("observation.state", STATE_DIM), ("action", ACTION_DIM)):
        if key not in ds.features or tuple(ds.features[key]["shape"]) != (dim,):
            raise ArtifactError(root, f"feature '{key}' missing or not {dim}-D: not a hoiforge dataset")
    start = int(ds.meta.episodes["dataset_from_index"][episode_index])
    stop = int(ds.meta.episodes["dataset_to_index"][episode_index])
    hf = ds.hf_dataset.select(range(start, stop)).with_format("numpy")
    state = np.stack(hf["observation.state"]).astype(np.float64)
    action = np.stack(hf["action"]).astype(np.float64)
    fps = float(ds.meta.fps)
    r, n = scene.robot, len(state)
    t = np.arange(n) / fps
    qpos = np.tile(scene.home_qpos, (n, 1))
    qvel = np.zeros((n, scene.model.nv))
    a, v = r.base_qpos_adr, r.base_dof_adr
    xy, yaw = scene.home_qpos[a : a + 2].copy(), 0.0
    for k in range(n):
        s = state[k]
        qpos[k, r.qpos_adr] = s[:29]
        qvel[k, r.dof_adr] = s[29:58]
        qpos[k, a : a + 2] = xy
        qpos[k, a + 2] = s[67]
        qpos[k, a + 3 : a + 7] = _quat_from_gravity_yaw(s[58:61], yaw)
        world_lin = rotate_z(s[64:67], yaw)
        qvel[k, v : v + 3], qvel[k, v + 3 : v + 6] = world_lin, s[61:64]
        xy = xy + world_lin[:2] / fps
        yaw += s[63] / fps  # base-frame yaw rate ~ world yaw rate for a near-upright base
    meta.kinematic = True
    meta.extra |= {"source": "lerobot", "dataset": portable(root), "episode_index": episode_index,
                   "reconstructed": "base pose integrated from velocities; objects nominal"}  # fmt: skip
    ctrl = np.zeros((n, scene.model.nu))
    for side, col in (("left", 68), ("right", 69)):
        ctrl[:, r.adhesion_ids[side]] = state[:, col]
    return Episode(meta=meta, mjcf=scene.xml, streams={
        QPOS: Stream(t, qpos, qpos_names(scene.model)),
        QVEL: Stream(t, qvel, qvel_names(scene.model)),
        CTRL: Stream(t, ctrl, [f"act{i}" for i in range(scene.model.nu)]),
        ACTION: Stream(t, action, ACTION_NAMES),
    })  # fmt: skip
