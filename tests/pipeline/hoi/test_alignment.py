"""A retrieved motion aligned to the query's object conditions (pipeline/hoi/alignment.py)."""

from dataclasses import replace

import numpy as np
from hoi_synth import piecewise_linear

from pipeline.hoi import rotation as rot
from pipeline.hoi.alignment import align_to_query, first_contact
from pipeline.hoi.query import query_from_keys


def _lift(n: int = 40, touch: int = 15, seed: int = 0):
    """A motion whose object rests until both hands touch at ``touch``, then rises."""
    seq = piecewise_linear([touch, 30], n=n, seed=seed)
    obj = np.tile([2.0, 0.1, 0.8], (n, 1))
    obj[touch:, 2] += np.linspace(0.0, 0.3, n - touch)
    obj[touch:, 0] -= np.linspace(0.0, 0.1, n - touch)
    contacts = np.zeros((n, 4))
    contacts[touch:, :2] = 1.0
    return replace(seq, obj_pos=obj, contacts=contacts)


def test_the_object_meets_the_querys_conditions_and_the_body_follows():
    keys, truth = _lift(seed=0), _lift(seed=0)
    shift = np.array([0.03, -0.02, 0.01])
    truth = replace(truth, obj_pos=truth.obj_pos + shift)  # the same lift of a moved box
    yaw = rot.rot_z(0.05)
    truth.obj_rot = rot.matrix_to_6d(yaw[None] @ rot.sixd_to_matrix(truth.obj_rot))
    query = query_from_keys(truth, "toy", "lift the box", 4)
    out = align_to_query(keys, query)
    c = first_contact(keys)
    assert c == 15
    np.testing.assert_allclose(out.obj_pos[:c], np.tile(truth.obj_pos[0], (c, 1)), atol=1e-12)  # at rest, moved
    np.testing.assert_allclose(out.obj_pos[-1], query.target, atol=1e-12)
    for g, xy in query.waypoints.items():
        np.testing.assert_allclose(out.obj_pos[g, :2], xy, atol=1e-12)
    np.testing.assert_allclose(out.obj_rot, truth.obj_rot, atol=1e-9)
    # The body starts where the query's does and reaches the moved object by the first contact.
    np.testing.assert_allclose(out.root_pos[0], keys.root_pos[0], atol=1e-12)
    np.testing.assert_allclose(out.root_pos[c:, :2] - keys.root_pos[c:, :2], np.tile(shift[:2], (40 - c, 1)),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(out.root_pos[:, 2], keys.root_pos[:, 2])
    moved = np.broadcast_to((out.root_pos - keys.root_pos)[:, None, :], keys.keypoints.shape)
    np.testing.assert_allclose(out.keypoints - keys.keypoints, moved, atol=1e-12)
    np.testing.assert_array_equal(out.joints, keys.joints)
    step = np.diff(out.root_pos[: c + 1, :2] - keys.root_pos[: c + 1, :2], axis=0)
    assert np.all(step @ shift[:2] >= -1e-12)  # the approach ramps in monotonically


def test_a_motion_already_on_the_conditions_is_unchanged():
    keys = _lift(seed=1)
    out = align_to_query(keys, query_from_keys(keys, "toy", "lift the box", 4))
    for name in ("root_pos", "keypoints", "obj_pos", "obj_rot"):
        np.testing.assert_allclose(getattr(out, name), getattr(keys, name), atol=1e-12)
