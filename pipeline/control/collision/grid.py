"""Distance grid of one world body's sphere union, in the body's frame.

``f(x) = min_j |x - c_j| - r_j`` sampled on a regular grid and looked up with trilinear
interpolation, so a robot sphere (c, r) is tested against thousands of world spheres with one
lookup: it overlaps the union iff ``f(c) < r``. Values are only computed within ``pad`` of the
union and stored as ``pad`` beyond (``f >= pad`` there); with ``pad`` above every robot radius
a clipped or out-of-grid value can never read as a contact. Linear interpolation of ``f``
(1-Lipschitz, concave kinks where two spheres meet) reads low rather than high near the
union's surface, the conservative side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class DistanceGrid:
    origin: np.ndarray  # (3,) body-frame position of cell (0, 0, 0)
    resolution: float
    values: np.ndarray  # (nx, ny, nz) float32, clipped at pad
    labels: np.ndarray  # (nx, ny, nz) int32: geom id of the nearest sphere, -1 beyond pad
    pad: float

    @classmethod
    def build(cls, centres: np.ndarray, radii: np.ndarray, geoms: np.ndarray, resolution: float, pad: float):
        h = resolution
        lo = (centres - radii[:, None]).min(axis=0) - pad - h
        hi = (centres + radii[:, None]).max(axis=0) + pad + h
        shape = np.ceil((hi - lo) / h).astype(int) + 1
        values = np.full(shape, pad, dtype=np.float32)
        labels = np.full(shape, -1, dtype=np.int32)
        # Each sphere only touches the block of cells within r + pad of it.
        for c, r, g in zip(centres, radii, geoms, strict=True):
            a = np.maximum(np.floor((c - r - pad - lo) / h).astype(int), 0)
            b = np.minimum(np.ceil((c + r + pad - lo) / h).astype(int) + 1, shape)
            axes = [lo[i] + h * np.arange(a[i], b[i]) - c[i] for i in range(3)]
            d = np.sqrt(axes[0][:, None, None] ** 2 + axes[1][None, :, None] ** 2 + axes[2][None, None, :] ** 2) - r
            block = (slice(a[0], b[0]), slice(a[1], b[1]), slice(a[2], b[2]))
            better = d < values[block]
            values[block] = np.where(better, d, values[block])
            labels[block] = np.where(better, g, labels[block])
        return cls(lo, h, values, labels, pad)

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "origin": self.origin,
            "resolution": np.array(self.resolution),
            "values": self.values,
            "labels": self.labels,
            "pad": np.array(self.pad),
        }

    @classmethod
    def from_arrays(cls, a: dict[str, np.ndarray]):
        return cls(a["origin"], float(a["resolution"]), a["values"], a["labels"], float(a["pad"]))

    def nearest(self, points: np.ndarray) -> np.ndarray:
        """Value at the nearest grid point (``pad`` outside): a lower bound on ``f`` once
        ``resolution * sqrt(3) / 2`` is subtracted (``f`` is 1-Lipschitz)."""
        i = np.rint((points - self.origin) / self.resolution).astype(np.intp)
        shape = self.values.shape
        # Points outside read the nearest border cell: every border cell holds ``pad`` (``build``
        # fills only cells within pad of the union, at least a cell inside the border).
        np.clip(i, 0, np.array(shape) - 1, out=i)
        return self.values.ravel()[i @ np.array([shape[1] * shape[2], shape[2], 1])]

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Interpolated distance and nearest geom id (-1: far) at body-frame ``points`` (M, 3)."""
        u = (points - self.origin) / self.resolution
        shape = np.array(self.values.shape)
        inside = np.all((u >= 0.0) & (u < shape - 1), axis=1)
        dist = np.full(len(points), self.pad, dtype=np.float32)
        label = np.full(len(points), -1, dtype=np.int32)
        if not inside.any():
            return dist, label
        u = u[inside]
        i = np.floor(u).astype(np.intp)
        w = (u - i).astype(np.float32)
        # Flat indices of the 8 corners: one gather each from the raveled grid.
        strides = np.array([shape[1] * shape[2], shape[2], 1])
        base = i @ strides
        flat = self.values.ravel()
        acc = np.zeros(len(u), dtype=np.float32)
        for dx in (0, 1):
            wx = w[:, 0] if dx else 1.0 - w[:, 0]
            for dy in (0, 1):
                wy = w[:, 1] if dy else 1.0 - w[:, 1]
                for dz in (0, 1):
                    wz = w[:, 2] if dz else 1.0 - w[:, 2]
                    acc += wx * wy * wz * flat[base + dx * strides[0] + dy * strides[1] + dz * strides[2]]
        dist[inside] = acc
        nearest = np.rint(u).astype(np.intp) @ strides
        label[inside] = self.labels.ravel()[nearest]
        return dist, label
