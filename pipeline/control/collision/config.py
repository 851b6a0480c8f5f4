"""Schema of ``conf/control/collision``."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class CollisionConfig:
    """Sphere collision model settings (fields added with the model)."""
