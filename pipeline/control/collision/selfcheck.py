"""Robot self-collision: sphere pairs of the body pairs MuJoCo tests, with a three-level broad phase.

Body bounding spheres first; near body pairs then test their super-cluster pairs (up to
``SUPER`` clusters each, so a foot sole of 21 clusters is 6 bounds, not 21), near super pairs
their cluster pairs (``clusters``), and only cluster pairs whose bounding spheres overlap test
their ``GROUP x GROUP`` sphere pairs. A flat foot sole of 69 spheres then costs a few tests
against the shin or the other foot, not 69 x 9 sphere tests. A super-cluster's bound encloses
its clusters' bounds, so the middle level drops no cluster pair the cluster test would keep.

``limit`` (the world's least distance, computed first) prunes further: a self pair only
matters where it is nearer than everything else, so bounds farther apart than that are
skipped, with the same least distance wherever it is below the limit.
"""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.control.collision.clusters import GROUP, Clusters, split
from pipeline.control.collision.model import SphereSet
from pipeline.control.collision.pairs import geoms_compatible

SUPER = 4  # clusters per super-cluster
BOUND_SLACK = 1e-4  # m: on bounds that must enclose others, and on ``limit`` (float32 rounding)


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
        # Super-clusters: a body's clusters split by median cuts of their centres; each bound
        # encloses its clusters' bounding spheres (plus slack for float32 world coordinates).
        groups, supers_of = [], {}
        for b in self.bodies:
            supers_of[b] = []
            for g in split(np.array(clusters.of_body[b]), cluster_mean, SUPER):
                supers_of[b].append(len(groups))
                groups.append(g)
        self.super_members = np.array([np.resize(g, SUPER) for g in groups], dtype=np.intp)  # (Q, SUPER)
        super_mean = cluster_mean[self.super_members].mean(axis=1)
        far = np.linalg.norm(cluster_mean[self.super_members] - super_mean[:, None], axis=2)
        self.super_bound = ((far + clusters.bound[self.super_members]).max(axis=1) + BOUND_SLACK).astype(np.float32)
        # Body pair -> its super pairs -> their cluster pairs (contiguous ranges).
        sa, sb, s_start, ca, cb, c_start, s_test, c_test = [], [], [], [], [], [], [], []
        for a, b in body_pairs:
            s_start.append(len(sa))
            multi_super = len(supers_of[a]) * len(supers_of[b]) > 1
            multi_cluster = len(clusters.of_body[a]) * len(clusters.of_body[b]) > 1
            for i in supers_of[a]:
                for j in supers_of[b]:
                    sa.append(i)
                    sb.append(j)
                    c_start.append(len(ca))
                    s_test.append(multi_super)
                    for k in groups[i]:
                        for m in groups[j]:
                            ca.append(k)
                            cb.append(m)
                            # a pair of one-cluster bodies has nothing to gain from a cluster test
                            c_test.append(multi_cluster)
        self.pa = np.array([slot[a] for a, _ in body_pairs], dtype=np.intp)
        self.pb = np.array([slot[b] for _, b in body_pairs], dtype=np.intp)
        self.s_start = np.array(s_start, dtype=np.intp)
        self.s_count = np.diff(np.append(self.s_start, len(sa))).astype(np.intp)
        self.sa, self.sb = np.array(sa, dtype=np.intp), np.array(sb, dtype=np.intp)
        self.s_test = np.array(s_test, dtype=bool)
        self.c_start = np.array(c_start, dtype=np.intp)
        self.c_count = np.diff(np.append(self.c_start, len(ca))).astype(np.intp)
        self.ca, self.cb = np.array(ca, dtype=np.intp), np.array(cb, dtype=np.intp)
        self.c_test = np.array(c_test, dtype=bool)
        ga, gb = spheres.geom[self.members[self.ca]], spheres.geom[self.members[self.cb]]
        ok = geoms_compatible(model, ga[:, :, None], gb[:, None, :])  # (P, GROUP, GROUP)
        rsum = radii[self.members[self.ca]][:, :, None] + radii[self.members[self.cb]][:, None, :]
        self.rsum = np.where(ok, rsum, -np.inf).astype(np.float32)  # incompatible: never touch

    def distances(
        self, c: np.ndarray, centre: np.ndarray, limit: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Least self-pair distance per configuration (inf when no bounding spheres overlap) and
        its two sphere ids; ``c`` is (B, S, 3) world centres, ``centre`` the cluster centres.

        ``limit`` (B,): only distances below it matter (the world's least distance, which a
        self pair must beat): bounding spheres that are ``limit`` or more apart are skipped.
        Where the least self distance is below ``limit`` it is the same as without; elsewhere
        the result may be larger (inf), never smaller.
        """
        batch = len(c)
        best = np.full(batch, np.inf, dtype=np.float32)
        s1 = np.full(batch, -1)
        s2 = np.full(batch, -1)
        if not len(self.ca):
            return best, s1, s2
        # Bounds must overlap by more than -limit (a negative limit: by its depth); the slack
        # covers float32 rounding of the sphere distances against the bounds.
        lim = None if limit is None else np.minimum(limit + BOUND_SLACK, 0.0).astype(np.float32)
        body_centre = np.stack([centre[:, k].mean(axis=1) for k in self.body_clusters], axis=1)
        gap = body_centre[:, self.pa] - body_centre[:, self.pb]
        reach = self.body_bound[self.pa] + self.body_bound[self.pb]
        cfg, bp = np.nonzero(_near(np.einsum("bpk,bpk->bp", gap, gap), reach, None if lim is None else lim[:, None]))
        # Near (configuration, body pair) -> its super pairs, tested where there are several.
        cfg, sp = _expand(cfg, bp, self.s_start, self.s_count)
        test = np.flatnonzero(self.s_test[sp])
        if len(test):
            sc = centre[:, self.super_members].mean(axis=2)
            a, b = self.sa[sp[test]], self.sb[sp[test]]
            keep = np.ones(len(cfg), dtype=bool)
            keep[test] = _near_flat(sc, cfg[test], a, b, self.super_bound[a] + self.super_bound[b], lim)
            cfg, sp = cfg[keep], sp[keep]
        # Near (configuration, super pair) -> its cluster pairs.
        cfg, pair = _expand(cfg, sp, self.c_start, self.c_count)
        test = np.flatnonzero(self.c_test[pair])
        ca, cb = self.ca[pair[test]], self.cb[pair[test]]
        keep = np.ones(len(cfg), dtype=bool)
        keep[test] = _near_flat(centre, cfg[test], ca, cb, self.bound[ca] + self.bound[cb], lim)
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


def _expand(cfg: np.ndarray, parent: np.ndarray, start: np.ndarray, count: np.ndarray):
    """Each (configuration, parent) -> (configuration, child) for the parent's children, the
    index range ``start[parent] .. + count[parent]``."""
    n = count[parent]
    child = np.repeat(start[parent] - np.cumsum(n) + n, n) + np.arange(int(n.sum()))
    return np.repeat(cfg, n), child


def _near(gap2: np.ndarray, reach: np.ndarray, lim: np.ndarray | None) -> np.ndarray:
    """Bounding spheres ``reach`` (sum of radii) at squared distance ``gap2`` overlap (by more
    than ``-lim`` where given)."""
    near = gap2 < reach * reach
    if lim is not None:
        shrunk = np.maximum(reach + lim, 0.0)
        near &= gap2 < shrunk * shrunk
    return near


def _near_flat(centres, cfg, a, b, reach, lim) -> np.ndarray:
    """``_near`` for bounds ``a`` and ``b`` of (B, K, 3) ``centres`` in configurations ``cfg``."""
    # Flat indices: numpy gathers one index array much faster than two.
    flat, nk = centres.reshape(-1, 3), centres.shape[1]
    base = cfg * nk
    gap = flat[base + a] - flat[base + b]
    return _near(np.einsum("nk,nk->n", gap, gap), reach, None if lim is None else lim[cfg])
