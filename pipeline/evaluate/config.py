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
class ExecutionConfig:
    """How a checkpoint policy's action chunks become the actions of the steps."""

    # receding: the policy's own queue (the first n_action_steps of each chunk, then a new
    # chunk); ensemble: a chunk every step, each step's action the weighted mean of every chunk
    # that predicted it (ACT's temporal ensembling, LeRobot's ACTTemporalEnsembler).
    mode: str = MISSING
    ensemble_coeff: float = MISSING  # w_i = exp(-coeff * i), i = 0 the oldest chunk
    # The generated demos' grasp signals are 0 or 1: a predicted one is snapped to 1 from this
    # value on, to 0 below it (null: passed as predicted, the adhesion scaled by it).
    grasp_threshold: float | None = MISSING
    # The demos' walk command [vx, vy, yaw_rate] is zero (standing) or has a component of at
    # least ~0.035 m/s or rad/s: a predicted one with every component below this is zero, so a
    # policy's residual does not make the robot step where the demos stand (null: as predicted).
    stand_threshold: float | None = MISSING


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
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    video: VideoConfig = field(default_factory=VideoConfig)
