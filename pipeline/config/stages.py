"""Config schemas of the stages (one dataclass per stage group in ``conf/``)."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class SceneCheckConfig:
    """``scene_check``: build the task scene and hold the home pose under joint PD."""

    episodes: int = MISSING
    duration_s: float = MISSING
    # The robot counts as standing while the pelvis stays above this height and the
    # torso tilt below max_tilt_deg.
    min_pelvis_height: float = MISSING
    max_tilt_deg: float = MISSING


@dataclass
class RenderDatasetConfig:
    """``render_dataset``: replay recorded episodes and write a LeRobot dataset."""

    cameras: list[str] = MISSING
    image_height: int = MISSING
    image_width: int = MISSING
    use_videos: bool = MISSING
