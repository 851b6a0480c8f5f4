"""Which body and geom pairs MuJoCo would test for contact, so the sphere model tests the same.

MuJoCo's rules (``mj_collision``'s broad-phase filter): never two geoms of one weld body; never
a weld body and its weld parent unless ``filterparent`` is disabled (bodies welded to the world
excepted); never a pair named in ``<exclude>``; and only geoms whose ``contype`` and
``conaffinity`` bits match.
"""

from __future__ import annotations

import mujoco
import numpy as np


def body_pair_filtered(model: mujoco.MjModel, b1: int, b2: int) -> bool:
    """True when MuJoCo never collides bodies ``b1`` and ``b2``."""
    w1, w2 = int(model.body_weldid[b1]), int(model.body_weldid[b2])
    if w1 == w2:
        return True
    filterparent = not (model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_FILTERPARENT)
    p1 = int(model.body_weldid[model.body_parentid[w1]])
    p2 = int(model.body_weldid[model.body_parentid[w2]])
    if filterparent and w1 != 0 and w2 != 0 and (w1 == p2 or w2 == p1):
        return True
    lo, hi = min(b1, b2), max(b1, b2)
    return bool(np.any(model.exclude_signature == (lo << 16) + hi))


def geoms_compatible(model: mujoco.MjModel, g1: np.ndarray, g2: np.ndarray) -> np.ndarray:
    """Element-wise: do geoms ``g1`` and ``g2`` pass MuJoCo's contype/conaffinity test?"""
    ct, ca = model.geom_contype, model.geom_conaffinity
    return ((ct[g1] & ca[g2]) | (ct[g2] & ca[g1])) != 0


def self_pairs(model: mujoco.MjModel, bodies: list[int], extra: set[frozenset[int]]) -> list[tuple[int, int]]:
    """Body pairs among ``bodies`` that MuJoCo tests (minus ``extra`` exclusions), ``a < b``."""
    out = []
    for i, a in enumerate(bodies):
        for b in bodies[i + 1 :]:
            if not body_pair_filtered(model, a, b) and frozenset((a, b)) not in extra:
                out.append((a, b))
    return out
