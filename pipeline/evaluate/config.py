"""Schema of ``conf/evaluate``."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class VideoConfig:
    """The first ``count`` rollouts as MP4, one file per camera, at the dataset rate."""

    count: int = MISSING
    cameras: list[str] = MISSING
    width: int = MISSING
    height: int = MISSING


@dataclass
class EvaluateConfig:
    """``evaluate``: closed-loop rollouts of one policy on the selected task.

    Episode ``i`` (``first_episode`` .. ``first_episode + episodes - 1``) starts from
    generate_demos' trial ``i``'s initial state: the same seed, the task's randomization and
    ``generate_demos.init_noise`` (pipeline/generate/seeds.py).
    """

    policy: str = MISSING  # a registered policy type (pipeline/evaluate/policies.py)
    # A LeRobot pretrained_model/ folder; null: train_policy's output for ``policy``.
    checkpoint: str | None = MISSING
    episodes: int = MISSING
    first_episode: int = MISSING
    horizon_s: float | None = MISSING  # null: the task's horizon_s
    num_workers: int = MISSING
    device: str = MISSING
    allow_other_task: bool = MISSING
    video: VideoConfig = field(default_factory=VideoConfig)
