"""Retargeted whole-body motions in mjlab's motion-tracking npz layout, as kinematic episodes.

Layout (T frames, B bodies): ``fps`` (scalar), ``joint_pos`` [T, 7+29] (free joint: position,
quaternion wxyz; then the hinges in ``joint_names`` order), ``joint_vel`` [T, 6+29] (free
joint: linear velocity in the world, angular velocity in the base frame, as MuJoCo's qvel;
then the hinges), ``body_pos_w`` [T, B, 3], ``body_quat_w`` [T, B, 4] (wxyz),
``body_lin_vel_w`` / ``body_ang_vel_w`` [T, B, 3], ``joint_names`` [29], ``body_names`` [B],
optionally ``object_pos_w`` [T, 3] and ``object_quat_w`` [T, 4].

Imports are flagged ``kinematic`` (nothing was simulated); replaying one in physics is a
separate step. ``episode_to_motion`` inverts ``motion_to_episode`` exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.episode import Episode, EpisodeMeta, Stream, TransformStream
from pipeline.artifacts.errors import ArtifactError
from pipeline.robot.action import ACTION_NAMES, UPPER_BODY_JOINTS
from pipeline.sim.recorder import ACTION, CTRL, QPOS, QVEL, qpos_names, qvel_names
from pipeline.spatial import quat_yaw, rotate_z

REQUIRED = ("fps", "joint_pos", "joint_vel", "body_pos_w", "body_quat_w", "body_lin_vel_w",
            "body_ang_vel_w", "joint_names", "body_names")  # fmt: skip
BODY_VEL = "/motion/body_vel_w"  # body linear + angular world velocities, kept for exactness


@dataclass
class Motion:
    fps: float
    joint_pos: np.ndarray
    joint_vel: np.ndarray
    body_pos_w: np.ndarray
    body_quat_w: np.ndarray
    body_lin_vel_w: np.ndarray
    body_ang_vel_w: np.ndarray
    joint_names: list[str]
    body_names: list[str]
    object_pos_w: np.ndarray | None = None
    object_quat_w: np.ndarray | None = None


def load_motion(path: str | Path) -> Motion:
    """Read and check an npz motion; errors name the file and the key."""
    path = Path(path)
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise ArtifactError(path, f"not a readable npz ({exc})") from None
    missing = [k for k in REQUIRED if k not in npz.files]
    if missing:
        raise ArtifactError(path, f"npz motion lacks key(s) {', '.join(missing)}")
    m = Motion(
        fps=float(npz["fps"]),
        **{k: np.asarray(npz[k], dtype=np.float64) for k in REQUIRED[1:7]},
        joint_names=[str(n) for n in npz["joint_names"]],
        body_names=[str(n) for n in npz["body_names"]],
        object_pos_w=np.asarray(npz["object_pos_w"], np.float64) if "object_pos_w" in npz.files else None,
        object_quat_w=np.asarray(npz["object_quat_w"], np.float64) if "object_quat_w" in npz.files else None,
    )
    t, nj, nb = len(m.joint_pos), len(m.joint_names), len(m.body_names)
    shapes = {"joint_pos": (t, 7 + nj), "joint_vel": (t, 6 + nj), "body_pos_w": (t, nb, 3),
              "body_quat_w": (t, nb, 4), "body_lin_vel_w": (t, nb, 3), "body_ang_vel_w": (t, nb, 3),
              "object_pos_w": (t, 3), "object_quat_w": (t, 4)}  # fmt: skip
    for key, shape in shapes.items():
        value = getattr(m, key)
        if value is not None and value.shape != shape:
            raise ArtifactError(path, f"npz key '{key}' has shape {value.shape}, expected {shape}")
    if m.fps <= 0 or t < 2:
        raise ArtifactError(path, "npz motion needs fps > 0 and at least 2 frames")
    return m


def save_motion(path: str | Path, m: Motion) -> Path:
    arrays = {k: getattr(m, k) for k in REQUIRED[1:7]}
    arrays |= {"fps": np.asarray(m.fps), "joint_names": np.asarray(m.joint_names),
               "body_names": np.asarray(m.body_names)}  # fmt: skip
    if m.object_pos_w is not None:
        arrays |= {"object_pos_w": m.object_pos_w, "object_quat_w": m.object_quat_w}
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(f, **arrays)
    return Path(path)


def motion_to_episode(m: Motion, scene, meta: EpisodeMeta, object_name: str | None = None) -> Episode:
    """A kinematic episode on ``scene``'s model (qpos/qvel streams, transforms, actions)."""
    r = scene.robot
    index = {n: i for i, n in enumerate(m.joint_names)}
    unknown = set(r.joint_names) - set(index)
    if unknown:
        raise ArtifactError(meta.extra.get("file", "motion"), f"motion lacks joints {sorted(unknown)}")
    t = np.arange(len(m.joint_pos)) / m.fps
    order = [index[n] for n in r.joint_names]
    qpos = np.tile(scene.home_qpos, (len(t), 1))
    qvel = np.zeros((len(t), scene.model.nv))
    a, v = r.base_qpos_adr, r.base_dof_adr
    qpos[:, a : a + 7] = m.joint_pos[:, :7]
    qpos[:, r.qpos_adr] = m.joint_pos[:, 7:][:, order]
    qvel[:, v : v + 6] = m.joint_vel[:, :6]
    qvel[:, r.dof_adr] = m.joint_vel[:, 6:][:, order]
    names = list(m.body_names)
    pos, quat = m.body_pos_w, m.body_quat_w
    if m.object_pos_w is not None:
        if object_name is None or object_name not in scene.entities:
            raise ArtifactError(
                meta.extra.get("file", "motion"),
                f"motion has an object track; name a task object (got {object_name!r})",
            )
        ent = scene.entities[object_name]
        if ent.free_qpos_adr is not None:
            qpos[:, ent.free_qpos_adr : ent.free_qpos_adr + 3] = m.object_pos_w
            qpos[:, ent.free_qpos_adr + 3 : ent.free_qpos_adr + 7] = m.object_quat_w
        names = [*names, object_name]
        pos = np.concatenate([pos, m.object_pos_w[:, None]], axis=1)
        quat = np.concatenate([quat, m.object_quat_w[:, None]], axis=1)
    meta.kinematic = True
    meta.extra |= {
        "source": "npz_motion",
        "object": object_name,
        "motion_joint_names": m.joint_names,
        "motion_body_names": m.body_names,
        "fps": m.fps,
        "columns": {
            "base_qpos": a,
            "base_dof": v,
            "qpos": dict(zip(r.joint_names, map(int, r.qpos_adr), strict=True)),
            "dof": dict(zip(r.joint_names, map(int, r.dof_adr), strict=True)),
        },
    }
    body_vel = np.concatenate([m.body_lin_vel_w, m.body_ang_vel_w], axis=2).reshape(len(t), -1)
    vel_names = [f"{b}:{k}" for b in m.body_names for k in ("vx", "vy", "vz", "wx", "wy", "wz")]
    streams = {
        QPOS: Stream(t, qpos, qpos_names(scene.model)),
        QVEL: Stream(t, qvel, qvel_names(scene.model)),
        CTRL: Stream(t, np.zeros((len(t), scene.model.nu)), [f"act{i}" for i in range(scene.model.nu)]),
        ACTION: Stream(t, _actions(m, r, order), ACTION_NAMES),
        BODY_VEL: Stream(t, body_vel, vel_names),
    }
    return Episode(meta=meta, mjcf=scene.xml, streams=streams, transforms=TransformStream(t, names, pos, quat))


def episode_to_motion(ep: Episode) -> Motion:
    """Invert ``motion_to_episode`` (exact for every array the npz held)."""
    extra = ep.meta.extra
    if extra.get("source") != "npz_motion":
        raise ValueError("episode was not imported from an npz motion")
    joints, bodies, cols = extra["motion_joint_names"], extra["motion_body_names"], extra["columns"]
    qpos, qvel = ep.streams[QPOS].data, ep.streams[QVEL].data
    a, v = cols["base_qpos"], cols["base_dof"]
    joint_pos = np.concatenate([qpos[:, a : a + 7], qpos[:, [cols["qpos"][n] for n in joints]]], axis=1)
    joint_vel = np.concatenate([qvel[:, v : v + 6], qvel[:, [cols["dof"][n] for n in joints]]], axis=1)
    nb = len(bodies)
    body_vel = ep.streams[BODY_VEL].data.reshape(len(qpos), nb, 6)
    tf, obj = ep.transforms, extra.get("object")
    return Motion(
        fps=float(extra["fps"]), joint_pos=joint_pos, joint_vel=joint_vel,
        body_pos_w=tf.pos[:, :nb], body_quat_w=tf.quat_wxyz[:, :nb],
        body_lin_vel_w=body_vel[..., :3], body_ang_vel_w=body_vel[..., 3:],
        joint_names=list(joints), body_names=list(bodies),
        object_pos_w=tf.pos[:, nb] if obj else None, object_quat_w=tf.quat_wxyz[:, nb] if obj else None,
    )  # fmt: skip


def _actions(m: Motion, r, order: list[int]) -> np.ndarray:
    """Hybrid actions read off the motion: upper-body joint angles, base velocity in the
    heading frame, yaw rate, pelvis height; grasp signals are unknown (0)."""
    hinge = m.joint_pos[:, 7:][:, order]
    upper = hinge[:, [r.joint_names.index(j) for j in UPPER_BODY_JOINTS]]
    out = np.zeros((len(hinge), len(ACTION_NAMES)))
    out[:, :17] = upper
    for k in range(len(hinge)):
        yaw = quat_yaw(m.joint_pos[k, 3:7])
        out[k, 17:19] = rotate_z(m.joint_vel[k, :3], -yaw)[:2]
    out[:, 19] = m.body_ang_vel_w[:, 0, 2]
    out[:, 20] = m.joint_pos[:, 2]
    return out
