"""How a controller motion (walk, reach, follow, hold) ended."""

from __future__ import annotations

from enum import StrEnum


class MotionStatus(StrEnum):
    done = "done"
    fell = "fell"
    collided = "collided"
    timeout = "timeout"
    unreachable = "unreachable"  # no IK solution within tolerance


DONE, FELL, COLLIDED, TIMEOUT, UNREACHABLE = MotionStatus
