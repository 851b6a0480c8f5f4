"""Robot spheres against the world: distance grids of world bodies, and plane half-spaces.

Per world body, cluster centres (``clusters``) are looked up first at the nearest grid point:
``f`` is 1-Lipschitz, so a cluster whose value, less half a cell diagonal, is above its bound
cannot touch the body. Only the remaining clusters look up their spheres, with trilinear
interpolation.
"""

from __future__ import annotations

import numpy as np

from pipeline.control.collision.clusters import GROUP, Clusters
from pipeline.control.collision.grid import DistanceGrid


class WorldCheck:
    def __init__(self, grids: list[DistanceGrid], plane_geoms: list[int], clusters: Clusters):
        self.grids, self.plane_geoms, self.clusters = grids, plane_geoms, clusters

    def distances(self, c, centre, radius, allowed, world_pose, plane_pose):
        """Least distance per configuration, its robot sphere and the other geom (-1: none).

        Args:
            c: (B, S, 3) robot sphere centres; ``centre``: (B, K, 3) cluster centres.
            radius: (S, targets) effective radii (shrinking applied); targets are the grids'
                bodies, then the planes.
            allowed: (S, targets) contacts never reported.
            world_pose: per grid (position, rotation matrix); ``plane_pose``: per plane
                (point, unit normal).
        """
        batch = len(c)
        best = np.full(batch, np.inf, dtype=np.float32)
        sphere = np.full(batch, -1)
        other = np.full(batch, -1)
        members, bound = self.clusters.members, self.clusters.bound
        for t, (grid, (p, mat)) in enumerate(zip(self.grids, world_pose, strict=True)):
            active = np.flatnonzero(~allowed[members, t].all(axis=1))
            if not len(active):
                continue
            p, mat = p.astype(np.float32), mat.astype(np.float32)
            coarse = grid.nearest(((centre[:, active] - p) @ mat).reshape(-1, 3)).reshape(batch, -1)
            cfg, k = np.nonzero(coarse - 0.87 * grid.resolution < bound[active])
            if not len(cfg):
                continue
            ids = members[active[k]]  # (N, GROUP)
            f, label = grid.query(((c[cfg[:, None], ids] - p) @ mat).reshape(-1, 3))
            d = f.reshape(-1, GROUP) - radius[ids, t]
            d[allowed[ids, t]] = np.inf
            j = np.argmin(d, axis=1)
            rows = np.arange(len(cfg))
            _merge(best, sphere, other, cfg, d[rows, j], ids[rows, j], label.reshape(-1, GROUP)[rows, j])
        nw = len(self.grids)
        rows = np.arange(batch)
        for i, (p, normal) in enumerate(plane_pose):
            cols = np.flatnonzero(~allowed[:, nw + i])
            if not len(cols):
                continue
            d = (c[:, cols] - p.astype(np.float32)) @ normal.astype(np.float32) - radius[cols, nw + i]
            j = np.argmin(d, axis=1)
            _merge(best, sphere, other, rows, d[rows, j], cols[j], np.full(batch, self.plane_geoms[i]))
        return best, sphere, other


def _merge(best, sphere, other, cfg, value, sphere_id, other_id) -> None:
    """Keep, per configuration, the smallest of ``value`` (``cfg`` may repeat)."""
    np.minimum.at(best, cfg, value)
    win = np.flatnonzero(value == best[cfg])
    sphere[cfg[win]] = sphere_id[win]
    other[cfg[win]] = other_id[win]
