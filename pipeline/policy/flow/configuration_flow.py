"""``flow``: an action-chunk flow-matching transformer (LeRobot policy type ``flow``).

Ego RGB -> convolutional tokens, state and prompt -> one token each; a transformer encoder over
those observation tokens runs once per chunk, a transformer decoder over the ``chunk_size``
noisy action tokens (timestep embedding added, cross-attending to the observation) runs once
per Euler step. Executes ``n_action_steps`` of each chunk, then re-plans (receding horizon).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs.policies import PreTrainedConfig
from lerobot.configs.types import NormalizationMode
from lerobot.optim.optimizers import AdamWConfig
from lerobot.optim.schedulers import CosineDecayWithWarmupSchedulerConfig

from pipeline.policy.flow_matching import TIME_SAMPLINGS


def _norm_map() -> dict[str, NormalizationMode]:
    return {"VISUAL": NormalizationMode.MEAN_STD, "STATE": NormalizationMode.MIN_MAX,
            "ACTION": NormalizationMode.MIN_MAX}  # fmt: skip


@PreTrainedConfig.register_subclass("flow")
@dataclass
class FlowConfig(PreTrainedConfig):
    n_obs_steps: int = 1
    chunk_size: int = 16
    n_action_steps: int = 8
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=_norm_map)
    # Vision: the camera image is resized to image_size x image_size, then strided convolutions
    # (one per channel entry, stride 2) make (image_size / 2**len)^2 tokens.
    image_size: int = 64
    vision_channels: list[int] = field(default_factory=lambda: [32, 64, 128])
    dim_model: int = 192
    n_heads: int = 4
    n_encoder_layers: int = 2
    n_decoder_layers: int = 4
    dim_feedforward: int = 768
    dropout: float = 0.0
    # Prompt: a project text encoder (pipeline/hoi/text.py), frozen; empty prompt when absent.
    use_prompt: bool = True
    text_encoder: str = "minilm"
    text_dim: int = 384
    # Flow matching
    num_inference_steps: int = 4
    time_sampling: str = "uniform"
    # Augmentation (training only): random shift in pixels at image_size, brightness/contrast.
    augment_shift: int = 4
    augment_brightness: float = 0.1
    augment_contrast: float = 0.1
    # Training preset (what lerobot-train uses with the policy's preset)
    optimizer_lr: float = 3e-4
    optimizer_weight_decay: float = 1e-4
    optimizer_grad_clip_norm: float = 1.0
    scheduler_warmup_steps: int = 200
    scheduler_decay_steps: int = 20000
    scheduler_decay_lr: float = 1e-5

    def __post_init__(self):
        super().__post_init__()
        if self.n_action_steps > self.chunk_size:
            raise ValueError(f"n_action_steps ({self.n_action_steps}) exceeds chunk_size ({self.chunk_size})")
        if self.n_obs_steps != 1:
            raise ValueError(f"flow uses the current observation only (n_obs_steps 1, got {self.n_obs_steps})")
        if self.time_sampling not in TIME_SAMPLINGS:
            raise ValueError(f"time_sampling '{self.time_sampling}' is not one of {list(TIME_SAMPLINGS)}")
        if self.image_size % 2 ** len(self.vision_channels):
            raise ValueError(f"image_size {self.image_size} is not divisible by 2**{len(self.vision_channels)}")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=self.optimizer_lr, weight_decay=self.optimizer_weight_decay,
                           grad_clip_norm=self.optimizer_grad_clip_norm)  # fmt: skip

    def get_scheduler_preset(self) -> CosineDecayWithWarmupSchedulerConfig:
        return CosineDecayWithWarmupSchedulerConfig(
            num_warmup_steps=self.scheduler_warmup_steps, num_decay_steps=self.scheduler_decay_steps,
            peak_lr=self.optimizer_lr, decay_lr=self.scheduler_decay_lr)  # fmt: skip

    def validate_features(self) -> None:
        if len(self.image_features) != 1:
            raise ValueError(f"flow needs exactly one camera input, got {sorted(self.image_features)}")
        if self.robot_state_feature is None:
            raise ValueError("flow needs observation.state")
        if self.action_feature is None:
            raise ValueError("flow needs an action output")

    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> list[int]:
        return list(range(self.chunk_size))

    @property
    def reward_delta_indices(self) -> None:
        return None
