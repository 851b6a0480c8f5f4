"""What a facade motion reports: how it ended (``pipeline.control.status``), with the reason."""

from __future__ import annotations

from dataclasses import dataclass, field

from pipeline.control.status import DONE


@dataclass
class MotionResult:
    status: str
    reason: str = ""
    duration_s: float = 0.0
    details: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == DONE
