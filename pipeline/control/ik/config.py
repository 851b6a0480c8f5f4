"""Schema of ``conf/control/ik``."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class IKConfig:
    """Whole-body IK settings (fields added with the solver)."""
