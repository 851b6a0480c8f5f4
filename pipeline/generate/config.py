"""Schema of ``conf/generate_demos``."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from omegaconf import MISSING

from pipeline.checks import at_least, positive
from pipeline.dataset.config import RenderConfig


@dataclass
class InitNoise:
    """Initial-state noise on top of the task's randomization (HumanoidMimicGen)."""

    joint: float = at_least(0.0)  # rad, uniform +- on every robot hinge
    base_xy: float = at_least(0.0)  # m, uniform +- on the base position
    base_yaw_deg: float = at_least(0.0)


@dataclass
class PalmFeedback:
    """Closed loop on the replayed palms: each step adds ``gain`` x (the source's measured palm
    position, adapted - the measured one) to an offset of the commanded targets, at most
    ``max_offset`` m long. ``gain=0``: the open-loop replay of the commanded poses."""

    gain: float = MISSING
    max_offset: float = MISSING


@dataclass
class StanceTolerance:
    """Arrival tolerance of the last walk before a skill (the stance it is replayed from),
    tighter than the facade's default: the replay is open loop in the stance's frame, so the
    stance's error is the palms' error."""

    position: float = MISSING  # m
    yaw_deg: float = MISSING


@dataclass
class LevelRelease:
    """Before a release inside a replayed motion, the one held object that touches something
    besides the robot and is at rest is levelled to the tilt it came to rest at in the source
    after that release: each step the grasping palms turn about its support contacts by ``gain`` x the
    measured tilt (at most ``max_angle_deg`` in all), checked every ``check_s`` until within
    ``tolerance_deg``, for at most ``max_s`` or until a check finds no progress.
    ``max_s=0``: released as replayed."""

    gain: float = MISSING
    tolerance_deg: float = MISSING
    max_angle_deg: float = MISSING
    check_s: float = MISSING
    max_s: float = MISSING


@dataclass
class GenerateConfig:
    """``generate_demos``: HumanoidMimicGen data generation in physics."""

    num_demos: int = positive()  # accepted episodes in the dataset
    max_trials: int = positive()  # give up after this many attempts
    num_workers: int = positive()  # processes
    shard: int = at_least(0)  # this job's shard (trials i with i % num_shards == shard)
    num_shards: int = positive()
    motion_noise: float = at_least(0.0)  # rad, Gaussian std on the replayed upper-body targets
    init_noise: InitNoise = field(default_factory=InitNoise)
    collision_check: bool = MISSING  # sphere-model check of the walk to the switch state
    locomotion_interleaving: bool = MISSING  # False: retarget from the start stance (DexMimicGen)
    track_orientation: bool = MISSING  # palm orientation targets too (else positions only)
    palm_feedback: PalmFeedback = field(default_factory=PalmFeedback)
    level_release: LevelRelease = field(default_factory=LevelRelease)
    settle_s: float = at_least(0.0)  # standing time after the last skill before judging
    walk_timeout_s: float = positive()
    stance_tolerance: StanceTolerance = field(default_factory=StanceTolerance)
    keep_rejected: bool = MISSING  # keep rejected trials' MCAP episodes (for debugging)
    render: RenderConfig = field(default_factory=RenderConfig)  # the accepted demos' (conf/render)

    def check(self) -> dict[str, str]:
        if self.shard >= self.num_shards:
            return {"shard": f"must be < num_shards ({self.num_shards}), got {self.shard}"}
        return {}


NOT_SHAPING = ("num_demos", "max_trials", "num_workers", "shard", "num_shards", "render", "keep_rejected")
"""``generate_demos`` keys that do not change what a trial does (counts, parallelism, output)."""


def shaping_settings(gen: GenerateConfig) -> dict:
    """The generation settings that shape a trial (a change restarts generation; each trial
    episode records them)."""
    return {k: v for k, v in dataclasses.asdict(gen).items() if k not in NOT_SHAPING}
