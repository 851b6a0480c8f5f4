"""On-disk cache of fitted spheres and distance grids: one ``.npz`` per key, written atomically.

Keys are hashes of everything that determines the content (geometry and settings), so a stale
entry is never read: changing a geom or a setting simply misses and writes a new file.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from pipeline.paths import resolve


def digest(*parts: str | bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode() if isinstance(p, str) else p)
        h.update(b"\0")
    return h.hexdigest()[:24]


class ArrayCache:
    """``get(kind, key, build)``: the arrays stored under ``key``, built and stored on a miss."""

    def __init__(self, root: str | Path):
        self.root = resolve(root)
        self.hits = 0
        self.misses = 0

    def path(self, kind: str, key: str) -> Path:
        return self.root / f"{kind}-{key}.npz"

    def get(self, kind: str, key: str, build: Callable[[], dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
        path = self.path(kind, key)
        if path.exists():
            try:
                with np.load(path) as f:
                    out = {k: f[k] for k in f.files}
                self.hits += 1
                return out
            except (OSError, ValueError):  # a truncated file from a killed writer: rebuild it
                pass
        self.misses += 1
        arrays = build()
        self.root.mkdir(parents=True, exist_ok=True)
        # Write beside the target and rename: readers never see a partial file, and two
        # processes building the same key both end with a complete one.
        fd, tmp = tempfile.mkstemp(dir=self.root, prefix=f".{path.stem}-", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, **arrays)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return arrays
