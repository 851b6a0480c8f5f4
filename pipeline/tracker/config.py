"""Config schema of the ``train_tracker`` stage (``conf/train_tracker/``)."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from pipeline.checks import at_least, positive


@dataclass
class ReferenceConfig:
    """Where the clips come from and how they are cut."""

    source_stage: str = MISSING  # artifacts/<task>/<source_stage>/episodes: the training clips
    max_clips: int = at_least(0)  # 0: every episode of the source
    holdout_every: int = positive()  # episodes every-1, 2*every-1, ... are held out (evaluation only)
    extra_sets: dict[str, str] = MISSING  # evaluation set name -> episodes folder (DiT samples...)
    hand_contact_m: float = positive()  # palm within this of the object surface = hand contact
    foot_contact_m: float = positive()  # lowest sole point below this = foot contact
    tracked_bodies: list[str] = MISSING  # robot bodies of the body-tracking reward and MPKPE
    anchor_body: str = MISSING


@dataclass
class ObsConfig:
    future_steps: list[int] = MISSING  # reference frames ahead (policy steps) in the observation
    bps_points: int = at_least(0)  # the object's BPS code (pipeline/hoi/bps.py); 0: none
    bps_radius: float = positive()
    bps_seed: int = MISSING
    joint_vel_scale: float = positive()


@dataclass
class Kernel:
    weight: float = MISSING
    sigma: float = positive()


@dataclass
class RewardConfig:
    """Gaussian kernels exp(-err / sigma^2) and penalties (DESIGN.md "The second half")."""

    anchor_pos: Kernel = field(default_factory=Kernel)
    anchor_ori: Kernel = field(default_factory=Kernel)
    body_pos: Kernel = field(default_factory=Kernel)
    body_ori: Kernel = field(default_factory=Kernel)
    joint_vel: Kernel = field(default_factory=Kernel)
    object_pos: Kernel = field(default_factory=Kernel)
    object_ori: Kernel = field(default_factory=Kernel)
    contact: float = MISSING  # weight of the share of matched contacts (hands and feet)
    action_rate: float = MISSING  # weight of -|a_t - a_{t-1}|^2
    joint_limit: float = MISSING  # weight of -(rad beyond the soft joint limits)


@dataclass
class TerminationConfig:
    enabled: bool = MISSING  # false: episodes end only at the clip's end or the time limit
    object_pos_m: float = positive()  # object farther than this from its reference
    hand_contact_frames: int = positive()  # expected hand contact missing for more frames
    anchor_height_m: float = positive()
    anchor_ori: float = positive()  # |gravity in anchor frame - reference| (mjlab's measure)
    end_effector_height_m: float = positive()  # a hand or foot height error


@dataclass
class SamplerConfig:
    bin_s: float = positive()  # start-time bins along each clip
    uniform: float = at_least(0.0)  # share of starts drawn uniformly (the rest toward failures)
    decay: float = at_least(0.0)  # failure statistics: new = decay * old + (1 - decay) * outcome


@dataclass
class ModelConfig:
    actor_hidden: list[int] = MISSING
    critic_hidden: list[int] = MISSING
    init_std: float = positive()


@dataclass
class DistillConfig:
    """Supervised head start: the recorded whole-body controller's torques, as PD targets."""

    epochs: int = at_least(0)
    batch_size: int = positive()
    lr: float = positive()
    # DAgger rounds after it: the policy's own visited states, labelled by their frames
    dagger_rounds: int = at_least(0)
    dagger_steps: int = positive()  # policy steps per env per round
    dagger_epochs: int = positive()  # refit epochs per round (new samples + as many distillation ones)
    dagger_noise: float = at_least(0.0)  # action noise of the rollouts (visits states off the policy's path)


@dataclass
class PpoConfig:
    iterations: int = at_least(0)
    steps_per_env: int = positive()
    epochs: int = positive()
    minibatches: int = positive()
    lr: float = positive()
    desired_kl: float = positive()
    gamma: float = positive()
    lam: float = positive()
    clip: float = positive()
    value_coef: float = positive()
    entropy_coef: float = at_least(0.0)
    max_grad_norm: float = positive()
    critic_warmup: int = at_least(0)  # first iterations train the critic only (the actor is distilled)
    bc_coef: float = at_least(0.0)  # keeps the distilled behaviour as an auxiliary loss
    checkpoint_every: int = positive()


@dataclass
class EvalConfig:
    clips: int = at_least(0)  # clips per evaluation set (0: all)
    train_clips: int = at_least(0)  # of the training set (0: all): a check of fit, not the result
    max_s: float = positive()  # each clip is tracked from its start for at most this long
    write_episodes: int = at_least(0)  # tracked episodes written as MCAP per set


@dataclass
class TrainTrackerConfig:
    """``train_tracker``: a contact-aware whole-body tracker trained on reference HOI clips."""

    references: ReferenceConfig = field(default_factory=ReferenceConfig)
    contact_guidance: bool = MISSING  # false: no contact terms in observation or reward
    num_envs: int = positive()
    policy_hz: float = positive()  # clips are resampled to this rate; physics steps per action = physics_hz / policy_hz
    episode_s: float = positive()  # training episodes start at a sampled clip time, last this long
    action_scale: float = positive()  # joint target = reference + scale * effort / kp * action
    num_threads: int = at_least(0)
    resume: bool = MISSING
    obs: ObsConfig = field(default_factory=ObsConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    termination: TerminationConfig = field(default_factory=TerminationConfig)
    sampler: SamplerConfig = field(default_factory=SamplerConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    distill: DistillConfig = field(default_factory=DistillConfig)
    ppo: PpoConfig = field(default_factory=PpoConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
