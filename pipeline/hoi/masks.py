"""Masked motion: the in-filling condition of one window.

``cond`` and ``mask`` have the tokens' shape ``[K, 1 + D]``; where ``mask`` is 1 the sample must
equal ``cond``. The mask holds:

- the **prefix** tokens in full (all channels): the initial humanoid and object pose for the
  first window, the previous window's last keys for the others;
- sparse **object waypoints**: object x, y on every ``waypoint_every``-th global key;
- the **final object target**: object x, y, z on the last key of the last window.
"""

from __future__ import annotations

import numpy as np

from pipeline.hoi.representation import FeatureLayout
from pipeline.hoi.windows import Window


def object_xy_channels(layout: FeatureLayout) -> np.ndarray:
    s = layout.slices["obj_pos"]
    return np.array([1 + s.start, 2 + s.start])


def object_pos_channels(layout: FeatureLayout) -> np.ndarray:
    s = layout.slices["obj_pos"]
    return np.arange(1 + s.start, 1 + s.stop)


def condition_mask(w: Window, k: int, layout: FeatureLayout, waypoint_every: int) -> np.ndarray:
    """[K, 1 + D] 0/1 mask of window ``w``."""
    mask = np.zeros((k, 1 + layout.dim), dtype=np.float32)
    mask[: w.prefix] = 1.0
    xy = object_xy_channels(layout)
    for slot in range(w.prefix, k):
        if (w.start + slot) % waypoint_every == 0:
            mask[slot, xy] = 1.0
    if w.is_last:
        mask[k - 1, object_pos_channels(layout)] = 1.0
    return mask
