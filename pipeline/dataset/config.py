"""Schema of ``conf/render``: how recorded episodes are rendered into a dataset (the
``render_dataset`` group and ``generate_demos.render`` both compose it)."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class RenderConfig:
    cameras: list[str] = MISSING  # the scene's cameras, one image stream each
    image_height: int = MISSING  # px
    image_width: int = MISSING  # px
    use_videos: bool = MISSING  # LeRobot video features (else images)


@dataclass
class ExportGrootConfig:
    """``export_groot``: a LeRobot v3 dataset of the task as Isaac-GR00T's LeRobot v2.1 layout."""

    source_stage: str = MISSING  # artifacts/<task>/<source_stage>/lerobot
    vcodec: str = MISSING  # PyAV encoder of the per-episode mp4 files
