"""The tracker's clip library: reference HOI motions read from MCAP episodes (generated demos,
DiT samples, imported motions), resampled to the policy rate.

A clip needs only ``/state/qpos`` with the scene's columns (robot base, the 29 hinges, the
object's free joint). Everything else is derived here with the tracker's own forward
kinematics, so kinematic episodes (DiT samples, imports) and simulated ones (generated demos)
give the same quantities:

- tracked body poses and the palm / sole points;
- contact labels, as ``pipeline.hoi.episode_io`` defines them: a hand while its palm is within
  ``hand_contact_m`` of the object surface, a foot while its lowest sole point is below
  ``foot_contact_m``;
- velocities: the recorded ``/state/qvel`` when present, else finite differences.

Episodes recorded through the whole-body controller also carry ``/state/ctrl``: its torques
are the distillation labels (``distill.py``) and its palm signals the grasp commands; for
other clips the grasp follows the hand contact labels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.mcap_episode import read_streams
from pipeline.hoi.geometry import ObjectShape
from pipeline.sim.recorder import qpos_names
from pipeline.sim.scene import Scene
from pipeline.tracker.config import ReferenceConfig

QPOS, QVEL, CTRL = "/state/qpos", "/state/qvel", "/state/ctrl"
CONTACTS = ("left_hand", "right_hand", "left_foot", "right_foot")


@dataclass
class Clip:
    """One reference motion at the policy rate (``T`` frames, ``dt`` apart).

    Attributes:
        name: the episode file it came from (errors and outputs name it).
        qpos: [T, nq] scene qpos (robot and object).
        qvel: [T, nv].
        body_pos, body_quat: [T, B, 3] / [T, B, 4] world poses of the tracked bodies (wxyz).
        points: [T, 4, 3] palm points and lowest sole points (left/right hand, left/right foot).
        obj_pos, obj_quat: [T, 3] / [T, 4] the object's world pose.
        contacts: [T, 4] float {0, 1} labels in :data:`CONTACTS` order.
        grasp: [T, 2] palm adhesion commands (left, right) in [0, 1].
        torque: [T, 29] the recording controller's hinge torques, or None (kinematic clips).
        layout: fixture poses ``{name: (pos [3], yaw)}`` the clip was recorded with.
    """

    name: str
    dt: float
    qpos: np.ndarray
    qvel: np.ndarray
    body_pos: np.ndarray
    body_quat: np.ndarray
    points: np.ndarray
    obj_pos: np.ndarray
    obj_quat: np.ndarray
    contacts: np.ndarray
    grasp: np.ndarray
    torque: np.ndarray | None
    layout: dict[str, tuple[np.ndarray, float]]

    def __len__(self) -> int:
        return int(self.qpos.shape[0])

    @property
    def duration_s(self) -> float:
        return (len(self) - 1) * self.dt


class ReferenceKinematics:
    """Forward kinematics of the scene for reference frames (one private MjData)."""

    def __init__(self, scene: Scene, cfg: ReferenceConfig, shape: ObjectShape, object_body: str):
        m = scene.model
        self.scene, self.cfg, self.shape = scene, cfg, shape
        self.data = mujoco.MjData(m)
        self.qpos_names = qpos_names(m)
        self.body_ids = np.array([_body(m, b) for b in cfg.tracked_bodies])
        self.anchor = list(cfg.tracked_bodies).index(cfg.anchor_body) if cfg.anchor_body in cfg.tracked_bodies else -1
        if self.anchor < 0:
            raise ValueError(f"train_tracker.references.anchor_body: '{cfg.anchor_body}' is not a tracked body")
        self.object_id = _body(m, object_body)
        obj = scene.entities[object_body]
        if obj.free_qpos_adr is None:
            raise ValueError(f"train_tracker: the object '{object_body}' has no free joint")
        self.obj_qpos = obj.free_qpos_adr
        robot = scene.robot_cfg
        self.palm_sites = [scene.robot.palm_site_ids[s] for s in ("left", "right")]
        sx, _, sz = (np.asarray(robot.feet.sole_size) / 2.0).tolist()
        ox, oy, oz = robot.feet.sole_offset
        self.sole_bodies = [_body(m, f"{s}_ankle_roll_link") for s in ("left", "right")]
        self.sole_points = np.array([[ox - sx, oy, oz - sz], [ox + sx, oy, oz - sz]])

    def points(self, d) -> np.ndarray:
        """[4, 3]: the palm points, then each foot's lowest sole point (heel or toe)."""
        out = np.empty((4, 3))
        out[0], out[1] = d.site_xpos[self.palm_sites[0]], d.site_xpos[self.palm_sites[1]]
        for i, b in enumerate(self.sole_bodies):
            p = d.xpos[b] + self.sole_points @ d.xmat[b].reshape(3, 3).T
            out[2 + i] = p[np.argmin(p[:, 2])]
        return out

    def contacts(self, points: np.ndarray, obj_pos: np.ndarray, obj_quat: np.ndarray) -> np.ndarray:
        """[4] contact labels of one state (the reference's and the tracked motion's alike)."""
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, obj_quat)
        hands = self.shape.sdf_world(points[:2], obj_pos, rot.reshape(3, 3)) < self.cfg.hand_contact_m
        feet = points[2:, 2] < self.cfg.foot_contact_m
        return np.concatenate([hands, feet]).astype(np.float64)


def load_clip(path: Path, kin: ReferenceKinematics, dt: float, min_frames: int, need_contacts: bool) -> Clip:
    """The clip of one episode file, resampled to ``dt``.

    Raises:
        ArtifactError: one line naming the file: no qpos, another robot's joints, no object
            pose (when the config needs contacts or object tracking), NaN, or a clip shorter
            than the observation horizon.
    """
    meta, streams = read_streams(path, [QPOS, QVEL, CTRL])
    if QPOS not in streams:
        raise ArtifactError(path, f"reference has no {QPOS} stream")
    qs = streams[QPOS]
    names = kin.qpos_names
    robot_cols = [n for n in names[: kin.obj_qpos] if not n.startswith("qpos")]
    missing_robot = [n for n in robot_cols if n not in qs.names]
    if missing_robot:
        raise ArtifactError(path, f"reference is for another robot model: joints {missing_robot[:3]} missing "
                                  f"({len(missing_robot)} of {len(robot_cols)})")  # fmt: skip
    obj_cols = names[kin.obj_qpos : kin.obj_qpos + 7]
    if any(n not in qs.names for n in obj_cols):
        if need_contacts:
            raise ArtifactError(path, f"reference has no object pose ({obj_cols[0]} ...): contacts and object "
                                      "tracking need it")  # fmt: skip
        raise ArtifactError(path, f"reference has no object pose ({obj_cols[0]} ...)")
    cols = [qs.names.index(n) if n in qs.names else -1 for n in names]
    if not np.all(np.isfinite(qs.data)):
        row = int(np.argmax(~np.all(np.isfinite(qs.data), axis=1)))
        raise ArtifactError(path, f"reference has NaN or infinity in {QPOS} (sample {row}, t={qs.t[row]:.3f} s)")
    t = qs.t - qs.t[0]
    grid = np.arange(0.0, t[-1] + 1e-9, dt)
    if len(grid) < min_frames:
        raise ArtifactError(path, f"reference is {len(grid)} frames at {1 / dt:g} Hz, shorter than the observation "
                                  f"horizon of {min_frames} frames")  # fmt: skip
    m = kin.scene.model
    raw = np.tile(m.qpos0, (len(t), 1))
    for j, c in enumerate(cols):
        if c >= 0:
            raw[:, j] = qs.data[:, c]
    qpos = _resample_qpos(m, t, raw, grid)
    torque = grasp = None
    qvel = None
    if QVEL in streams and streams[QVEL].data.shape[1] == m.nv:
        v = streams[QVEL]
        qvel = _interp(v.t - qs.t[0], v.data, grid)
    if qvel is None:
        qvel = _finite_velocities(m, qpos, dt)
    if CTRL in streams:
        c = streams[CTRL]
        idx = [c.names.index(n) if n in c.names else -1 for n in kin.scene.robot.joint_names]
        if min(idx) >= 0:
            ct = c.t - qs.t[0]
            # torques are piecewise constant: the sample in force at each grid time
            rows = np.clip(np.searchsorted(ct, grid + 1e-9) - 1, 0, len(ct) - 1)
            torque = c.data[rows][:, idx]
            gcols = [c.names.index(f"{s}_adhesion") for s in ("left", "right") if f"{s}_adhesion" in c.names]
            if len(gcols) == 2:
                grasp = c.data[rows][:, gcols]
    layout = {k: (np.asarray(v["pos"], float), float(v["yaw"])) for k, v in meta.extra.get("layout", {}).items()}
    return _derive(path.name, kin, dt, qpos, qvel, torque, grasp, layout)


def _derive(name, kin: ReferenceKinematics, dt, qpos, qvel, torque, grasp, layout) -> Clip:
    m, d = kin.scene.model, kin.data
    n, b = len(qpos), len(kin.body_ids)
    body_pos, body_quat = np.empty((n, b, 3)), np.empty((n, b, 4))
    points = np.empty((n, 4, 3))
    for i in range(n):
        d.qpos[:] = qpos[i]
        mujoco.mj_kinematics(m, d)
        body_pos[i], body_quat[i] = d.xpos[kin.body_ids], d.xquat[kin.body_ids]
        points[i] = kin.points(d)
    a = kin.obj_qpos
    obj_pos, obj_quat = qpos[:, a : a + 3].copy(), qpos[:, a + 3 : a + 7].copy()
    contacts = np.stack([kin.contacts(points[i], obj_pos[i], obj_quat[i]) for i in range(n)])
    if grasp is None:
        grasp = contacts[:, :2].copy()
    return Clip(name, dt, qpos, qvel, body_pos, body_quat, points, obj_pos, obj_quat, contacts, grasp, torque, layout)


def _interp(t: np.ndarray, x: np.ndarray, grid: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(grid, t, x[:, j]) for j in range(x.shape[1])], axis=1)


def _resample_qpos(m, t: np.ndarray, qpos: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Linear interpolation, quaternions of free joints renormalised (and sign-aligned)."""
    q = qpos.copy()
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            a = m.jnt_qposadr[j] + 3
            quat = q[:, a : a + 4]
            for i in range(1, len(quat)):
                if np.dot(quat[i], quat[i - 1]) < 0:
                    quat[i] = -quat[i]
    out = _interp(t, q, grid)
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            a = m.jnt_qposadr[j] + 3
            out[:, a : a + 4] /= np.linalg.norm(out[:, a : a + 4], axis=1, keepdims=True)
    return out


def _finite_velocities(m, qpos: np.ndarray, dt: float) -> np.ndarray:
    v = np.zeros((len(qpos), m.nv))
    for i in range(1, len(qpos)):
        mujoco.mj_differentiatePos(m, v[i], dt, qpos[i - 1], qpos[i])
    if len(qpos) > 1:
        v[0] = v[1]
    return v


def _body(m, name: str) -> int:
    i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
    if i < 0:
        raise ValueError(f"train_tracker.references: no body '{name}' in the scene")
    return i


def episode_paths(folder: Path) -> list[Path]:
    """The episode files of a folder, in name order."""
    if not folder.is_dir():
        raise ArtifactError(folder, "no such episodes folder (run the stage that writes it)")
    files = sorted(folder.glob("*.mcap"))
    if not files:
        raise ArtifactError(folder, "no .mcap episodes in the folder")
    return files


def split_held_out(paths: list[Path], every: int) -> tuple[list[Path], list[Path]]:
    """Training and held-out episodes: every ``every``-th (indices every-1, 2every-1, ...) is
    held out; with fewer than ``every`` episodes the last one is both (``metrics.json`` says so)."""
    held = [p for i, p in enumerate(paths) if (i + 1) % every == 0]
    train = [p for i, p in enumerate(paths) if (i + 1) % every != 0]
    if not held:
        held = paths[-1:]
    return train, held
