"""The ``hoi_groot`` policy (configuration in configuration_hoi_groot.py)."""

from __future__ import annotations

from collections import deque

import torch
import torch.nn.functional as F
from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import ACTION, OBS_STATE
from torch import Tensor, nn

from pipeline.policy.flow_matching import euler_sample, flow_targets, masked_mse, sample_time
from pipeline.policy.hoi_groot.configuration_hoi_groot import HoiGrootConfig
from pipeline.policy.layers import PatchTokenizer, PromptEmbedder, augment, resize, sinusoidal


class CategoryLinear(nn.Module):
    """A linear layer with one weight matrix per embodiment (GR00T's CategorySpecificLinear)."""

    def __init__(self, categories: int, d_in: int, d_out: int):
        super().__init__()
        self.weight = nn.Parameter(torch.randn(categories, d_in, d_out) * d_in**-0.5)
        self.bias = nn.Parameter(torch.zeros(categories, d_out))

    def forward(self, x: Tensor, cat: Tensor) -> Tensor:  # x [B, T, d_in], cat [B]
        return torch.bmm(x, self.weight[cat]) + self.bias[cat][:, None]


class CategoryMLP(nn.Module):
    def __init__(self, categories: int, d_in: int, hidden: int, d_out: int):
        super().__init__()
        self.l1, self.l2 = CategoryLinear(categories, d_in, hidden), CategoryLinear(categories, hidden, d_out)

    def forward(self, x: Tensor, cat: Tensor) -> Tensor:
        return self.l2(F.relu(self.l1(x, cat)), cat)


class ActionEncoder(nn.Module):
    """GR00T's multi-embodiment action encoder: W3(swish(W2([W1(a), tau])))."""

    def __init__(self, categories: int, action_dim: int, d: int):
        super().__init__()
        self.w1 = CategoryLinear(categories, action_dim, d)
        self.w2 = CategoryLinear(categories, 2 * d, d)
        self.w3 = CategoryLinear(categories, d, d)

    def forward(self, a: Tensor, tau: Tensor, cat: Tensor) -> Tensor:  # tau [B, d]
        h = torch.cat([self.w1(a, cat), tau[:, None].expand(-1, a.shape[1], -1)], dim=-1)
        return self.w3(F.silu(self.w2(h, cat)), cat)


class DiTBlock(nn.Module):
    """adaLN-zero timestep conditioning; self-attention, cross-attention to the backbone, MLP."""

    def __init__(self, d: int, heads: int, mlp_ratio: float, dropout: float):
        super().__init__()
        self.n1, self.n2, self.n3 = (nn.LayerNorm(d, elementwise_affine=False) for _ in range(3))
        self.self_attn = nn.MultiheadAttention(d, heads, dropout=dropout, batch_first=True)
        self.cross_attn = nn.MultiheadAttention(d, heads, dropout=dropout, batch_first=True)
        self.nc = nn.LayerNorm(d)
        hidden = int(d * mlp_ratio)
        self.mlp = nn.Sequential(nn.Linear(d, hidden), nn.GELU(), nn.Linear(hidden, d))
        self.ada = nn.Linear(d, 9 * d)
        nn.init.zeros_(self.ada.weight)
        nn.init.zeros_(self.ada.bias)

    def forward(self, x: Tensor, memory: Tensor, temb: Tensor) -> Tensor:
        s1, b1, g1, s2, b2, g2, s3, b3, g3 = self.ada(F.silu(temb))[:, None].chunk(9, dim=-1)
        h = self.n1(x) * (1 + s1) + b1
        x = x + g1 * self.self_attn(h, h, h, need_weights=False)[0]
        h = self.n2(x) * (1 + s2) + b2
        x = x + g2 * self.cross_attn(h, self.nc(memory), self.nc(memory), need_weights=False)[0]
        h = self.n3(x) * (1 + s3) + b3
        return x + g3 * self.mlp(h)


class HoiGrootModel(nn.Module):
    def __init__(self, cfg: HoiGrootConfig):
        super().__init__()
        d, e = cfg.dim_model, cfg.num_embodiments
        self.cfg = cfg
        self.vision = PatchTokenizer(d, cfg.image_size, cfg.patch_size, cfg.n_vision_layers, cfg.n_heads, cfg.dropout)
        self.text = nn.Linear(cfg.text_dim, d)
        self.type_emb = nn.Parameter(torch.randn(2, d) * 0.02)  # vision, language
        layer = nn.TransformerEncoderLayer(d, cfg.n_heads, int(d * cfg.mlp_ratio), cfg.dropout, activation="gelu",
                                           batch_first=True, norm_first=True)  # fmt: skip
        self.backbone = nn.TransformerEncoder(layer, cfg.n_backbone_layers, enable_nested_tensor=False)
        self.state_encoder = CategoryMLP(e, cfg.max_state_dim, d, d)
        self.action_encoder = ActionEncoder(e, cfg.max_action_dim, d)
        self.action_pos = nn.Parameter(torch.randn(1, cfg.chunk_size + 1, d) * 0.02)
        self.time = nn.Sequential(nn.Linear(d, d), nn.SiLU(), nn.Linear(d, d))
        self.dit = nn.ModuleList(DiTBlock(d, cfg.n_heads, cfg.mlp_ratio, cfg.dropout) for _ in range(cfg.n_dit_layers))
        self.final_norm = nn.LayerNorm(d, elementwise_affine=False)
        self.action_decoder = CategoryMLP(e, d, d, cfg.max_action_dim)
        self.dim = d

    def encode(self, images: Tensor, prompt: Tensor, state: Tensor, cat: Tensor) -> tuple[Tensor, Tensor]:
        """(backbone tokens, state token) of one observation."""
        vl = torch.cat([self.vision(images) + self.type_emb[0], (self.text(prompt) + self.type_emb[1])[:, None]], 1)
        state = F.pad(state, (0, self.cfg.max_state_dim - state.shape[-1]))
        return self.backbone(vl), self.state_encoder(state[:, None], cat)

    def velocity(self, memory: Tensor, state_token: Tensor, x: Tensor, t: Tensor, cat: Tensor) -> Tensor:
        a_dim = x.shape[-1]
        # GR00T discretises the flow time into buckets before embedding it.
        tb = (t * self.cfg.num_timestep_buckets).floor() / self.cfg.num_timestep_buckets
        tau = sinusoidal(tb, self.dim)
        temb = self.time(tau)
        a = self.action_encoder(F.pad(x, (0, self.cfg.max_action_dim - a_dim)), tau, cat)
        h = torch.cat([state_token, a], dim=1) + self.action_pos
        for block in self.dit:
            h = block(h, memory, temb)
        return self.action_decoder(self.final_norm(h[:, 1:]), cat)[..., :a_dim]


class HoiGrootPolicy(PreTrainedPolicy):
    config_class = HoiGrootConfig
    name = "hoi_groot"

    def __init__(self, config: HoiGrootConfig, **kwargs):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.image_key = next(iter(config.image_features))
        self.action_dim = config.action_feature.shape[0]
        self.model = HoiGrootModel(config)
        self._prompts = PromptEmbedder(config.text_encoder, config.text_dim)
        self.reset()

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self):
        self._queue: deque[Tensor] = deque(maxlen=self.config.n_action_steps)

    def _embodiment(self, batch: dict, n: int, device) -> Tensor:
        cat = batch.get("embodiment_id")
        if cat is None:
            return torch.full((n,), self.config.embodiment_id, dtype=torch.long, device=device)
        return torch.as_tensor(cat, dtype=torch.long, device=device).reshape(-1).expand(n)

    def _observation(self, batch: dict[str, Tensor]):
        images = batch[self.image_key]
        images = images[:, -1] if images.dim() == 5 else images
        state = batch[OBS_STATE]
        state = state[:, -1] if state.dim() == 3 else state
        images = resize(images, self.config.image_size)
        if self.training:
            c = self.config
            images = augment(images, c.augment_shift, c.augment_brightness, c.augment_contrast)
        cat = self._embodiment(batch, state.shape[0], state.device)
        prompt = self._prompts(batch.get("task"), state.shape[0], state.device)
        memory, state_token = self.model.encode(images, prompt, state, cat)
        return memory, state_token, cat

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        actions = batch[ACTION]
        memory, state_token, cat = self._observation(batch)
        t = sample_time(actions.shape[0], self.config.time_sampling, actions.device)
        x_t, target = flow_targets(actions, t)
        pred = self.model.velocity(memory, state_token, x_t, t, cat)
        loss = masked_mse(pred, target, batch.get("action_is_pad"))
        return loss, {"loss": loss.item()}

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        self.eval()
        memory, state_token, cat = self._observation(batch)
        shape = (memory.shape[0], self.config.chunk_size, self.action_dim)
        return euler_sample(lambda x, t: self.model.velocity(memory, state_token, x, t, cat), shape,
                            self.config.num_inference_steps, memory.device)  # fmt: skip

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        """One action per call; a new chunk every ``n_action_steps`` calls (receding horizon)."""
        if not self._queue:
            chunk = self.predict_action_chunk(batch)[:, : self.config.n_action_steps]
            self._queue.extend(chunk.transpose(0, 1))
        return self._queue.popleft()
