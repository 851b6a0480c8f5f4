"""Schema of ``conf/control``: one sub-group per controller concern."""

from __future__ import annotations

from dataclasses import dataclass, field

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
