"""MuJoCo ids by name, and id masks: the lookups contact checks index at every tick."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.errors import ConfigError
from pipeline.spatial import id_mask, mj_id, pair_mask


def test_id_mask_leaves_out_none_ids():
    np.testing.assert_array_equal(id_mask(5, [3, -1, 0]), [True, False, False, True, False])
    assert not id_mask(4, []).any()


def test_pair_mask_matches_either_order_only():
    t = pair_mask(6, [1, 2], [4])
    pairs = {(int(i), int(j)) for i, j in zip(*np.nonzero(t), strict=True)}
    assert pairs == {(1, 4), (4, 1), (2, 4), (4, 2)}
    assert not pair_mask(3, [0], []).any()


def _model():
    import mujoco

    return mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><geom name='floor' type='plane' size='1 1 .1'/>"
        "<body name='box'><joint name='slide' type='slide'/><geom name='box/g' size='.1'/>"
        "<site name='box/top'/></body></worldbody></mujoco>"
    )


def test_mj_id_finds_every_kind():
    m = _model()
    assert mj_id(m, "body", "box") == 1
    assert mj_id(m, "geom", "floor") == 0 and mj_id(m, "geom", "box/g") == 1
    assert mj_id(m, "joint", "slide") == 0
    assert mj_id(m, "site", "box/top") == 0


def test_mj_id_names_a_missing_name_unless_optional():
    m = _model()
    with pytest.raises(ConfigError, match=r"^conf/robot: hands.palm_sites: no site 'left_palm' in the model$"):
        mj_id(m, "site", "left_palm", where="conf/robot: hands.palm_sites")
    with pytest.raises(ConfigError, match=r"^the scene: no body 'box/top' in the model$"):
        mj_id(m, "body", "box/top")  # a site's name is not a body's
    assert mj_id(m, "body", "box/top", optional=True) == -1
