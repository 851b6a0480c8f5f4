"""Evaluation of generated HOI motion against ground truth (the HOI metrics of
:mod:`pipeline.metrics.hoi`, on ``HoiSequence`` motions through :func:`motion_of`, on MuJoCo
states of a scene through :func:`scene_probe`), and the two baselines of issue 6: nearest-neighbour retrieval by the
conditioning (initial state, waypoints, target) re-anchored at the query's initial pelvis
frame (the retrieval itself in :mod:`pipeline.hoi.retrieval`, shared with the generator's
retrieval-initialised sampling), and the mean time-normalised trajectory in the canonical
frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.hoi import rotation as rot
from pipeline.hoi.episode_io import HANDS, HoiBodies
from pipeline.hoi.geometry import ObjectShape
from pipeline.hoi.interpolation import interpolate
from pipeline.hoi.kinematics import Kinematics
from pipeline.hoi.representation import HoiSequence, PlanarFrame, to_canonical, to_global
from pipeline.hoi.retrieval import conditioning, nearest_index, normalised
from pipeline.metrics import conditions, motion
from pipeline.metrics import hoi as hoi_metrics
from pipeline.skills.timeline import hand_geoms, subtree_geoms
from pipeline.spatial import mj_id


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


def thresholds(setup: EvalSetup) -> hoi_metrics.Thresholds:
    return hoi_metrics.Thresholds(setup.hand_contact_m, setup.ankle_height_m, setup.toe_height_m, setup.penetration_m)


def motion_of(seq: HoiSequence, setup: EvalSetup, bodies: bool = True, labels: bool = False) -> hoi_metrics.Motion:
    """``seq`` as a :class:`pipeline.metrics.hoi.Motion`: its keypoints, the object SDF's palm
    distances, the robot's bodies by forward kinematics (``bodies``) and its own contact
    labels (``labels``: the hand channels of ``seq.contacts`` over 0.5)."""
    return hoi_metrics.Motion(
        t=seq.t,
        keypoints={k: seq.keypoint(k) for k in seq.keypoint_names},
        obj_pos=seq.obj_pos,
        obj_rot=rot.sixd_to_matrix(seq.obj_rot),
        hand_dist=_hand_sdf(seq, setup.shape),
        bodies=setup.kin.robot_body_positions(seq) if bodies else None,
        contacts=seq.contacts[:, : len(HANDS)] > 0.5 if labels else None,
    )


def scene_probe(kin: Kinematics, bodies: HoiBodies, cap: float = 0.3) -> hoi_metrics.MotionProbe:
    """A :class:`pipeline.metrics.hoi.MotionProbe` of ``kin``'s scene (its layout applied):
    the keypoints of ``bodies``, the hands' collision geoms (the palm site's body and its
    parent, as annotation reads them) against the object's (its subtree's)."""
    scene, m = kin.scene, kin.env.model
    palm_sites = scene.robot_cfg.hands.palm_sites
    obj = mj_id(m, "body", bodies.object_body)
    return hoi_metrics.MotionProbe(
        m,
        {k: (mj_id(m, "body", p.body), p.offset) for k, p in bodies.keypoints.items()},
        kin.robot_bodies,
        obj,
        {f"{side}_hand": hand_geoms(m, site) for side, site in palm_sites.items()},
        subtree_geoms(m, obj),
        cap,
    )


def physical_metrics(seq: HoiSequence, setup: EvalSetup) -> dict[str, float]:
    """Foot sliding, foot height and hand penetration of one motion."""
    return hoi_metrics.physical_metrics(motion_of(seq, setup, bodies=False), thresholds(setup))


def evaluate_motion(
    pred: HoiSequence, gt: HoiSequence, waypoint_t: np.ndarray, waypoint_xy: np.ndarray, setup: EvalSetup
) -> dict[str, float]:
    """Metrics of ``pred`` against the dense ground truth ``gt`` (``pred`` is resampled onto
    ``gt``'s frames after mapping its span onto ``gt``'s: time-aligned): the condition errors,
    the root's errors and :func:`pipeline.metrics.hoi.hoi_metrics` against ``gt``'s labels."""
    al = interpolate(pred, motion.time_aligned(pred.t, gt.t))
    idx = np.clip(np.searchsorted(gt.t, waypoint_t - 1e-9), 0, len(gt) - 1)
    th = thresholds(setup)
    p, g = motion_of(al, setup), motion_of(gt, setup, labels=True)
    hoi = hoi_metrics.compare(p, g, th)
    m6 = rot.sixd_to_matrix
    out = {
        "waypoint_xy_error_m": conditions.waypoint_xy_error(al.obj_pos[idx, :2], waypoint_xy),
        "final_target_error_m": conditions.final_target_error(pred.obj_pos[-1], gt.obj_pos[-1]),
        **{k: hoi[k] for k in ("contact_precision", "contact_recall", "contact_f1", "mpjpe_mm")},
        "root_pos_error_m": motion.position_error(al.root_pos, gt.root_pos),
        "root_rot_error_rad": motion.orientation_error(m6(al.root_rot), m6(gt.root_rot)),
        "obj_pos_error_m": hoi["obj_pos_error_m"],
        "obj_rot_error_rad": hoi["obj_rot_error_rad"],
    }
    return {**out, **hoi_metrics.physical_metrics(p, th)}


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
