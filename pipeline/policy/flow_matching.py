"""Flow matching over action chunks (the objective both project policies train with).

The path is x_t = (1 - t) * noise + t * action, t in [0, 1] (t = 1: the data); the network
predicts the velocity action - noise. Sampling integrates dx/dt = v from t = 0 (noise) to
t = 1 with a few Euler steps.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

TIME_SAMPLINGS = ("uniform", "beta")


def sample_time(batch: int, kind: str, device, beta_alpha: float = 1.5, beta_beta: float = 1.0,
                s_max: float = 0.999) -> torch.Tensor:  # fmt: skip
    """Training times [B]. ``beta``: GR00T N1's t = (s_max - s) / s_max with s ~ Beta(1.5, 1),
    which puts most samples at high noise (small t); ``uniform``: t ~ U(0, 1)."""
    if kind == "uniform":
        return torch.rand(batch, device=device)
    if kind == "beta":
        s = torch.distributions.Beta(torch.tensor(beta_alpha), torch.tensor(beta_beta)).sample((batch,))
        return ((s_max - s) / s_max).clamp(0.0, 1.0).to(device)
    raise ValueError(f"time sampling '{kind}' is not one of {list(TIME_SAMPLINGS)}")


def flow_targets(actions: torch.Tensor, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(x_t, velocity target) for clean ``actions`` [B, H, D] at times ``t`` [B]."""
    noise = torch.randn_like(actions)
    tt = t[:, None, None]
    return (1.0 - tt) * noise + tt * actions, actions - noise


def masked_mse(pred: torch.Tensor, target: torch.Tensor, is_pad: torch.Tensor | None) -> torch.Tensor:
    """Mean squared error over the chunk steps that are not padding (past an episode's end)."""
    err = (pred - target).pow(2).mean(dim=-1)
    if is_pad is None:
        return err.mean()
    keep = (~is_pad).float()
    return (err * keep).sum() / keep.sum().clamp(min=1.0)


@torch.no_grad()
def euler_sample(velocity: Callable[[torch.Tensor, torch.Tensor], torch.Tensor], shape: tuple[int, ...],
                 steps: int, device) -> torch.Tensor:  # fmt: skip
    """Integrate from noise with ``steps`` Euler steps; ``velocity(x, t[B])`` -> [B, H, D]."""
    x = torch.randn(shape, device=device)
    dt = 1.0 / steps
    for k in range(steps):
        t = torch.full((shape[0],), k * dt, device=device)
        x = x + dt * velocity(x, t)
    return x
