"""Schema of ``conf/report``."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class PublishedRow:
    """One published result the report shows next to this project's measurement."""

    paper: str = MISSING
    row: str = MISSING
    psr: float = MISSING  # average policy success rate over the paper's tasks
    # The evaluate/<policy> folder that measures this row on the current configuration, or
    # null: the row needs an experiment (``command``) and shows as not measured.
    policy: str | None = MISSING
    command: str = MISSING  # how to re-run the row (a DVC experiment)


@dataclass
class ReportConfig:
    """``report``: Markdown + self-contained HTML over every task's metrics under artifacts_root."""

    tasks: list[str] = MISSING  # []: every task with artifacts
    strip_frames: int = MISSING  # frames in a task's rollout strip
    published: list[PublishedRow] = field(default_factory=list)
