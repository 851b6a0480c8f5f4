"""The ``flow`` policy (configuration in configuration_flow.py)."""

from __future__ import annotations

from collections import deque

import torch
from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import ACTION, OBS_STATE
from torch import Tensor, nn

from pipeline.policy.flow.configuration_flow import FlowConfig
from pipeline.policy.flow_matching import euler_sample, flow_targets, masked_mse, sample_time
from pipeline.policy.layers import ConvTokenizer, PromptEmbedder, augment, resize, sinusoidal


class FlowModel(nn.Module):
    """Observation encoder + action-chunk velocity decoder."""

    def __init__(self, cfg: FlowConfig, state_dim: int, action_dim: int):
        super().__init__()
        d = cfg.dim_model
        self.vision = ConvTokenizer(cfg.vision_channels, d, cfg.image_size)
        self.state = nn.Sequential(nn.Linear(state_dim, d), nn.GELU(), nn.Linear(d, d))
        self.prompt = nn.Linear(cfg.text_dim, d) if cfg.use_prompt else None
        self.type_emb = nn.Parameter(torch.randn(3, d) * 0.02)  # image, state, prompt
        enc = nn.TransformerEncoderLayer(d, cfg.n_heads, cfg.dim_feedforward, cfg.dropout, activation="gelu",
                                         batch_first=True, norm_first=True)  # fmt: skip
        self.encoder = nn.TransformerEncoder(enc, cfg.n_encoder_layers, enable_nested_tensor=False)
        self.action_in = nn.Linear(action_dim, d)
        self.action_pos = nn.Parameter(torch.randn(1, cfg.chunk_size, d) * 0.02)
        self.time = nn.Sequential(nn.Linear(d, d), nn.SiLU(), nn.Linear(d, d))
        dec = nn.TransformerDecoderLayer(d, cfg.n_heads, cfg.dim_feedforward, cfg.dropout, activation="gelu",
                                         batch_first=True, norm_first=True)  # fmt: skip
        self.decoder = nn.TransformerDecoder(dec, cfg.n_decoder_layers)
        self.out = nn.Sequential(nn.LayerNorm(d), nn.Linear(d, action_dim))
        self.dim = d

    def encode(self, images: Tensor, state: Tensor, prompt: Tensor | None) -> Tensor:
        tokens = [self.vision(images) + self.type_emb[0], (self.state(state) + self.type_emb[1])[:, None]]
        if self.prompt is not None and prompt is not None:
            tokens.append((self.prompt(prompt) + self.type_emb[2])[:, None])
        return self.encoder(torch.cat(tokens, dim=1))

    def velocity(self, memory: Tensor, x: Tensor, t: Tensor) -> Tensor:
        h = self.action_in(x) + self.action_pos + self.time(sinusoidal(t, self.dim))[:, None]
        return self.out(self.decoder(h, memory))


class FlowPolicy(PreTrainedPolicy):
    config_class = FlowConfig
    name = "flow"

    def __init__(self, config: FlowConfig, **kwargs):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.image_key = next(iter(config.image_features))
        state_dim = config.robot_state_feature.shape[0]
        self.action_dim = config.action_feature.shape[0]
        self.model = FlowModel(config, state_dim, self.action_dim)
        self._prompts = PromptEmbedder(config.text_encoder, config.text_dim) if config.use_prompt else None
        self.reset()

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self):
        self._queue: deque[Tensor] = deque(maxlen=self.config.n_action_steps)

    def _observation(self, batch: dict[str, Tensor]) -> Tensor:
        images = batch[self.image_key]
        if images.dim() == 5:  # [B, 1, 3, H, W] from a one-step observation window
            images = images[:, -1]
        state = batch[OBS_STATE]
        state = state[:, -1] if state.dim() == 3 else state
        images = resize(images, self.config.image_size)
        if self.training:
            c = self.config
            images = augment(images, c.augment_shift, c.augment_brightness, c.augment_contrast)
        prompt = None
        if self._prompts is not None:
            prompt = self._prompts(batch.get("task"), state.shape[0], state.device)
        return self.model.encode(images, state, prompt)

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        actions = batch[ACTION]
        memory = self._observation(batch)
        t = sample_time(actions.shape[0], self.config.time_sampling, actions.device)
        x_t, target = flow_targets(actions, t)
        loss = masked_mse(self.model.velocity(memory, x_t, t), target, batch.get("action_is_pad"))
        return loss, {"loss": loss.item()}

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        self.eval()
        memory = self._observation(batch)
        shape = (memory.shape[0], self.config.chunk_size, self.action_dim)
        return euler_sample(lambda x, t: self.model.velocity(memory, x, t), shape,
                            self.config.num_inference_steps, memory.device)  # fmt: skip

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        """One action per call; a new chunk every ``n_action_steps`` calls (receding horizon)."""
        if not self._queue:
            chunk = self.predict_action_chunk(batch)[:, : self.config.n_action_steps]
            self._queue.extend(chunk.transpose(0, 1))
        return self._queue.popleft()
