"""Schema of ``conf/control/locomotion``."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class LocomotionConfig:
    """Lower-body controller settings (fields added with the controller)."""
