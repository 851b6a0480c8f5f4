"""Evaluation of generated HOI motion against ground truth (metrics from
:mod:`pipeline.metrics`), and the two baselines of issue 6: nearest-neighbour retrieval by the
conditioning (initial state, waypoints, target) re-anchored at the query's initial pelvis
frame (the retrieval itself in :mod:`pipeline.hoi.retrieval`, shared with the generator's
retrieval-initialised sampling), and the mean time-normalised trajectory in the canonical
frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.episode_io import FEET, HANDS
from pipeline.hoi.geometry import ObjectShape
from pipeline.hoi.interpolation import interpolate
from pipeline.hoi.kinematics import Kinematics
from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global
from pipeline.hoi.retrieval import conditioning, nearest_index, normalised
from pipeline.metrics import conditions, contacts, motion, physical


@dataclass
class EvalSetup:
    kin: Kinematics
    shape: ObjectShape
    hand_contact_m: float
    ankle_height_m: float
    toe_height_m: float
    penetration_m: float


def _hand_sdf(seq: HoiSequence, shape: ObjectShape) -> np.ndarray:
    """[N, 2] signed distance of the palm points to the object."""
    m = rot.sixd_to_matrix(seq.obj_rot)
    out = np.empty((len(seq), len(HANDS)))
    for j, hand in enumerate(HANDS):
        local = np.einsum("nji,nj->ni", m, seq.keypoint(hand) - seq.obj_pos)
        out[:, j] = shape.sdf(local)
    return out


def physical_metrics(seq: HoiSequence, setup: EvalSetup) -> dict[str, float]:
    """Foot sliding, foot height and hand penetration of one motion."""
    feet = {f"{side}_{part}": seq.keypoint(f"{side}_{part}") for side in ("left", "right") for part in ("ankle", "toe")}
    heights = {k: setup.ankle_height_m if "ankle" in k else setup.toe_height_m for k in feet}
    lowest = np.min([seq.keypoint(p)[:, 2] for pts in FEET.values() for p in pts], axis=0)
    pen = physical.penetration(_hand_sdf(seq, setup.shape), setup.penetration_m)
    return {
        "foot_sliding": physical.foot_sliding(feet, heights),
        "foot_height_mm": physical.foot_height(lowest),
        "penetration_mm": pen["mean_depth_mm"],
        "penetration_frames": pen["frames_over"],
    }


def evaluate_motion(
    pred: HoiSequence, gt: HoiSequence, waypoint_t: np.ndarray, waypoint_xy: np.ndarray, setup: EvalSetup
) -> dict[str, float]:
    """Metrics of ``pred`` against the dense ground truth ``gt`` (``pred`` is resampled onto
    ``gt``'s frames after mapping its span onto ``gt``'s: time-aligned)."""
    al = interpolate(pred, motion.time_aligned(pred.t, gt.t))
    idx = np.clip(np.searchsorted(gt.t, waypoint_t - 1e-9), 0, len(gt) - 1)
    prf = contacts.contact_prf(_hand_sdf(al, setup.shape) < setup.hand_contact_m, gt.contacts[:, : len(HANDS)] > 0.5)
    body_pred, body_gt = setup.kin.robot_body_positions(al), setup.kin.robot_body_positions(gt)
    m6 = rot.sixd_to_matrix
    out = {
        "waypoint_xy_error_m": conditions.waypoint_xy_error(al.obj_pos[idx, :2], waypoint_xy),
        "final_target_error_m": conditions.final_target_error(pred.obj_pos[-1], gt.obj_pos[-1]),
        "contact_precision": prf["precision"],
        "contact_recall": prf["recall"],
        "contact_f1": prf["f1"],
        "mpjpe_mm": motion.mpjpe_mm(body_pred, body_gt),
        "root_pos_error_m": motion.position_error(al.root_pos, gt.root_pos),
        "root_rot_error_rad": motion.orientation_error(m6(al.root_rot), m6(gt.root_rot)),
        "obj_pos_error_m": motion.position_error(al.obj_pos, gt.obj_pos),
        "obj_rot_error_rad": motion.orientation_error(m6(al.obj_rot), m6(gt.obj_rot)),
    }
    return {**out, **physical_metrics(al, setup)}


def _retime(seq: HoiSequence, t: np.ndarray) -> HoiSequence:
    """``seq`` stretched onto times ``t`` (same span mapping as :func:`motion.time_aligned`)."""
    out = interpolate(seq, motion.time_aligned(seq.t, t))
    out.t = np.asarray(t, dtype=np.float64)
    return out


def nearest_neighbour(
    train: list[HoiSequence], query: HoiSequence, waypoint_t: np.ndarray | None = None
) -> HoiSequence:
    """The training motion whose conditioning (:func:`~pipeline.hoi.retrieval.conditioning`:
    initial state, object waypoints at ``query``'s waypoint times ``waypoint_t`` taken as
    fractions of the span, final object target; all canonical) is nearest to ``query``'s,
    re-anchored at the query's initial pelvis frame and retimed to its span. Only the
    conditions of ``query`` are used."""
    u = normalised(query, np.zeros(0) if waypoint_t is None else waypoint_t)
    best = train[nearest_index(train, conditioning(query, u), u)]
    canon = to_canonical(best, PlanarFrame.of_root(best, 0))
    return to_global(_retime(canon, query.t), PlanarFrame.of_root(query, 0))


def mean_trajectory(train: list[HoiSequence], query: HoiSequence, samples: int = 100) -> HoiSequence:
    """The mean of the training motions in their canonical frames over normalised time,
    anchored at the query's initial pelvis frame and stretched to its span."""
    u = np.linspace(0.0, 1.0, samples)
    feats = []
    for s in train:
        canon = to_canonical(s, PlanarFrame.of_root(s, 0))
        feats.append(interpolate(canon, s.t[0] + u * (s.t[-1] - s.t[0])).features())
    like = train[0]
    mean = HoiSequence.from_features(u, np.mean(feats, axis=0), like.joint_names, like.keypoint_names)
    return to_global(_retime(mean, query.t), PlanarFrame.of_root(query, 0))
