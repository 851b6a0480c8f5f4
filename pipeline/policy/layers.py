"""Building blocks the project's policies share: image tokenizers, the timestep embedding,
training-time image augmentation and the prompt embedding (text encoders of pipeline/hoi/text.py)."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from pipeline.hoi.text import CachedEncoder, make_text_encoder


def sinusoidal(t: torch.Tensor, dim: int, scale: float = 1000.0) -> torch.Tensor:
    """[B] times in [0, 1] -> [B, dim] sinusoidal features (``scale``: the period range)."""
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, device=t.device, dtype=torch.float32) / half)
    args = (t.float() * scale)[:, None] * freqs[None]
    return torch.cat([args.sin(), args.cos()], dim=-1)


class ConvTokenizer(nn.Module):
    """Strided 3x3 convolutions (GroupNorm, GELU): an ``image_size`` RGB image becomes
    ``(image_size / 2**len(channels))**2`` tokens of ``dim`` with learned positions."""

    def __init__(self, channels: list[int], dim: int, image_size: int):
        super().__init__()
        layers, c_in = [], 3
        for c in channels:
            layers += [nn.Conv2d(c_in, c, 3, stride=2, padding=1), nn.GroupNorm(min(8, c), c), nn.GELU()]
            c_in = c
        self.net = nn.Sequential(*layers, nn.Conv2d(c_in, dim, 1))
        side = image_size // 2 ** len(channels)
        self.num_tokens = side * side
        self.pos = nn.Parameter(torch.randn(1, self.num_tokens, dim) * 0.02)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return self.net(images).flatten(2).transpose(1, 2) + self.pos


class PatchTokenizer(nn.Module):
    """A small ViT: ``patch`` x ``patch`` patches, learned positions, ``layers`` pre-norm
    transformer layers."""

    def __init__(self, dim: int, image_size: int, patch: int, layers: int, heads: int, dropout: float):
        super().__init__()
        self.proj = nn.Conv2d(3, dim, patch, stride=patch)
        self.num_tokens = (image_size // patch) ** 2
        self.pos = nn.Parameter(torch.randn(1, self.num_tokens, dim) * 0.02)
        layer = nn.TransformerEncoderLayer(dim, heads, 4 * dim, dropout, activation="gelu", batch_first=True,
                                           norm_first=True)  # fmt: skip
        self.encoder = nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)
        self.norm = nn.LayerNorm(dim)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        x = self.proj(images).flatten(2).transpose(1, 2) + self.pos
        return self.norm(self.encoder(x))


def resize(images: torch.Tensor, size: int) -> torch.Tensor:
    """[B, 3, H, W] -> [B, 3, size, size] (area averaging when shrinking)."""
    if images.shape[-2:] == (size, size):
        return images
    mode = "area" if images.shape[-1] > size else "bilinear"
    return F.interpolate(images, size=(size, size), mode=mode, **({} if mode == "area" else {"align_corners": False}))


def augment(images: torch.Tensor, shift: int, brightness: float, contrast: float) -> torch.Tensor:
    """Training-time augmentation of [B, 3, H, W] images (normalised or not): a random shift of
    up to ``shift`` pixels (replicate padding, then a random crop: DrQ) and random brightness /
    contrast factors in 1 +- the given amounts. Draws from torch's global RNG (checkpointed)."""
    b, _, h, w = images.shape
    if shift > 0:
        padded = F.pad(images, (shift, shift, shift, shift), mode="replicate")
        # One integer translation per sample, done as a grid sample (no Python loop).
        offs = torch.randint(0, 2 * shift + 1, (b, 2), device=images.device).float()
        ys = torch.arange(h, device=images.device).float()
        xs = torch.arange(w, device=images.device).float()
        hp, wp = h + 2 * shift, w + 2 * shift
        gy = (ys[None, :, None] + offs[:, 0, None, None] + 0.5) / hp * 2 - 1
        gx = (xs[None, None, :] + offs[:, 1, None, None] + 0.5) / wp * 2 - 1
        grid = torch.stack([gx.expand(b, h, w), gy.expand(b, h, w)], dim=-1)
        images = F.grid_sample(padded, grid, mode="nearest", align_corners=False)
    if brightness > 0 or contrast > 0:
        gain = 1 + (torch.rand(b, 1, 1, 1, device=images.device) * 2 - 1) * contrast
        bias = (torch.rand(b, 1, 1, 1, device=images.device) * 2 - 1) * brightness
        mean = images.mean(dim=(1, 2, 3), keepdim=True)
        images = (images - mean) * gain + mean + bias
    return images


class PromptEmbedder:
    """Prompts -> [B, dim] embeddings through a project text encoder (frozen, not part of the
    weights; each distinct prompt is encoded once)."""

    def __init__(self, encoder: str, dim: int):
        self.encoder: CachedEncoder = make_text_encoder(encoder, dim)
        self.dim = dim

    def __call__(self, prompts: list[str] | str | None, batch: int, device) -> torch.Tensor:
        if prompts is None:
            prompts = [""] * batch
        elif isinstance(prompts, str):
            prompts = [prompts] * batch
        if len(prompts) != batch:
            raise ValueError(f"task: {len(prompts)} prompts for a batch of {batch}")
        return torch.from_numpy(self.encoder.encode(list(prompts))).to(device)
