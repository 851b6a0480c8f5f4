"""Schema of ``conf/source_demo``: where the task's one source demonstration comes from."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from omegaconf import MISSING

from pipeline.checks import at_least


class SourceKind(StrEnum):
    scripted = "scripted"  # the task's demo: script, executed in physics by the controller facade
    npz = "npz"  # a retargeted whole-body motion (mjlab motion-tracking npz), kinematic
    lerobot = "lerobot"  # an episode of a LeRobot v3 dataset written by hoiforge, kinematic


@dataclass
class SourceDemoConfig:
    """``source_demo``: the task's one source demonstration, from the configured source."""

    kind: SourceKind = MISSING
    path: str | None = None  # npz file or LeRobot dataset folder (npz / lerobot)
    episode_index: int = at_least(0, 0)  # lerobot
    object: str | None = None  # task object an npz object track belongs to
    seed: int | None = None  # layout seed for scripted demos; None: the nominal layout

    def check(self) -> dict[str, str]:
        if self.kind != SourceKind.scripted and not self.path:
            return {"path": f"kind '{self.kind}' needs a path (npz file or LeRobot dataset folder)"}
        return {}
