"""Boolean masks over MuJoCo ids: indexing one is ~10x cheaper than ``np.isin`` in code that
runs at every control tick or recorded state."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np


def id_mask(n: int, ids: Iterable[int]) -> np.ndarray:
    """(n,) bool, True at ``ids`` (negative ids, MuJoCo's "none", are left out)."""
    out = np.zeros(n, bool)
    idx = [int(i) for i in ids if int(i) >= 0]
    out[np.asarray(idx, dtype=int)] = True
    return out


def pair_mask(n: int, a: Iterable[int], b: Iterable[int]) -> np.ndarray:
    """(n, n) bool, True where one id is in ``a`` and the other in ``b`` (either order): one
    lookup per contact pair instead of four masks and three boolean operations."""
    in_a, in_b = id_mask(n, a), id_mask(n, b)
    return np.outer(in_a, in_b) | np.outer(in_b, in_a)
