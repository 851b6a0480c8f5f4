"""DiT denoiser (Peebles & Xie, 2023) over key-action tokens, predicting the clean tokens x0.

Input per token: the noisy tokens, the masked-motion condition and its mask, concatenated
and projected to ``hidden``, plus a learned position embedding. The global condition vector
is the diffusion-step embedding fused (summed) with the projected text embedding and the BPS
embedding; it modulates every block through adaLN-Zero.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from pipeline.hoi.bps import BpsEncoder
from pipeline.hoi.dit.configuration_dit import DitConfig, DitShape


def step_embedding(n: torch.Tensor, dim: int) -> torch.Tensor:
    """Sinusoidal embedding [B, dim] of integer diffusion steps [B]."""
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32) / half)
    args = n.float()[:, None] * freqs[None]
    emb = torch.cat([torch.cos(args), torch.sin(args)], dim=1)
    return nn.functional.pad(emb, (0, dim - 2 * half))


def _modulate(x: torch.Tensor, shift: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    return x * (1 + scale[:, None]) + shift[:, None]


class DitBlock(nn.Module):
    def __init__(self, hidden: int, heads: int, mlp_ratio: float, dropout: float):
        super().__init__()
        self.norm1 = nn.LayerNorm(hidden, elementwise_affine=False, eps=1e-6)
        self.attn = nn.MultiheadAttention(hidden, heads, dropout=dropout, batch_first=True)
        self.norm2 = nn.LayerNorm(hidden, elementwise_affine=False, eps=1e-6)
        inner = int(hidden * mlp_ratio)
        self.mlp = nn.Sequential(
            nn.Linear(hidden, inner),
            nn.GELU(approximate="tanh"),
            nn.Dropout(dropout),
            nn.Linear(inner, hidden),
        )
        self.ada = nn.Sequential(nn.SiLU(), nn.Linear(hidden, 6 * hidden))
        nn.init.zeros_(self.ada[1].weight)
        nn.init.zeros_(self.ada[1].bias)

    def forward(self, x: torch.Tensor, c: torch.Tensor) -> torch.Tensor:
        s1, sc1, g1, s2, sc2, g2 = self.ada(c).chunk(6, dim=1)
        h = _modulate(self.norm1(x), s1, sc1)
        x = x + g1[:, None] * self.attn(h, h, h, need_weights=False)[0]
        return x + g2[:, None] * self.mlp(_modulate(self.norm2(x), s2, sc2))


class DitDenoiser(nn.Module):
    """x0 = f(x_n, n, cond, mask, text, bps); all tensors batch-first."""

    def __init__(self, cfg: DitConfig, shape: DitShape):
        super().__init__()
        h = cfg.hidden
        self.cfg, self.shape = cfg, shape
        self.inp = nn.Linear(3 * shape.channels, h)
        self.pos = nn.Parameter(torch.zeros(1, shape.tokens, h))
        nn.init.normal_(self.pos, std=0.02)
        self.step = nn.Sequential(nn.Linear(h, h), nn.SiLU(), nn.Linear(h, h))
        self.text = nn.Linear(shape.text_dim, h)
        self.geometry = BpsEncoder(shape.bps_points, cfg.bps_hidden, h)
        self.blocks = nn.ModuleList(DitBlock(h, cfg.heads, cfg.mlp_ratio, cfg.dropout) for _ in range(cfg.layers))
        self.norm = nn.LayerNorm(h, elementwise_affine=False, eps=1e-6)
        self.ada = nn.Sequential(nn.SiLU(), nn.Linear(h, 2 * h))
        self.out = nn.Linear(h, shape.channels)
        for layer in (self.ada[1], self.out):
            nn.init.zeros_(layer.weight)
            nn.init.zeros_(layer.bias)

    def forward(
        self,
        x_n: torch.Tensor,  # [B, K, C]
        n: torch.Tensor,  # [B] int steps
        cond: torch.Tensor,  # [B, K, C]
        mask: torch.Tensor,  # [B, K, C]
        text: torch.Tensor,  # [B, text_dim]
        bps: torch.Tensor,  # [B, bps_points]
    ) -> torch.Tensor:
        c = self.step(step_embedding(n, self.cfg.hidden)) + self.text(text) + self.geometry(bps)
        x = self.inp(torch.cat([x_n, cond * mask, mask], dim=-1)) + self.pos
        for block in self.blocks:
            x = block(x, c)
        shift, scale = self.ada(c).chunk(2, dim=1)
        return self.out(_modulate(self.norm(x), shift, scale))
