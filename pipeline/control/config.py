"""Schema of ``conf/control`` (one sub-group per controller concern) and of ``conf/scene_check``
(the home pose held under joint PD: :func:`pipeline.control.stand.run_stand`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from pipeline.checks import positive
from pipeline.control.collision.config import CollisionConfig
from pipeline.control.facade.config import FacadeConfig
from pipeline.control.ik.config import IKConfig
from pipeline.control.locomotion.config import LocomotionConfig


@dataclass
class ControlConfig:
    locomotion: LocomotionConfig = field(default_factory=LocomotionConfig)
    collision: CollisionConfig = field(default_factory=CollisionConfig)
    ik: IKConfig = field(default_factory=IKConfig)
    facade: FacadeConfig = field(default_factory=FacadeConfig)


@dataclass
class SceneCheckConfig:
    """``scene_check``: build the task scene and hold the home pose under joint PD."""

    episodes: int = positive()
    duration_s: float = positive()
    # The robot counts as standing while the pelvis stays above this height and the
    # torso tilt below max_tilt_deg.
    min_pelvis_height: float = MISSING
    max_tilt_deg: float = MISSING
