"""``hoi_groot``: a GR00T-N1-style policy trained from scratch (LeRobot type ``hoi_groot``;
LeRobot's own ``groot`` is NVIDIA's pretrained 3B model).

As GR00T N1: a vision encoder (here a small ViT over ``patch_size`` patches) and the prompt
(the project's MiniLM text encoder) form the vision-language tokens, a transformer backbone
mixes them; the state goes through an embodiment-specific MLP (weights selected by
``embodiment_id``), the noisy action chunk through an embodiment-specific action encoder with
the flow timestep; a DiT (adaLN timestep conditioning, self-attention over state + action
tokens, cross-attention to the backbone's tokens) predicts the flow velocity, decoded by an
embodiment-specific MLP. Flow matching with t from Beta(1.5, 1) (GR00T's noisy-heavy
schedule), 4 Euler steps, horizon 16; state and action are zero-padded to ``max_state_dim`` /
``max_action_dim`` so embodiments of other sizes share the model.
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


@PreTrainedConfig.register_subclass("hoi_groot")
@dataclass
class HoiGrootConfig(PreTrainedConfig):
    n_obs_steps: int = 1
    chunk_size: int = 16
    n_action_steps: int = 8
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=_norm_map)
    image_size: int = 64
    patch_size: int = 8
    dim_model: int = 192
    n_heads: int = 4
    n_vision_layers: int = 2
    n_backbone_layers: int = 2
    n_dit_layers: int = 4
    mlp_ratio: float = 4.0
    dropout: float = 0.0
    text_encoder: str = "minilm"
    text_dim: int = 384
    # Embodiments: this dataset's id, how many the model has slots for, the padded sizes.
    embodiment_id: int = 0
    num_embodiments: int = 32
    max_state_dim: int = 96
    max_action_dim: int = 32
    num_inference_steps: int = 4
    time_sampling: str = "beta"
    num_timestep_buckets: int = 1000
    augment_shift: int = 4
    augment_brightness: float = 0.1
    augment_contrast: float = 0.1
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
            raise ValueError(f"hoi_groot uses the current observation only (n_obs_steps 1, got {self.n_obs_steps})")
        if self.time_sampling not in TIME_SAMPLINGS:
            raise ValueError(f"time_sampling '{self.time_sampling}' is not one of {list(TIME_SAMPLINGS)}")
        if self.image_size % self.patch_size:
            raise ValueError(f"image_size {self.image_size} is not a multiple of patch_size {self.patch_size}")
        if not 0 <= self.embodiment_id < self.num_embodiments:
            raise ValueError(f"embodiment_id {self.embodiment_id} outside [0, {self.num_embodiments})")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=self.optimizer_lr, weight_decay=self.optimizer_weight_decay,
                           grad_clip_norm=self.optimizer_grad_clip_norm)  # fmt: skip

    def get_scheduler_preset(self) -> CosineDecayWithWarmupSchedulerConfig:
        return CosineDecayWithWarmupSchedulerConfig(
            num_warmup_steps=self.scheduler_warmup_steps, num_decay_steps=self.scheduler_decay_steps,
            peak_lr=self.optimizer_lr, decay_lr=self.scheduler_decay_lr)  # fmt: skip

    def validate_features(self) -> None:
        if len(self.image_features) != 1:
            raise ValueError(f"hoi_groot needs exactly one camera input, got {sorted(self.image_features)}")
        if self.robot_state_feature is None or self.action_feature is None:
            raise ValueError("hoi_groot needs observation.state and an action output")
        if self.robot_state_feature.shape[0] > self.max_state_dim:
            raise ValueError(
                f"state has {self.robot_state_feature.shape[0]} values, max_state_dim {self.max_state_dim}"
            )
        if self.action_feature.shape[0] > self.max_action_dim:
            raise ValueError(f"action has {self.action_feature.shape[0]} values, max_action_dim {self.max_action_dim}")

    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> list[int]:
        return list(range(self.chunk_size))

    @property
    def reward_delta_indices(self) -> None:
        return None
