"""Kinematic replay of recorded episodes (no physics): camera frames and dataset rows from
recorded states, so rendering is spent only on episodes worth keeping."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.artifacts.episode import Episode
from pipeline.artifacts.errors import ArtifactError
from pipeline.robot.observation import proprioception
from pipeline.sim.env import SimEnv
from pipeline.sim.layout import PlanarPose
from pipeline.sim.recorder import ACTION, CTRL, QPOS, QVEL


@dataclass
class ReplayFrame:
    t: float
    state: np.ndarray  # observation.state
    action: np.ndarray  # hybrid action
    images: dict[str, np.ndarray]  # camera -> RGB uint8


def replay_frames(
    env: SimEnv,
    episode: Episode,
    source: str,
    rate_hz: float,
    cameras: list[str],
    width: int,
    height: int,
) -> Iterator[ReplayFrame]:
    """Frames at ``rate_hz`` from a recorded episode (nearest recorded state per frame)."""
    if episode.meta.model_hash != env.scene.model_hash:
        raise ArtifactError(
            source,
            "recorded with a different scene (model_hash differs); re-run the stage that wrote it",
        )
    for topic in (QPOS, QVEL, CTRL, ACTION):
        if topic not in episode.streams:
            raise ArtifactError(source, f"episode has no {topic} stream")
    qpos, qvel, ctrl, act = (episode.streams[k] for k in (QPOS, QVEL, CTRL, ACTION))
    layout = episode.meta.extra.get("layout", {})
    qbuf = env.data.qpos.copy()
    for name, pose in layout.items():
        env.set_entity_pose(qbuf, name, PlanarPose(np.asarray(pose["pos"]), float(pose["yaw"])))
    times = np.arange(0.0, qpos.t[-1] + 1e-9, 1.0 / rate_hz)
    for t in times:
        i = _nearest(qpos.t, t)
        env.data.qpos[:] = qpos.data[i]
        env.data.qvel[:] = qvel.data[_nearest(qvel.t, t)]
        env.data.ctrl[:] = ctrl.data[_nearest(ctrl.t, t)]
        mujoco.mj_forward(env.model, env.data)
        state = proprioception(env.data.qpos, env.data.qvel, env.data.ctrl, env.scene)
        images = {cam: env.render(cam, width, height) for cam in cameras}
        yield ReplayFrame(float(t), state, act.data[_nearest(act.t, t)], images)


def _nearest(times: np.ndarray, t: float) -> int:
    i = int(np.searchsorted(times, t))
    if i >= len(times):
        return len(times) - 1
    if i > 0 and t - times[i - 1] < times[i] - t:
        return i - 1
    return i
