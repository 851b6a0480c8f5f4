"""From HOI sequences to MuJoCo states: forward kinematics (body positions for MPJPE) and
kinematic MCAP episodes (``meta.kinematic = True``) that Foxglove shows and a tracker reads.

Generated episodes hold ``/state/qpos`` (the robot, the object's free joint when it has one),
``/hoi/object`` (object position + wxyz quaternion, also for fixture-mounted objects such as a
button), ``/hoi/contacts`` (the four contact probabilities) and ``/tf`` from forward kinematics.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from pipeline.artifacts.episode import Episode, EpisodeMeta, Stream, TransformStream
from pipeline.artifacts.mcap_episode import write_episode
from pipeline.hoi import rotation as rot
from pipeline.hoi.representation import CONTACT_NAMES, HoiSequence
from pipeline.sim.env import SimEnv
from pipeline.sim.layout import PlanarPose
from pipeline.sim.recorder import QPOS, qpos_names

OBJECT_TOPIC, CONTACTS_TOPIC = "/hoi/object", "/hoi/contacts"


class Kinematics:
    """Forward kinematics of one scene with a recorded layout (fixture poses) applied."""

    def __init__(self, scene, layout: dict | None, object_body: str):
        self.scene, self.env = scene, SimEnv(scene)
        self.env.reset(None)
        base = self.env.data.qpos.copy()
        for name, pose in (layout or {}).items():
            self.env.set_entity_pose(base, name, PlanarPose(np.asarray(pose["pos"]), float(pose["yaw"])))
        self.base_qpos = base
        ent = scene.entities.get(object_body)
        self.object_adr = ent.free_qpos_adr if ent is not None else None
        self.robot_bodies = [int(b) for b in scene.robot.body_ids]

    def qpos(self, seq: HoiSequence) -> np.ndarray:
        """[N, nq] states (joint order of ``seq.joint_names`` mapped onto the model)."""
        r = self.scene.robot
        q = np.tile(self.base_qpos, (len(seq), 1))
        a = r.base_qpos_adr
        q[:, a : a + 3] = seq.root_pos
        q[:, a + 3 : a + 7] = rot.sixd_to_quat(seq.root_rot)
        adr = {n: r.qpos_adr[i] for i, n in enumerate(r.joint_names)}
        for j, name in enumerate(seq.joint_names):
            q[:, adr[name]] = seq.joints[:, j]
        if self.object_adr is not None:
            q[:, self.object_adr : self.object_adr + 3] = seq.obj_pos
            q[:, self.object_adr + 3 : self.object_adr + 7] = rot.sixd_to_quat(seq.obj_rot)
        return q

    def body_poses(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World positions [N, nbody-1, 3] and wxyz quaternions of bodies 1.. for each state."""
        m, d = self.env.model, self.env.data
        pos, quat = np.empty((len(qpos), m.nbody - 1, 3)), np.empty((len(qpos), m.nbody - 1, 4))
        for i, q in enumerate(qpos):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            pos[i], quat[i] = d.xpos[1:], d.xquat[1:]
        return pos, quat

    def robot_body_positions(self, seq: HoiSequence) -> np.ndarray:
        """[N, B, 3] world positions of every robot body (for MPJPE)."""
        pos, _ = self.body_poses(self.qpos(seq))
        return pos[:, [b - 1 for b in self.robot_bodies]]


def kinematic_episode(kin: Kinematics, seq: HoiSequence, meta: EpisodeMeta) -> Episode:
    """An episode replaying ``seq`` kinematically (``meta.kinematic`` is forced to True)."""
    m = kin.env.model
    qpos = kin.qpos(seq)
    pos, quat = kin.body_poses(qpos)
    obj = np.concatenate([seq.obj_pos, rot.sixd_to_quat(seq.obj_rot)], axis=1)
    meta.kinematic = True
    streams = {
        QPOS: Stream(seq.t, qpos, qpos_names(m)),
        OBJECT_TOPIC: Stream(seq.t, obj, ["x", "y", "z", "qw", "qx", "qy", "qz"]),
        CONTACTS_TOPIC: Stream(seq.t, seq.contacts, list(CONTACT_NAMES)),
    }
    names = [m.body(i).name for i in range(1, m.nbody)]
    return Episode(meta, kin.scene.xml, streams, TransformStream(seq.t, names, pos, quat))


def write_kinematic_episode(path: Path, kin: Kinematics, seq: HoiSequence, meta: EpisodeMeta) -> Path:
    write_episode(path, kinematic_episode(kin, seq, meta))
    return path
