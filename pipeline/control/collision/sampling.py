"""Deterministic surface samples of a triangle mesh with a bounded covering radius.

Each triangle is sampled on a lattice spanned by its two edges at the vertex opposite the
longest edge, ``step`` apart along each, plus its three edges at ``step``. Every point of the
triangle then lies within ``step`` of a sample (``step / sqrt(2)`` for right triangles, such as
box faces), which is what lets the fitter promise coverage of the continuous surface from
coverage of the samples. Unlike uniform subdivision, long thin faces (a table leg's sides) are
not oversampled along their short side.
"""

from __future__ import annotations

import numpy as np


def sample_surface(vertices: np.ndarray, faces: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Points on the mesh surface and the index of the face each came from.

    Args:
        vertices: (V, 3) mesh vertices.
        faces: (F, 3) vertex indices, counter-clockwise seen from outside.
        step: largest lattice spacing, m.

    Returns:
        ``points`` (N, 3) and ``face`` (N,); a point on a shared edge appears once per face.
    """
    tri = vertices[faces]  # (F, 3, 3)
    area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    face_ids = np.flatnonzero(area2 > 1e-12)
    tri = tri[face_ids]
    # Put the vertex opposite the longest edge first: the lattice edges are the two short ones.
    edge_len = np.stack([np.linalg.norm(tri[:, (k + 2) % 3] - tri[:, (k + 1) % 3], axis=1) for k in range(3)], axis=1)
    first = np.argmax(edge_len, axis=1)
    order = (first[:, None] + np.arange(3)[None, :]) % 3
    tri = np.take_along_axis(tri, order[:, :, None], axis=1)
    a, u, v = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    nu = np.maximum(1, np.ceil(np.linalg.norm(u, axis=1) / step)).astype(int)
    nv = np.maximum(1, np.ceil(np.linalg.norm(v, axis=1) / step)).astype(int)
    pts, ids = [], []
    # Faces with the same lattice shape are sampled together (most small faces are (1, 1)).
    for shape in np.unique(np.stack([nu, nv], axis=1), axis=0):
        sel = (nu == shape[0]) & (nv == shape[1])
        i, j = np.meshgrid(np.arange(shape[0] + 1), np.arange(shape[1] + 1), indexing="ij")
        s, t = (i / shape[0]).ravel(), (j / shape[1]).ravel()
        inside = s + t <= 1.0 + 1e-9
        s, t = s[inside], t[inside]
        p = a[sel, None] + s[None, :, None] * u[sel, None] + t[None, :, None] * v[sel, None]
        pts.append(p.reshape(-1, 3))
        ids.append(np.repeat(face_ids[sel], len(s)))
    # The long edge (u -> v) is not on the lattice unless nu == nv; sample it too.
    n_long = np.maximum(1, np.ceil(np.linalg.norm(v - u, axis=1) / step)).astype(int)
    for n in np.unique(n_long):
        sel = n_long == n
        w = np.linspace(0.0, 1.0, n + 1)
        p = (a + u)[sel, None] + w[None, :, None] * (v - u)[sel, None]
        pts.append(p.reshape(-1, 3))
        ids.append(np.repeat(face_ids[sel], n + 1))
    return np.concatenate(pts), np.concatenate(ids)


def unique_rows(points: np.ndarray, tol: float) -> np.ndarray:
    """Indices of one representative per ``tol``-sized voxel of ``points``."""
    keys = np.floor(points / tol).astype(np.int64)
    _, idx = np.unique(keys, axis=0, return_index=True)
    return np.sort(idx)
