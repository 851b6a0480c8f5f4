"""Clusters of a few robot spheres each: the broad phase of both world and self checks.

A body's spheres are split by median cuts along the longest axis into groups of at most
``GROUP``, each bounded by a sphere about the mean of its members' centres. A rigid motion keeps
means, so the bounding centres of a configuration are computed from the world sphere centres
directly, with no per-cluster frame.
"""

from __future__ import annotations

import numpy as np

from pipeline.control.collision.model import SphereSet

GROUP = 4


class Clusters:
    def __init__(self, spheres: SphereSet):
        self.of_body: dict[int, list[int]] = {}
        members = []
        for b in np.unique(spheres.body):
            self.of_body[int(b)] = []
            for group in split(np.flatnonzero(spheres.body == b), spheres.centres):
                self.of_body[int(b)].append(len(members))
                members.append(np.resize(group, GROUP))  # pad by repeating: same minimum
        self.members = np.array(members, dtype=np.intp)  # (K, GROUP) sphere ids
        mean = spheres.centres[self.members].mean(axis=1)
        dist = np.linalg.norm(spheres.centres[self.members] - mean[:, None], axis=2)
        self.bound = (dist + spheres.radii[self.members]).max(axis=1).astype(np.float32)

    def __len__(self) -> int:
        return len(self.members)

    def centres(self, c: np.ndarray) -> np.ndarray:
        """(B, S, 3) sphere centres -> (B, K, 3) cluster centres."""
        return c[:, self.members].mean(axis=2)


def split(idx: np.ndarray, centres: np.ndarray, size: int = GROUP) -> list[np.ndarray]:
    """``idx`` split by median cuts of ``centres[idx]`` along the longest axis into groups of
    at most ``size``."""
    if len(idx) <= size:
        return [idx]
    pts = centres[idx]
    axis = int(np.argmax(np.ptp(pts, axis=0)))
    order = idx[np.argsort(pts[:, axis], kind="stable")]
    half = len(order) // 2
    return split(order[:half], centres, size) + split(order[half:], centres, size)
