"""Fit a union of spheres to one convex polytope: tangent candidates + greedy set cover.

1. Sample the surface (``sampling.sample_surface``), every surface point within the
   sampling's covering radius of a sample.
2. From each sample walk inward along its face normal to the largest inscribed ball (radius =
   distance to the nearest surface, a medial-axis ball; exact for a polytope: the nearest face
   plane), stopping early if the inflated ball would no longer contain the sample.
3. Points to cover: the surface samples and, so that a thing fully inside the geom is not
   missed, interior points (the ball centres and points halfway along each walk).
4. Greedy set cover over the balls inflated by ``margin`` (+ the chord error of a tessellated
   primitive): repeatedly take the ball covering most uncovered points, a point counting as
   covered ``coverage_tol`` inside. Each point is covered by its own ball
   (``margin > coverage_tol``), so the cover always completes.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from pipeline.control.collision.geometry import ConvexShape
from pipeline.control.collision.sampling import sample_surface, unique_rows

CHUNK = 2048  # samples per (samples x faces) block
BISECTIONS = 14


@dataclass(frozen=True)
class FitSettings:
    margin: float
    sample_spacing: float
    coverage_tol: float

    def key(self) -> str:
        return f"m{self.margin:.5f}/s{self.sample_spacing:.5f}/t{self.coverage_tol:.5f}/v3"


def fit_spheres(shape: ConvexShape, settings: FitSettings) -> tuple[np.ndarray, np.ndarray]:
    """Centres (K, 3) and inflated radii (K,) of spheres covering ``shape`` within the margin."""
    if settings.margin <= settings.coverage_tol:
        raise ValueError("collision: margin must exceed coverage_tol (every sample must be coverable)")
    step = settings.sample_spacing
    points, face = sample_surface(shape.vertices, shape.faces, step)
    keep = unique_rows(points, 1e-7)  # one face per point: edge points come once per face
    points, face = points[keep], face[keep]
    normals = shape.normals[face]
    inflate = settings.margin + shape.chord
    depth, inscribed = inscribed_walk(shape, points, face, inflate - settings.coverage_tol - 1e-6)
    centres = points - depth[:, None] * normals
    halfway = points - 0.5 * depth[:, None] * normals
    # Targets, each with the sample whose ball covers it by construction.
    interior_pts = np.concatenate([centres, halfway])
    inner = unique_rows(interior_pts, 2.0 * step)  # deep inside, coarser suffices
    targets = np.concatenate([points, interior_pts[inner]])
    source = np.concatenate([np.arange(len(points)), inner % len(points)])
    radius = inscribed + inflate
    reach = radius - settings.coverage_tol
    # Many walks end at nearly the same ball (a box face's samples share the mid-plane): keep
    # the deepest per cell, the cell growing with the ball so that big balls stay few.
    cell = np.maximum(step, 0.5 * inscribed)
    level = np.floor(np.log2(cell / (0.5 * step))).astype(np.int64)
    keys = np.concatenate([level[:, None], np.floor(centres / cell[:, None]).astype(np.int64)], axis=1)
    order = np.argsort(-inscribed, kind="stable")  # np.unique keeps the first: the largest
    cand = order[np.unique(keys[order], axis=0, return_index=True)[1]]
    tree = cKDTree(targets)
    members = _members(tree, centres[cand], reach[cand])
    # A target whose own ball was merged away may lie outside every kept ball: give it back.
    hit = np.zeros(len(targets), dtype=bool)
    for m in members:
        hit[m] = True
    extra = np.setdiff1d(np.unique(source[~hit]), cand)
    cand = np.concatenate([cand, extra])
    members += _members(tree, centres[extra], reach[extra])
    chosen = _greedy_cover(len(targets), members, reach[cand])
    return centres[cand[chosen]], radius[cand[chosen]]


def inscribed_walk(shape: ConvexShape, points, face, slack: float) -> tuple[np.ndarray, np.ndarray]:
    """Per surface point ``p`` on ``face``: depth ``t`` along ``-n_f`` and the radius ``D`` of
    the largest ball inside the polytope centred at ``p - t n_f``.

    Inside a convex polytope the distance to the surface is the distance to the nearest face
    plane, ``D(t) = min_g a_g + k_g t`` with ``a_g = b_g - n_g . p`` and ``k_g = n_g . n_f``:
    concave in ``t``. We take its maximum (bisection on the slope of the active plane), but no
    deeper than where ``t - D(t)`` reaches ``slack``, so the ball inflated by ``slack`` still
    contains ``p``. (At a polytope vertex no ball is tangent at ``p``, which is why the ball is
    not required to touch it.)
    """
    depth, radius = np.empty(len(points)), np.empty(len(points))
    n, b = shape.normals, shape.offsets
    extent = float(np.ptp(shape.vertices, axis=0).max())
    for s in range(0, len(points), CHUNK):
        p, f = points[s : s + CHUNK], face[s : s + CHUNK]
        a = np.maximum(b[None, :] - p @ n.T, 0.0)
        k = np.minimum(n[f] @ n.T, 1.0)
        rows = np.arange(len(p))
        lo, hi = np.zeros(len(p)), np.full(len(p), extent)
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            active = np.argmin(a + k * mid[:, None], axis=1)
            rising = k[rows, active] > 0.0
            lo, hi = np.where(rising, mid, lo), np.where(rising, hi, mid)
        # t - D(t) = max_g (1 - k_g) t - a_g is increasing: the slack bound is closed form.
        with np.errstate(divide="ignore"):
            bound = np.where(k < 1.0 - 1e-9, (a + slack) / np.maximum(1.0 - k, 1e-12), np.inf).min(axis=1)
        t = np.minimum(lo, bound)
        depth[s : s + CHUNK] = t
        radius[s : s + CHUNK] = np.min(a + k * t[:, None], axis=1)
    return depth, np.maximum(radius, 0.0)


def _members(tree: cKDTree, centres: np.ndarray, reach: np.ndarray) -> list[np.ndarray]:
    lists = tree.query_ball_point(centres, np.maximum(reach, 0.0), return_sorted=False)
    return [np.asarray(m, dtype=np.int64) for m in lists]


def _greedy_cover(n_targets: int, members: list[np.ndarray], reach: np.ndarray) -> list[int]:
    """Lazy greedy set cover: indices of candidates whose member lists cover all targets."""
    covered = np.zeros(n_targets, dtype=bool)
    # Heap of (-gain, -reach, index): most new points first, the larger sphere on ties.
    heap = [(-len(m), -float(reach[i]), i) for i, m in enumerate(members) if len(m)]
    heapq.heapify(heap)
    chosen: list[int] = []
    left = n_targets
    while left and heap:
        _, neg_reach, i = heapq.heappop(heap)
        gain = int(np.count_nonzero(~covered[members[i]]))
        if gain == 0:
            continue
        if heap and gain < -heap[0][0]:
            heapq.heappush(heap, (-gain, neg_reach, i))  # stale: re-rank with its true gain
            continue
        chosen.append(i)
        covered[members[i]] = True
        left -= gain
    if left:
        raise RuntimeError(f"sphere fit: {left} samples left uncovered")  # cannot happen, see above
    return chosen
