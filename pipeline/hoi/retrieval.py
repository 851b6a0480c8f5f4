"""Retrieval by the conditioning: the training motion whose conditioning (initial state, object
waypoints, final object target) is nearest to a query's. The nearest-neighbour baseline
(:mod:`pipeline.hoi.evaluate`) retrieves dense motions with waypoints placed at fractions of
the span; retrieval-initialised sampling (``train_dit.sampling.init: retrieval``) retrieves key
sequences with waypoints placed at fractions of the key index, because a
:class:`~pipeline.hoi.generator.HoiQuery` names its waypoints by key, not by time. Either way
only the query's conditions are compared, never the rest of its motion."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.alignment import align_to_query
from pipeline.hoi.dit.configuration_dit import SamplingConfig
from pipeline.hoi.interpolation import interpolate
from pipeline.hoi.query import HoiQuery
from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global


def normalised(seq: HoiSequence, t: np.ndarray) -> np.ndarray:
    """Times ``t`` of ``seq`` as fractions of its span."""
    span = max(float(seq.t[-1] - seq.t[0]), 1e-9)
    return (np.asarray(t, dtype=np.float64) - seq.t[0]) / span


def _initial_state(c: HoiSequence) -> np.ndarray:
    """Pelvis, hand and foot points and object pose of frame 0 of a canonical sequence."""
    return np.concatenate([c.root_pos[0], c.keypoints[0].ravel(), c.obj_pos[0], c.obj_rot[0]])


def conditioning(seq: HoiSequence, waypoint_u: np.ndarray) -> dict[str, np.ndarray]:
    """What a query conditions on, in ``seq``'s canonical frame (its initial pelvis): the
    initial state (pelvis, hand and foot points, object pose), the object x, y at the
    normalised waypoint times ``waypoint_u``, and the final object position (the target)."""
    c = to_canonical(seq, PlanarFrame.of_root(seq, 0))
    u = normalised(c, c.t)
    wps = np.stack([np.interp(waypoint_u, u, c.obj_pos[:, j]) for j in range(2)], axis=-1)
    return {"initial": _initial_state(c), "waypoints": wps, "target": c.obj_pos[-1]}


def conditioning_distance(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> float:
    """Sum over the three conditions of their RMS difference (metres; 6D rotation units)."""
    return float(sum(np.sqrt(np.mean((a[k] - b[k]) ** 2)) if a[k].size else 0.0 for k in a))


def nearest_index(train: list[HoiSequence], query: dict[str, np.ndarray], waypoint_u: np.ndarray) -> int:
    """Index of the training sequence whose :func:`conditioning` at ``waypoint_u`` is nearest
    to ``query`` (the first of equals)."""
    dist = [conditioning_distance(conditioning(s, waypoint_u), query) for s in train]
    return int(np.argmin(dist))


def point_in_frame(p: np.ndarray, frame: PlanarFrame) -> np.ndarray:
    """A global point (x, y or x, y, z) in ``frame``."""
    p3 = np.zeros(3)
    p3[: len(p)] = p
    return (rot.rot_z(-frame.yaw) @ (p3 - np.array([frame.x, frame.y, 0.0])))[: len(p)]


def query_conditioning(query: HoiQuery) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """A query's waypoint positions as fractions of its key index, and its conditioning in
    the canonical frame of its initial pelvis (the layout of :func:`conditioning`)."""
    frame = PlanarFrame.of_root(query.initial, 0)
    slots = sorted(query.waypoints)
    u = np.asarray(slots, dtype=np.float64) / max(query.n_keys - 1, 1)
    wps = np.array([point_in_frame(np.asarray(query.waypoints[g], dtype=np.float64), frame) for g in slots])
    cond = {
        "initial": _initial_state(to_canonical(query.initial, frame)),
        "waypoints": wps.reshape(-1, 2),
        "target": point_in_frame(np.asarray(query.target, dtype=np.float64), frame),
    }
    return u, cond


def key_clock(keys: HoiSequence) -> HoiSequence:
    """``keys`` with its key index as time: :func:`conditioning` then reads fractions of the
    key index, the progress a query's waypoints are given in."""
    return replace(keys, t=np.arange(len(keys), dtype=np.float64))


def resample_keys(keys: HoiSequence, n: int) -> HoiSequence:
    """``n`` keys at evenly spaced fractional key indices of ``keys`` (the same keys for
    ``n == len(keys)``): each key's time interpolated over the index, the motion at that time."""
    if n == len(keys):
        return keys
    idx = np.linspace(0.0, len(keys) - 1, n)
    return interpolate(keys, np.interp(idx, np.arange(len(keys)), keys.t))


@dataclass
class RetrievedInit:
    """A retrieved motion as the start of sampling: ``keys`` (the query's key count, global),
    and how many keys the training sequence had (equal to the query's: keys map one to one)."""

    keys: HoiSequence
    source_keys: int


def retrieved_keys(
    train_keys: list[HoiSequence], query: HoiQuery, key_count_weight: float = 0.0, align: bool = False
) -> RetrievedInit:
    """The training key sequence nearest to ``query`` by its conditioning (key-index waypoint
    positions) plus ``key_count_weight`` times the relative difference of the key counts,
    with ``query.n_keys`` keys, re-anchored at the query's initial pelvis frame and starting at
    its initial time; its own timing is kept (the query gives none). The key count is the
    query's length (what the nearest-neighbour baseline's duration is to it): a sequence with
    another count is resampled over its key index, so its keys no longer sit at the same
    events of the motion as the query's, and its key times are a poorer guide. ``align``: then
    adapted to the query's object conditions (:func:`pipeline.hoi.alignment.align_to_query`)."""
    u, cond = query_conditioning(query)
    dist = [conditioning_distance(conditioning(key_clock(k), u), cond)
            + key_count_weight * abs(len(k) - query.n_keys) / max(query.n_keys, 1) for k in train_keys]  # fmt: skip
    source = train_keys[int(np.argmin(dist))]
    canon = resample_keys(to_canonical(source, PlanarFrame.of_root(source, 0)), query.n_keys)
    canon = replace(canon, t=canon.t - canon.t[0] + float(query.initial.t[0]))
    keys = to_global(canon, PlanarFrame.of_root(query.initial, 0))
    return RetrievedInit(align_to_query(keys, query) if align else keys, len(source))


def sampling_init(train_keys: list[HoiSequence], query: HoiQuery, sampling: SamplingConfig) -> RetrievedInit | None:
    """What ``sampling`` starts ``query``'s generation from: the retrieved keys
    (``sampling.init: retrieval``, with its key-count weight and alignment), else None."""
    if sampling.init != "retrieval":
        return None
    return retrieved_keys(train_keys, query, sampling.retrieval_key_count_weight, sampling.retrieval_align)
