"""render_dataset: replay the scene_check episodes kinematically and write them as a LeRobot
v3 dataset (observation.state, observation.images.*, action, task) at sim.dataset_hz.

    python -m stages.render_dataset task=box_lift profile=smoke
"""

from __future__ import annotations

import time

import numpy as np
from tqdm import tqdm

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.errors import MissingArtifactError, require_dir
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.robot.action import ACTION_NAMES
from pipeline.robot.observation import state_names
from pipeline.sim.env import SimEnv
from pipeline.sim.replay import replay_frames
from pipeline.sim.scene import build_scene
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    rd = cfg.render_dataset
    src = require_dir(paths.scene_check.episodes, "scene_check episodes")
    files = sorted(src.glob("*.mcap"))
    if not files:
        raise MissingArtifactError(src, "no episodes (run scene_check first: dvc repro)")
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    shape = (rd.image_height, rd.image_width)
    features = features_for(
        state_names(scene.robot.joint_names),
        ACTION_NAMES,
        dict.fromkeys(rd.cameras, shape),
        video=rd.use_videos,
    )
    out = paths.render_dataset
    frames_total, render_s = 0, 0.0
    with LeRobotWriter(
        out.dataset,
        paths.dataset_repo_id("render_dataset"),
        cfg.sim.dataset_hz,
        features,
        use_videos=rd.use_videos,
    ) as writer:
        for _i, path in enumerate(tqdm(files, desc=f"render_dataset {cfg.task.name}", unit="ep")):
            episode = read_episode(path)
            t0 = time.perf_counter()
            rows = list(
                replay_frames(
                    env,
                    episode,
                    str(path),
                    cfg.sim.dataset_hz,
                    rd.cameras,
                    rd.image_width,
                    rd.image_height,
                )
            )
            render_s += time.perf_counter() - t0
            frames = {
                "observation.state": np.stack([r.state for r in rows]).astype(np.float32),
                "action": np.stack([r.action for r in rows]).astype(np.float32),
                **{f"observation.images.{c}": np.stack([r.images[c] for r in rows]) for c in rd.cameras},
            }
            prompts = cfg.task.prompts
            writer.add_episode(frames, task=prompts[episode.meta.seed % len(prompts)])
            frames_total += len(rows)
    env.close()
    write_json_atomic(out.stats, {
        "task": cfg.task.name,
        "episodes": len(files),
        "frames": frames_total,
        "cameras": list(rd.cameras),
        "rendered_frames_per_s": frames_total * len(rd.cameras) / render_s if render_s else None,
    })  # fmt: skip
    print(f"render_dataset {cfg.task.name}: {len(files)} episodes, {frames_total} frames")


if __name__ == "__main__":
    run_stage("render_dataset", run)
