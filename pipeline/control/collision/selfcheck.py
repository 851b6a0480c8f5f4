"""Robot self-collision: sphere pairs of the body pairs MuJoCo tests, with a cluster broad phase.

Each body has a bounding sphere, and its spheres are split into clusters of at most ``GROUP``
spheres (median splits along the longest axis), each with a bounding sphere about the mean of
its members' centres (a rigid motion keeps means, so bounding centres are computed from the
world centres directly). Near body pairs test their cluster pairs, and only cluster pairs whose
bounding spheres overlap test their ``GROUP x GROUP`` sphere pairs. A flat foot sole of 60 spheres then
costs a few cluster tests against the shin, not 60 x 9 sphere tests.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.control.collision.model import SphereSet
from pipeline.control.collision.pairs import geoms_compatible

GROUP = 4


def _split(idx: np.ndarray, centres: np.ndarray) -> list[np.ndarray]:
    if len(idx) <= GROUP:
        return [idx]
    pts = centres[idx]
    axis = int(np.argmax(np.ptp(pts, axis=0)))
    order = idx[np.argsort(pts[:, axis], kind="stable")]
    half = len(order) // 2
    return _split(order[:half], centres) + _split(order[half:], centres)


class SelfPairs:
    def __init__(self, model: mujoco.MjModel, spheres: SphereSet, body_pairs: list[tuple[int, int]]):
        clusters: dict[int, list[int]] = {}
        members = []
        for b in np.unique(spheres.body):
            clusters[int(b)] = []
            for group in _split(np.flatnonzero(spheres.body == b), spheres.centres):
                clusters[int(b)].append(len(members))
                members.append(np.resize(group, GROUP))  # pad by repeating: same minimum
        self.members = np.array(members, dtype=np.intp)  # (K, GROUP) sphere ids
        mean = spheres.centres[self.members].mean(axis=1)
        dist = np.linalg.norm(spheres.centres[self.members] - mean[:, None], axis=2)
        self.bound = (dist + spheres.radii[self.members]).max(axis=1).astype(np.float32)
        self.radii = spheres.radii.astype(np.float32)
        # Body-level bounding spheres first, then the cluster pairs of each near body pair.
        self.bodies = sorted(clusters)
        slot = {b: i for i, b in enumerate(self.bodies)}
        self.body_members = [np.flatnonzero(spheres.body == b) for b in self.bodies]
        body_mean = np.array([spheres.centres[m].mean(axis=0) for m in self.body_members])
        self.body_bound = np.array(
            [
                np.max(np.linalg.norm(spheres.centres[m] - body_mean[i], axis=1) + spheres.radii[m])
                for i, m in enumerate(self.body_members)
            ],
            dtype=np.float32,
        )
        ca, cb, start = [], [], []
        for a, b in body_pairs:
            start.append(len(ca))
            for i in clusters[a]:
                for j in clusters[b]:
                    ca.append(i)
                    cb.append(j)
        self.pa = np.array([slot[a] for a, _ in body_pairs], dtype=np.intp)
        self.pb = np.array([slot[b] for _, b in body_pairs], dtype=np.intp)
        self.start = np.array(start, dtype=np.intp)
        self.count = np.diff(np.append(self.start, len(ca))).astype(np.intp)
        self.ca, self.cb = np.array(ca, dtype=np.intp), np.array(cb, dtype=np.intp)
        ga, gb = spheres.geom[self.members[self.ca]], spheres.geom[self.members[self.cb]]
        ok = geoms_compatible(model, ga[:, :, None], gb[:, None, :])  # (P, GROUP, GROUP)
        self.rsum = (
            self.radii[self.members[self.ca]][:, :, None] + self.radii[self.members[self.cb]][:, None, :]
        )
        self.rsum = np.where(ok, self.rsum, -np.inf).astype(np.float32)  # incompatible: never touch

    def distances(self, c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Least self-pair distance per configuration (inf when no bounding spheres overlap) and
        its two sphere ids; ``c`` is (B, S, 3) world centres."""
        batch = len(c)
        best = np.full(batch, np.inf, dtype=np.float32)
        s1 = np.full(batch, -1)
        s2 = np.full(batch, -1)
        if not len(self.ca):
            return best, s1, s2
        body_centre = np.stack([c[:, m].mean(axis=1) for m in self.body_members], axis=1)  # (B, nb, 3)
        gap = np.linalg.norm(body_centre[:, self.pa] - body_centre[:, self.pb], axis=2)
        cfg, bp = np.nonzero(gap < self.body_bound[self.pa] + self.body_bound[self.pb])
        # Expand each near (configuration, body pair) into its cluster pairs.
        n = self.count[bp]
        cfg = np.repeat(cfg, n)
        pair = np.repeat(self.start[bp] - np.cumsum(n) + n, n) + np.arange(int(n.sum()))
        centre = c[:, self.members].mean(axis=2)  # (B, clusters, 3)
        near = (
            np.linalg.norm(centre[cfg, self.ca[pair]] - centre[cfg, self.cb[pair]], axis=1)
            < self.bound[self.ca[pair]] + self.bound[self.cb[pair]]
        )
        cfg, pair = cfg[near], pair[near]
        if not len(cfg):
            return best, s1, s2
        ia, ib = self.members[self.ca[pair]], self.members[self.cb[pair]]  # (N, GROUP)
        pa, pb = c[cfg[:, None], ia], c[cfg[:, None], ib]  # (N, GROUP, 3)
        sq = np.einsum("bsk,bsk->bs", c, c)
        # |a - b|^2 through one batched matmul (numpy's fastest path for many tiny blocks);
        # float32 cancellation costs ~1 um at metre-scale coordinates.
        d2 = (
            sq[cfg[:, None], ia][:, :, None]
            + sq[cfg[:, None], ib][:, None, :]
            - 2.0 * (pa @ pb.transpose(0, 2, 1))
        )
        d = (np.sqrt(np.maximum(d2, 0.0)) - self.rsum[pair]).reshape(len(cfg), -1)
        k = np.argmin(d, axis=1)
        v = d[np.arange(len(cfg)), k]
        np.minimum.at(best, cfg, v)
        win = np.flatnonzero(v == best[cfg])  # ties: any winner names a deepest pair
        rows = cfg[win]
        s1[rows] = ia[win, k[win] // GROUP]
        s2[rows] = ib[win, k[win] % GROUP]
        return best, s1, s2
