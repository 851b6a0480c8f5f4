"""DDPM over key-action tokens: noise schedule, x0-prediction L1 loss, and two samplers
(ancestral DDPM over every step; deterministic DDIM over a subset) with in-filling: after every
denoising step the masked channels of the x0 estimate are replaced by the condition, so the
returned sample equals the condition wherever the mask is set. Sampling starts from noise, or
(SDEdit, Meng et al. 2022) from a given clean estimate diffused by the forward process to a
fraction ``strength`` of the trajectory, and runs only the remaining steps."""

from __future__ import annotations

import math

import torch

from pipeline.hoi.dit.configuration_dit import DiffusionConfig, Sampler, Schedule


def make_betas(steps: int, schedule: str) -> torch.Tensor:
    if schedule == "linear":
        return torch.linspace(1e-4, 0.02, steps, dtype=torch.float64)
    if schedule == "cosine":  # Nichol & Dhariwal (2021)
        s = 0.008
        f = torch.cos((torch.arange(steps + 1, dtype=torch.float64) / steps + s) / (1 + s) * math.pi / 2) ** 2
        return torch.clip(1 - f[1:] / f[:-1], 0, 0.999)
    raise ValueError(f"diffusion.schedule '{schedule}' is not one of {list(Schedule)}")


class Diffusion:
    def __init__(self, cfg: DiffusionConfig):
        self.steps = cfg.steps
        self.betas = make_betas(cfg.steps, cfg.schedule)
        self.abar = torch.cumprod(1 - self.betas, dim=0)

    def _abar(self, n: torch.Tensor) -> torch.Tensor:
        return self.abar[n].float()[:, None, None]

    def q_sample(self, x0: torch.Tensor, n: torch.Tensor, noise: torch.Tensor) -> torch.Tensor:
        a = self._abar(n)
        return a.sqrt() * x0 + (1 - a).sqrt() * noise

    def loss(
        self, model, batch: dict[str, torch.Tensor], generator: torch.Generator | None = None, max_fraction: float = 1.0
    ):
        """L1 between the predicted and the true clean tokens (over valid tokens), at diffusion
        steps drawn uniformly from the first ``max_fraction`` of them (at least one)."""
        x0 = batch["x"]
        high = max(1, min(self.steps, math.ceil(max_fraction * self.steps)))
        n = torch.randint(0, high, (x0.shape[0],), generator=generator)
        noise = torch.randn(x0.shape, generator=generator)
        pred = model(self.q_sample(x0, n, noise), n, batch["cond"], batch["mask"], batch["text"], batch["bps"])
        return (pred - x0).abs().mean()

    @torch.no_grad()
    def sample(
        self,
        model,
        cond: torch.Tensor,
        mask: torch.Tensor,
        text: torch.Tensor,
        bps: torch.Tensor,
        sampler: str = "ddim",
        ddim_steps: int = 20,
        generator: torch.Generator | None = None,
        x_init: torch.Tensor | None = None,
        strength: float = 1.0,
        hold: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """A sample [B, K, C] given the masked-motion condition (normalized units).

        With ``x_init`` (a clean estimate, e.g. a retrieved motion) and ``strength`` in (0, 1):
        the sampler's steps at or below ``strength * (steps - 1)`` are run, from ``x_init``
        (its masked channels set to the condition) diffused to the first of them. At
        ``strength`` 1 the start is pure noise whatever ``x_init`` is: the plain sampler,
        draw for draw (SDEdit's t0 = T starts from the prior; under the cosine schedule the
        forward process keeps x0 there only at sqrt(abar) = 5e-4).

        ``hold`` (0/1, the shape of ``x_init``): channels of every x0 estimate replaced by
        ``x_init``'s, as the condition is, but not shown to the model as condition (its mask
        input stays what training showed it), so the sample keeps them exactly.
        """
        sampler = Sampler(sampler)
        if not 0.0 < strength <= 1.0:
            raise ValueError(f"sampling strength must be in (0, 1], got {strength}")
        if hold is not None and x_init is None:
            raise ValueError("sampling: hold needs x_init, the values it holds")
        x = torch.randn(cond.shape, generator=generator)
        if sampler == "ddpm":
            seq = list(range(self.steps - 1, -1, -1))
        else:
            count = max(1, min(ddim_steps, self.steps))
            seq = sorted({round(v) for v in torch.linspace(0, self.steps - 1, count).tolist()}, reverse=True)
        if x_init is not None and strength < 1.0:
            start = strength * (self.steps - 1)
            seq = [n for n in seq if n <= start + 1e-9] or [seq[-1]]
            clean = mask * cond + (1 - mask) * x_init
            x = self.q_sample(clean, torch.full((x.shape[0],), seq[0], dtype=torch.long), x)
        x0 = x
        for i, n in enumerate(seq):
            nb = torch.full((x.shape[0],), n, dtype=torch.long)
            x0 = model(x, nb, cond, mask, text, bps)
            if hold is not None:
                x0 = hold * x_init + (1 - hold) * x0
            x0 = mask * cond + (1 - mask) * x0
            prev = seq[i + 1] if i + 1 < len(seq) else -1
            if prev < 0:
                break
            a, a_prev = self.abar[n].item(), self.abar[prev].item()
            if sampler == "ddim":
                eps = (x - math.sqrt(a) * x0) / math.sqrt(1 - a)
                x = math.sqrt(a_prev) * x0 + math.sqrt(1 - a_prev) * eps
            else:  # posterior q(x_{n-1} | x_n, x0)
                beta = self.betas[n].item()
                c0 = math.sqrt(a_prev) * beta / (1 - a)
                cn = math.sqrt(1 - beta) * (1 - a_prev) / (1 - a)
                var = beta * (1 - a_prev) / (1 - a)
                x = c0 * x0 + cn * x + math.sqrt(var) * torch.randn(x.shape, generator=generator)
        return x0
