"""The training corpus: configured episode sources -> per-task HOI sequences, split into
training and held-out episodes, with each task's scene, object shape and prompts."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from omegaconf import OmegaConf

from pipeline.artifacts.episode import Episode, EpisodeMeta
from pipeline.artifacts.errors import ArtifactError, display_path
from pipeline.artifacts.mcap_episode import read_episode
from pipeline.hoi.config import EpisodeSource, HoiDataConfig
from pipeline.hoi.episode_io import ContactThresholds, HoiBodies, hoi_sequence_from_episode, task_of_episode
from pipeline.hoi.geometry import ObjectShape, object_body_of, object_shape
from pipeline.hoi.representation import HoiSequence
from pipeline.hoi.sources import episode_files
from pipeline.paths import TASKS_DIR
from pipeline.sim.scene import Scene, build_scene
from pipeline.task.schema import TaskConfig


@dataclass
class TaskData:
    name: str
    scene: Scene
    bodies: HoiBodies
    shape: ObjectShape
    prompts: list[str]
    train: list[HoiSequence] = field(default_factory=list)
    held_out: list[HoiSequence] = field(default_factory=list)
    held_out_meta: list[EpisodeMeta] = field(default_factory=list)
    held_out_is_train: bool = False  # a single episode is both trained on and evaluated


def load_corpus(root: Path, sources: list[EpisodeSource], data: HoiDataConfig, robot, sim) -> dict[str, TaskData]:
    """Every source's episodes as HOI sequences, grouped by task (sources may repeat a task)."""
    tasks: dict[str, TaskData] = {}
    files: dict[str, list[Path]] = {}
    for src in sources:
        files.setdefault(src.task, []).extend(episode_files(root, src))
    thresholds = ContactThresholds(data.hand_contact_m, data.foot_contact_m)
    for name, paths in files.items():
        held = held_out_indices(len(paths), data.holdout_every)
        for i, path in enumerate(paths):
            episode = read_episode(path, images=False)  # poses only
            if name not in tasks:
                task_cfg, scene = _task_scene(episode, path, robot, sim)
                body = object_body_of(task_cfg)
                tasks[name] = TaskData(name, scene, HoiBodies.from_scene(scene, body),
                                       object_shape(task_cfg, body), list(task_cfg.prompts))  # fmt: skip
            td = tasks[name]
            seq = hoi_sequence_from_episode(episode, td.bodies, td.shape, thresholds, str(path))
            if i in held:
                td.held_out.append(seq)
                td.held_out_meta.append(episode.meta)
            else:
                td.train.append(seq)
                if len(paths) == 1:
                    td.held_out, td.held_out_meta, td.held_out_is_train = [seq], [episode.meta], True
    return tasks


def _task_scene(episode: Episode, path: Path, robot, sim) -> tuple[TaskConfig, Scene]:
    """The task an episode was recorded with and its scene: from the episode's stored config,
    else (generate_demos episodes store none) the task's definition in ``tasks/``. Poses come
    from the episode either way; the scene gives forward kinematics and the object's shape, so
    a model hash other than the episode's is reported (a visual option changes it too)."""
    if episode.meta.config.get("task") is not None:
        task_cfg = task_of_episode(episode)
        return task_cfg, build_scene(robot, task_cfg, sim)
    definition = TASKS_DIR / f"{episode.meta.task}.yaml"
    if not definition.is_file():
        raise ArtifactError(path, f"stores no task config and there is no {definition.name} in tasks/")
    task_cfg = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(TaskConfig), OmegaConf.load(definition)))
    scene = build_scene(robot, task_cfg, sim)
    if episode.meta.model_hash and episode.meta.model_hash != scene.model_hash:
        print(f"warning: {display_path(path)}: recorded with a scene other than tasks/{definition.name} builds "
              "now (model_hash differs); re-run its stage if the task's bodies or geometry changed",
              file=sys.stderr)  # fmt: skip
    return task_cfg, scene


def held_out_indices(n: int, every: int) -> set[int]:
    """Episodes ``every-1, 2*every-1, ...`` (the last one when that selects none); none of a
    task with a single episode."""
    if n < 2:
        return set()
    held = {i for i in range(n) if i % every == every - 1}
    return held or {n - 1}
