"""Resolving configured episode sources to MCAP files through :mod:`pipeline.artifacts.paths`."""

from __future__ import annotations

from pathlib import Path

from pipeline.artifacts.errors import MissingArtifactError
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.hoi.config import EpisodeSource


def train_sources(task: str, source_stage: str, extra: list[EpisodeSource]) -> list[EpisodeSource]:
    """The episode sources of ``train_dit``: the selected task's ``source_stage`` episodes first
    (what ``dvc.yaml`` tracks), then ``extra`` in order, each {task, stage} once."""
    out: list[EpisodeSource] = []
    for src in [EpisodeSource(task, source_stage), *extra]:
        if (src.task, src.stage) not in {(s.task, s.stage) for s in out}:
            out.append(EpisodeSource(src.task, src.stage))
    return out


def episode_files(root: Path, source: EpisodeSource) -> list[Path]:
    """The sorted episode files of ``source`` under the artifacts ``root``."""
    paths = ArtifactPaths(Path(root), source.task)
    stage = getattr(paths, source.stage, None)
    if stage is None or not hasattr(stage, "episodes"):
        raise ValueError(f"conf/train_dit: source stage '{source.stage}' writes no episodes")
    folder = stage.episodes
    files = sorted(folder.glob("*.mcap")) if folder.is_dir() else []
    if not files:
        raise MissingArtifactError(
            folder,
            f"missing input episodes of task '{source.task}'; run `python -m stages.{source.stage} "
            f"task={source.task}` (or dvc repro)",
        )
    return files
