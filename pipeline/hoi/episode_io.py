"""HOI sequences from project MCAP episodes (qpos stream + recorded body transforms).

Contacts are derived from the recorded poses, not from simulator contact events (which
kinematic or imported episodes lack):

- a **hand** is in contact while its palm point is within ``hand_distance`` (5 cm) of the
  object surface (signed distance from :class:`~pipeline.hoi.geometry.ObjectShape`);
- a **foot** is in contact while its lowest sole point (heel or toe) is below
  ``foot_height`` above the floor (z = 0).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from omegaconf import OmegaConf

from pipeline.artifacts.episode import Episode
from pipeline.artifacts.errors import ArtifactError
from pipeline.hoi import rotation as rot
from pipeline.hoi.geometry import ObjectShape
from pipeline.hoi.representation import HoiSequence
from pipeline.metrics.hoi import FEET, HANDS  # the keypoint names the metrics read
from pipeline.spatial import mj_id
from pipeline.task.schema import TaskConfig

QPOS = "/state/qpos"


@dataclass(frozen=True)
class Keypoint:
    body: str
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)  # in the body frame, m


@dataclass
class HoiBodies:
    """Which recorded bodies make up the representation.

    Attributes:
        joint_names: the robot hinges, in representation order (qpos column names).
        root_body: the floating base body.
        object_body: the interaction object's body.
        keypoints: named points on bodies; must include ``left_hand``, ``right_hand`` and the
            heel/toe points of :data:`FEET` (ankles are extra, for foot sliding).
    """

    joint_names: list[str]
    root_body: str
    object_body: str
    keypoints: dict[str, Keypoint] = field(default_factory=dict)

    @classmethod
    def from_scene(cls, scene, object_body: str) -> HoiBodies:
        """Palms from the robot's palm sites; ankle, heel and toe points from the box soles."""
        m, robot = scene.model, scene.robot_cfg
        kps: dict[str, Keypoint] = {}
        for side, site in robot.hands.palm_sites.items():
            sid = mj_id(m, "site", site, where="conf/robot: hands.palm_sites")
            kps[f"{side}_hand"] = Keypoint(m.body(m.site_bodyid[sid]).name, tuple(m.site_pos[sid]))
        sx, _, sz = (np.asarray(robot.feet.sole_size) / 2.0).tolist()
        ox, oy, oz = robot.feet.sole_offset
        for side in ("left", "right"):
            body = f"{side}_ankle_roll_link"
            kps[f"{side}_ankle"] = Keypoint(body)
            kps[f"{side}_heel"] = Keypoint(body, (ox - sx, oy, oz - sz))
            kps[f"{side}_toe"] = Keypoint(body, (ox + sx, oy, oz - sz))
        return cls(list(scene.robot.joint_names), "pelvis", object_body, kps)


@dataclass(frozen=True)
class ContactThresholds:
    hand_distance: float  # m, palm to object surface
    foot_height: float  # m, lowest sole point above the floor


def task_of_episode(episode: Episode) -> TaskConfig:
    """The task definition an episode was recorded with (from its stored config)."""
    raw = episode.meta.config.get("task")
    if raw is None:
        raise ValueError(f"episode of task '{episode.meta.task}' stores no task config")
    return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(TaskConfig), raw))


def hoi_sequence_from_episode(
    episode: Episode, bodies: HoiBodies, shape: ObjectShape, thresholds: ContactThresholds, source: str = ""
) -> HoiSequence:
    """The global-frame HOI sequence of an episode, at the times of its ``/tf`` samples."""
    tf = episode.transforms
    if tf is None or QPOS not in episode.streams:
        raise ArtifactError(source or episode.meta.task, "episode needs /tf transforms and /state/qpos")
    index = {n: i for i, n in enumerate(tf.names)}
    for name in [bodies.root_body, bodies.object_body, *(k.body for k in bodies.keypoints.values())]:
        if name not in index:
            raise ArtifactError(source or episode.meta.task, f"body '{name}' not in the episode's /tf")
    qpos = episode.streams[QPOS]
    rows = np.clip(np.searchsorted(qpos.t, tf.t - 1e-9), 0, len(qpos) - 1)
    joints = np.stack([qpos.column(n)[rows] for n in bodies.joint_names], axis=1)
    mats = rot.quat_to_matrix(tf.quat_wxyz)  # [N, B, 3, 3]
    kp_names = list(bodies.keypoints)
    kps = np.stack(
        [tf.pos[:, index[k.body]] + mats[:, index[k.body]] @ np.asarray(k.offset) for k in bodies.keypoints.values()],
        axis=1,
    )
    ro, ob = index[bodies.root_body], index[bodies.object_body]
    obj_pos, obj_rot = tf.pos[:, ob], mats[:, ob]
    contacts = np.zeros((len(tf), 4))
    for i, hand in enumerate(HANDS):
        p_local = np.einsum("nji,nj->ni", obj_rot, kps[:, kp_names.index(hand)] - obj_pos)
        contacts[:, i] = shape.sdf(p_local) < thresholds.hand_distance
    for i, points in enumerate(FEET.values()):
        lowest = np.min([kps[:, kp_names.index(p), 2] for p in points], axis=0)
        contacts[:, 2 + i] = lowest < thresholds.foot_height
    return HoiSequence(
        t=tf.t - tf.t[0],
        root_pos=tf.pos[:, ro].copy(),
        root_rot=rot.matrix_to_6d(mats[:, ro]),
        joints=joints,
        keypoints=kps,
        obj_pos=obj_pos.copy(),
        obj_rot=rot.matrix_to_6d(obj_rot),
        contacts=contacts,
        joint_names=list(bodies.joint_names),
        keypoint_names=kp_names,
    )
