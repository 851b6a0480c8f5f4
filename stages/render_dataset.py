"""render_dataset: replay the scene_check episodes kinematically and write them as a LeRobot
v3 dataset (observation.state, observation.images.*, action, task) at sim.dataset_hz.

    python -m stages.render_dataset task=box_lift profile=smoke
"""

from __future__ import annotations

import functools

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.errors import MissingArtifactError, require_dir
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.dataset.writer import make_env, write_dataset
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    rd, out = cfg.render_dataset, paths.render_dataset
    src = require_dir(paths.scene_check.episodes, "scene_check episodes")
    files = sorted(src.glob("*.mcap"))
    if not files:
        raise MissingArtifactError(src, "no episodes (run scene_check first: dvc repro)")
    repo_id = paths.dataset_repo_id("render_dataset")
    render = write_dataset(functools.partial(make_env, cfg), files, out.dataset, repo_id, rd, cfg.sim.dataset_hz,
                           cfg.task.prompts, desc=f"render_dataset {cfg.task.name}")  # fmt: skip
    write_json_atomic(out.stats, {
        "task": cfg.task.name,
        "episodes": len(files),
        "frames": render["frames"],
        "cameras": list(rd.cameras),
        "rendered_frames_per_s": render["rendered_frames_per_s"],
    })  # fmt: skip
    print(f"render_dataset {cfg.task.name}: {len(files)} episodes, {render['frames']} frames")


if __name__ == "__main__":
    run_stage("render_dataset", run)
