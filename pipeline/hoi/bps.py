"""Basis Point Set (Prokudin et al., 2019) of an object, implemented here (the PyPI ``bps``
package is an unrelated placeholder).

``basis_points`` draws ``n`` fixed points uniformly in a ball (seeded, stored with the model);
``bps_encode`` gives, per basis point, the distance to the nearest point of the object surface,
|SDF|, in the object's body frame (exact for primitives and meshes, so invariant to vertex and
face order). :class:`BpsEncoder` (an MLP) embeds the distances for the denoiser.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from pipeline.hoi.geometry import ObjectShape


def basis_points(n: int, radius: float, seed: int) -> np.ndarray:
    """[n, 3] points uniform in the ball of ``radius`` around the origin."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = radius * rng.uniform(size=(n, 1)) ** (1.0 / 3.0)
    return d * r


def bps_encode(shape: ObjectShape, basis: np.ndarray) -> np.ndarray:
    """[n] distances (m) from each basis point to the object surface."""
    return np.abs(shape.sdf(basis)).astype(np.float32)


class BpsEncoder(nn.Module):
    """MLP over the BPS distances -> one conditioning vector."""

    def __init__(self, n_points: int, hidden: int, out: int):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(n_points, hidden), nn.SiLU(), nn.Linear(hidden, out))

    def forward(self, bps: torch.Tensor) -> torch.Tensor:
        return self.net(bps)
