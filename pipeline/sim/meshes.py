"""Decimated copies of visual meshes, cached on disk, for fast offscreen rendering.

llvmpipe rendering is triangle-bound: the full G1 meshes render at about 3 fps, meshes with
95 % of their triangles removed at 60-77 fps. Collision geometry is untouched (the G1's
collision geoms are primitives), so physics does not change.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

CACHE_VERSION = "1"


def decimated_mesh(source: Path, cache_dir: Path, target_reduction: float) -> Path:
    """Return a cached STL of ``source`` with ``target_reduction`` of its triangles removed."""
    if target_reduction <= 0.0:
        return source
    key = hashlib.sha256(source.read_bytes() + f"{target_reduction:.4f}/{CACHE_VERSION}".encode()).hexdigest()[:16]
    out = cache_dir / f"{source.stem}-{key}.stl"
    if out.exists():
        return out
    import fast_simplification
    import trimesh

    mesh = trimesh.load(source, force="mesh", process=True)
    points, faces = fast_simplification.simplify(
        np.asarray(mesh.vertices, dtype=np.float32),
        np.asarray(mesh.faces, dtype=np.int64),
        target_reduction=target_reduction,
    )
    if len(faces) < 4:  # tiny meshes: keep the original rather than a degenerate one
        return source
    cache_dir.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp-{os.getpid()}")
    trimesh.Trimesh(points, faces, process=False).export(tmp, file_type="stl")
    os.replace(tmp, out)
    return out
