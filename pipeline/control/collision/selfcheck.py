"""Robot self-collision: sphere pairs of the body pairs MuJoCo tests, with a two-level broad phase.

Body bounding spheres first; near body pairs then test their cluster pairs (``clusters``), and
only cluster pairs whose bounding spheres overlap test their ``GROUP x GROUP`` sphere pairs. A
flat foot sole of 60 spheres then costs a few cluster tests against the shin, not 60 x 9
sphere tests.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.control.collision.clusters import GROUP, Clusters
from pipeline.control.collision.model import SphereSet
from pipeline.control.collision.pairs import geoms_compatible


class SelfPairs:
    def __init__(
        self, model: mujoco.MjModel, spheres: SphereSet, clusters: Clusters, body_pairs: list[tuple[int, int]]
    ):
        self.clusters = clusters
        self.members, self.bound = clusters.members, clusters.bound
        radii = spheres.radii.astype(np.float32)
        self.bodies = sorted(clusters.of_body)
        slot = {b: i for i, b in enumerate(self.bodies)}
        # A body's bounding centre: the mean of its cluster centres (rigid-invariant too).
        self.body_clusters = [np.array(clusters.of_body[b]) for b in self.bodies]
        cluster_mean = spheres.centres[self.members].mean(axis=1)
        self.body_bound = np.zeros(len(self.bodies), dtype=np.float32)
        for i, b in enumerate(self.bodies):
            own = spheres.body == b
            mean = cluster_mean[self.body_clusters[i]].mean(axis=0)
            far = np.linalg.norm(spheres.centres[own] - mean, axis=1) + spheres.radii[own]
            self.body_bound[i] = far.max()
        ca, cb, start = [], [], []
        for a, b in body_pairs:
            start.append(len(ca))
            for i in clusters.of_body[a]:
                for j in clusters.of_body[b]:
                    ca.append(i)
                    cb.append(j)
        self.pa = np.array([slot[a] for a, _ in body_pairs], dtype=np.intp)
        self.pb = np.array([slot[b] for _, b in body_pairs], dtype=np.intp)
        self.start = np.array(start, dtype=np.intp)
        self.count = np.diff(np.append(self.start, len(ca))).astype(np.intp)
        self.ca, self.cb = np.array(ca, dtype=np.intp), np.array(cb, dtype=np.intp)
        ga, gb = spheres.geom[self.members[self.ca]], spheres.geom[self.members[self.cb]]
        ok = geoms_compatible(model, ga[:, :, None], gb[:, None, :])  # (P, GROUP, GROUP)
        rsum = radii[self.members[self.ca]][:, :, None] + radii[self.members[self.cb]][:, None, :]
        self.rsum = np.where(ok, rsum, -np.inf).astype(np.float32)  # incompatible: never touch

    def distances(self, c: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Least self-pair distance per configuration (inf when no bounding spheres overlap) and
        its two sphere ids; ``c`` is (B, S, 3) world centres, ``centre`` the cluster centres."""
        batch = len(c)
        best = np.full(batch, np.inf, dtype=np.float32)
        s1 = np.full(batch, -1)
        s2 = np.full(batch, -1)
        if not len(self.ca):
            return best, s1, s2
        body_centre = np.stack([centre[:, k].mean(axis=1) for k in self.body_clusters], axis=1)
        gap = body_centre[:, self.pa] - body_centre[:, self.pb]
        reach = self.body_bound[self.pa] + self.body_bound[self.pb]
        cfg, bp = np.nonzero(np.einsum("bpk,bpk->bp", gap, gap) < reach * reach)
        # Expand each near (configuration, body pair) into its cluster pairs; a pair of
        # one-cluster bodies has nothing to gain from a cluster test.
        n = self.count[bp]
        cfg = np.repeat(cfg, n)
        pair = np.repeat(self.start[bp] - np.cumsum(n) + n, n) + np.arange(int(n.sum()))
        test = np.flatnonzero(self.count[bp].repeat(n) > 1)
        ca, cb = self.ca[pair[test]], self.cb[pair[test]]
        # Flat indices: numpy gathers one index array much faster than two.
        flat_centre, nk = centre.reshape(-1, 3), centre.shape[1]
        base = cfg[test] * nk
        gap = flat_centre[base + ca] - flat_centre[base + cb]
        reach = self.bound[ca] + self.bound[cb]
        keep = np.ones(len(cfg), dtype=bool)
        keep[test] = np.einsum("nk,nk->n", gap, gap) < reach * reach
        cfg, pair = cfg[keep], pair[keep]
        if not len(cfg):
            return best, s1, s2
        ia, ib = self.members[self.ca[pair]], self.members[self.cb[pair]]  # (N, GROUP)
        flat, ns = c.reshape(-1, 3), c.shape[1]
        sq = np.einsum("nk,nk->n", flat, flat)[:, None]
        one = np.ones_like(sq)
        # |a - b|^2 = [a, |a|^2, 1] . [-2b, 1, |b|^2]: one batched matmul of (N, GROUP, 5) blocks
        # (numpy's fastest path for many tiny products); float32 cancellation costs ~1 um at
        # metre-scale coordinates.
        left = np.concatenate([flat, sq, one], axis=1)
        right = np.concatenate([-2.0 * flat, one, sq], axis=1)
        ja, jb = cfg[:, None] * ns + ia, cfg[:, None] * ns + ib
        d2 = left[ja] @ right[jb].transpose(0, 2, 1)
        d = (np.sqrt(np.maximum(d2, 0.0)) - self.rsum[pair]).reshape(len(cfg), -1)
        k = np.argmin(d, axis=1)
        v = d[np.arange(len(cfg)), k]
        np.minimum.at(best, cfg, v)
        win = np.flatnonzero(v == best[cfg])  # ties: any winner names a deepest pair
        rows = cfg[win]
        s1[rows] = ia[win, k[win] // GROUP]
        s2[rows] = ib[win, k[win] % GROUP]
        return best, s1, s2
