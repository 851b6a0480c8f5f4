"""The generated dataset: accepted trials, in dataset order, replayed (no physics) through
the cameras into MCAP episodes with frames and one LeRobot v3 dataset."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.episode import ImageStream
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.control.action import ACTION_NAMES
from pipeline.control.observation import state_names
from pipeline.sim.env import SimEnv
from pipeline.sim.replay import replay_frames


def write_dataset(
    env: SimEnv,
    sources: list[Path],
    episodes_dir: Path,
    episode_path,
    dataset: Path,
    repo_id: str,
    render,
    rate_hz: float,
    prompts: list[str],
) -> dict:
    """Render every source episode, write it with frames and add it to the LeRobot dataset.
    Returns rendering statistics."""
    shape = (render.image_height, render.image_width)
    features = features_for(state_names(env.scene.robot.joint_names), ACTION_NAMES,
                            dict.fromkeys(render.cameras, shape), video=render.use_videos)  # fmt: skip
    frames_total, render_s = 0, 0.0
    with (
        atomic_path(episodes_dir) as tmp_dir,
        LeRobotWriter(dataset, repo_id, int(rate_hz), features, use_videos=render.use_videos) as writer,
    ):
        tmp_dir.mkdir(parents=True)
        for k, src in enumerate(tqdm(sources, desc="render demos", unit="ep")):
            episode = read_episode(src)
            t0 = time.perf_counter()
            rows = list(replay_frames(env, episode, str(src), rate_hz, render.cameras,
                                      render.image_width, render.image_height))  # fmt: skip
            render_s += time.perf_counter() - t0
            times = np.array([r.t for r in rows])
            for cam in render.cameras:
                episode.images[cam] = ImageStream(times, np.stack([r.images[cam] for r in rows]), cam)
            episode.meta.extra["dataset_index"] = k
            write_episode(tmp_dir / Path(episode_path(k)).name, episode, image_format="jpeg")
            writer.add_episode({
                "observation.state": np.stack([r.state for r in rows]).astype(np.float32),
                "action": np.stack([r.action for r in rows]).astype(np.float32),
                **{f"observation.images.{c}": np.stack([r.images[c] for r in rows]) for c in render.cameras},
            }, task=prompts[episode.meta.seed % len(prompts)])  # fmt: skip
            frames_total += len(rows)
    return {"frames": frames_total, "render_s": render_s,
            "rendered_frames_per_s": frames_total * len(render.cameras) / render_s if render_s else None}  # fmt: skip
