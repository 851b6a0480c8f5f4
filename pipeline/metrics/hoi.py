"""HOI metrics of a motion, one module for every kind: DiT samples, tracked motions, generated
demos. Definitions in ``docs/hoi.md`` (Metrics).

A motion is a :class:`Motion`: arrays on one clock in the world frame (metres, rotation
matrices). Two ways to get one:

- from kinematics you already have (the DiT's ``HoiSequence``: :func:`pipeline.hoi.evaluate.motion_of`
  fills it with the object SDF's palm distances), or
- from MuJoCo states on the task scene (tracked rollouts, generated demos, any ``/state/qpos``):
  :class:`MotionProbe` runs forward kinematics per state and measures each hand's signed
  distance to the object with MuJoCo's distance queries (``mj_geomDistance`` between the hand's
  and the object's collision geoms; negative: penetration). ``pipeline.hoi.evaluate.scene_probe``
  builds one for a scene with a recorded layout.

A recorded episode (a tracked rollout, a generated demo) on its scene::

    kin = Kinematics(scene, episode.meta.extra.get("layout"), object_body)  # pipeline.hoi.kinematics
    probe = scene_probe(kin, HoiBodies.from_scene(scene, object_body))     # pipeline.hoi.evaluate
    q = episode.streams["/state/qpos"]
    motion = probe.motion(q.t, q.data)

Then::

    th = Thresholds(hand_contact_m=0.03, ankle_height_m=0.08, toe_height_m=0.04, penetration_m=0.005)
    physical_metrics(motion, th)    # foot_sliding, foot_height_mm, penetration_mm, penetration_frames
    compare(pred, ref, th)          # contact_precision/recall/f1, mpjpe_mm, mpkpe_mm,
                                    # obj_pos_error_m, obj_rot_error_rad
    hoi_metrics(pred, th, ref)      # both (ref None: physical only)

``compare`` expects both motions on the same frames (resample first: a tracked rollout on the
reference's clock, a generated motion through :func:`pipeline.metrics.motion.time_aligned`).
The reference's contact labels are ``ref.contacts`` when given (the DiT's labels, a recorded
contact channel), else its hand distances under ``hand_contact_m``; the prediction's are
always its hand distances under ``hand_contact_m``. Keypoints are the HOI keypoints
(``left_hand``, ``right_hand``, ``{side}_ankle``, ``{side}_heel``, ``{side}_toe``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.metrics import contacts, motion, physical

HANDS = ("left_hand", "right_hand")
FEET = {"left_foot": ("left_heel", "left_toe"), "right_foot": ("right_heel", "right_toe")}
# CHOIS foot sliding reads the ankle and the toe of each foot.
SLIDING_POINTS = tuple(f"{side}_{part}" for side in ("left", "right") for part in ("ankle", "toe"))


@dataclass(frozen=True)
class Thresholds:
    hand_contact_m: float  # a hand closer to the object than this is in contact
    ankle_height_m: float  # CHOIS foot-sliding contact height H of the ankle points
    toe_height_m: float  # ... and of the toe points
    penetration_m: float  # penetration_frames counts frames deeper than this


@dataclass
class Motion:
    """One motion as the metrics read it (N frames).

    Attributes:
        t: [N] times, s.
        keypoints: name -> [N, 3] world positions (at least :data:`HANDS`, the points of
            :data:`FEET` and :data:`SLIDING_POINTS` for the physical metrics).
        obj_pos: [N, 3] the object's position.
        obj_rot: [N, 3, 3] its orientation.
        hand_dist: [N, len(HANDS)] signed distance of each hand to the object (m, negative:
            inside).
        bodies: [N, B, 3] robot body positions (MPJPE); None: not computed (physical metrics
            only).
        contacts: [N, len(HANDS)] bool contact labels; None: ``hand_dist < hand_contact_m``.
    """

    t: np.ndarray
    keypoints: dict[str, np.ndarray]
    obj_pos: np.ndarray
    obj_rot: np.ndarray
    hand_dist: np.ndarray
    bodies: np.ndarray | None = None
    contacts: np.ndarray | None = None

    def contact_labels(self, th: Thresholds) -> np.ndarray:
        return self.contacts if self.contacts is not None else self.hand_dist < th.hand_contact_m


def physical_metrics(m: Motion, th: Thresholds) -> dict[str, float]:
    """Physical plausibility of one motion.

    Returns:
        ``foot_sliding`` (CHOIS, mm per frame), ``foot_height_mm`` (mean height of the lowest
        sole point), ``penetration_mm`` (mean over frames of the deepest hand penetration) and
        ``penetration_frames`` (share of frames deeper than ``th.penetration_m``).
    """
    heights = {k: th.ankle_height_m if "ankle" in k else th.toe_height_m for k in SLIDING_POINTS}
    lowest = np.min([m.keypoints[p][:, 2] for pts in FEET.values() for p in pts], axis=0)
    pen = physical.penetration(m.hand_dist, th.penetration_m)
    return {
        "foot_sliding": physical.foot_sliding({k: m.keypoints[k] for k in SLIDING_POINTS}, heights),
        "foot_height_mm": physical.foot_height(lowest),
        "penetration_mm": pen["mean_depth_mm"],
        "penetration_frames": pen["frames_over"],
    }


def compare(pred: Motion, ref: Motion, th: Thresholds) -> dict[str, float]:
    """``pred`` against the reference ``ref`` on the same frames.

    Returns:
        ``contact_precision`` / ``contact_recall`` / ``contact_f1`` (over frames and hands),
        ``mpjpe_mm`` (robot bodies; NaN when either has no ``bodies``), ``mpkpe_mm`` (the
        keypoints both have), ``obj_pos_error_m`` and ``obj_rot_error_rad`` (mean geodesic
        angle).
    """
    if len(pred.t) != len(ref.t):
        raise ValueError(f"compare: {len(pred.t)} frames against {len(ref.t)}: resample onto the reference first")
    prf = contacts.contact_prf(pred.hand_dist < th.hand_contact_m, ref.contact_labels(th))
    names = [k for k in ref.keypoints if k in pred.keypoints]
    kp = [np.stack([m.keypoints[k] for k in names], axis=1) for m in (pred, ref)]
    have_bodies = pred.bodies is not None and ref.bodies is not None
    return {
        "contact_precision": prf["precision"],
        "contact_recall": prf["recall"],
        "contact_f1": prf["f1"],
        "mpjpe_mm": motion.mpjpe_mm(pred.bodies, ref.bodies) if have_bodies else float("nan"),
        "mpkpe_mm": motion.mpjpe_mm(*kp) if names else float("nan"),
        "obj_pos_error_m": motion.position_error(pred.obj_pos, ref.obj_pos),
        "obj_rot_error_rad": motion.orientation_error(pred.obj_rot, ref.obj_rot),
    }


def hoi_metrics(pred: Motion, th: Thresholds, ref: Motion | None = None) -> dict[str, float]:
    """:func:`compare` against ``ref`` (when given) and :func:`physical_metrics` of ``pred``."""
    return {**(compare(pred, ref, th) if ref is not None else {}), **physical_metrics(pred, th)}


class MotionProbe:
    """:class:`Motion` from MuJoCo states of one scene (apply a recorded layout to the model
    before: fixtures are placed in the model, not in ``qpos``).

    Args:
        model: the scene's model.
        keypoints: name -> (body id, offset in the body frame, m).
        robot_bodies: the robot's body ids (MPJPE).
        object_body: the object's body id.
        hand_geoms: hand name (:data:`HANDS`) -> its collision geoms.
        object_geoms: the object's collision geoms.
        cap: distances beyond this (m) are reported as ``cap`` (MuJoCo's ``distmax``).
    """

    def __init__(
        self,
        model,
        keypoints: dict[str, tuple[int, Sequence[float]]],
        robot_bodies: Sequence[int],
        object_body: int,
        hand_geoms: dict[str, Sequence[int]],
        object_geoms: Sequence[int],
        cap: float = 0.3,
    ):
        missing = [h for h in HANDS if not hand_geoms.get(h)]
        if missing or not object_geoms:
            raise ValueError(f"motion probe: no collision geoms for {missing or 'the object'}")
        self.model, self.cap = model, cap
        self.keypoints = {k: (int(b), np.asarray(off, dtype=float)) for k, (b, off) in keypoints.items()}
        self.robot_bodies = np.asarray(robot_bodies, dtype=int)
        self.object_body = int(object_body)
        self.pairs = [[(int(a), int(b)) for a in hand_geoms[h] for b in object_geoms] for h in HANDS]
        self.data = mujoco.MjData(model)

    def motion(self, t: np.ndarray, qpos: np.ndarray, contacts: np.ndarray | None = None) -> Motion:
        """The motion of states ``qpos`` [N, nq] at times ``t`` [N] (``contacts``: its
        [N, len(HANDS)] labels, if it has its own)."""
        m, d = self.model, self.data
        qpos = np.asarray(qpos, dtype=float)
        if qpos.ndim != 2 or qpos.shape[1] != m.nq or len(qpos) != len(t):
            raise ValueError(f"motion probe: qpos of shape {qpos.shape} for {len(t)} times and nq={m.nq}")
        n = len(qpos)
        kps = {k: np.empty((n, 3)) for k in self.keypoints}
        bodies, obj_pos, obj_rot = np.empty((n, len(self.robot_bodies), 3)), np.empty((n, 3)), np.empty((n, 3, 3))
        hand_dist = np.empty((n, len(HANDS)))
        for i, q in enumerate(qpos):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            for k, (b, off) in self.keypoints.items():
                kps[k][i] = d.xpos[b] + d.xmat[b].reshape(3, 3) @ off
            bodies[i] = d.xpos[self.robot_bodies]
            obj_pos[i], obj_rot[i] = d.xpos[self.object_body], d.xmat[self.object_body].reshape(3, 3)
            for j, pairs in enumerate(self.pairs):
                hand_dist[i, j] = min(mujoco.mj_geomDistance(m, d, a, b, self.cap, None) for a, b in pairs)
        return Motion(np.asarray(t, dtype=float), kps, obj_pos, obj_rot, hand_dist, bodies, contacts)
