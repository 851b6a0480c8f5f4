"""Id masks: the lookups contact checks index at every tick."""

from __future__ import annotations

import numpy as np

from pipeline.spatial import id_mask, pair_mask


def test_id_mask_leaves_out_none_ids():
    np.testing.assert_array_equal(id_mask(5, [3, -1, 0]), [True, False, False, True, False])
    assert not id_mask(4, []).any()


def test_pair_mask_matches_either_order_only():
    t = pair_mask(6, [1, 2], [4])
    pairs = {(int(i), int(j)) for i, j in zip(*np.nonzero(t), strict=True)}
    assert pairs == {(1, 4), (4, 1), (2, 4), (4, 2)}
    assert not pair_mask(3, [0], []).any()
