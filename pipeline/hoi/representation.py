"""The HOI representation of the G1: humanoid, object and contacts per frame.

Per frame (feature order of :meth:`HoiSequence.features`):

========================  ====  ===================================================
group                     dims  meaning
========================  ====  ===================================================
``root_pos``              3     pelvis position (m)
``root_rot``              6     pelvis orientation, 6D (first two matrix columns)
``joints``                29    hinge angles (rad), MJCF order
``keypoints``             3·K   hand and foot points (m): palms, ankles, toes
``obj_pos``               3     object position (m)
``obj_rot``               6     object orientation, 6D
``contacts``              4     contact probability: left/right hand, left/right foot
========================  ====  ===================================================

Positions and rotations are in a frame given by :class:`PlanarFrame`: the global simulation
frame, or the *canonical* frame of a reference root pose (origin under the pelvis on the floor
plane, x along its heading; z stays height above the floor). :func:`to_canonical` and
:func:`to_global` convert. :func:`velocities` gives finite-difference velocities.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from pipeline.hoi import rotation as rot

CONTACT_NAMES = ("left_hand", "right_hand", "left_foot", "right_foot")
GROUPS = ("root_pos", "root_rot", "joints", "keypoints", "obj_pos", "obj_rot", "contacts")


@dataclass
class HoiSequence:
    """A humanoid–object interaction over ``N`` frames (times ``t`` need not be uniform)."""

    t: np.ndarray  # [N] s
    root_pos: np.ndarray  # [N, 3]
    root_rot: np.ndarray  # [N, 6]
    joints: np.ndarray  # [N, J]
    keypoints: np.ndarray  # [N, K, 3]
    obj_pos: np.ndarray  # [N, 3]
    obj_rot: np.ndarray  # [N, 6]
    contacts: np.ndarray  # [N, 4] in [0, 1]
    joint_names: list[str] = field(default_factory=list)
    keypoint_names: list[str] = field(default_factory=list)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def layout(self) -> FeatureLayout:
        return FeatureLayout(self.joints.shape[1], self.keypoints.shape[1])

    def features(self) -> np.ndarray:
        """[N, D] flat features in :data:`GROUPS` order."""
        n = len(self)
        return np.concatenate([getattr(self, g).reshape(n, -1) for g in GROUPS], axis=1, dtype=np.float64)

    @classmethod
    def from_features(
        cls, t: np.ndarray, x: np.ndarray, joint_names: list[str], keypoint_names: list[str]
    ) -> HoiSequence:
        """Inverse of :meth:`features` (6D rotations are re-orthonormalised)."""
        lay = FeatureLayout(len(joint_names), len(keypoint_names))
        parts = {g: np.asarray(x[:, s], dtype=np.float64) for g, s in lay.slices.items()}
        parts["keypoints"] = parts["keypoints"].reshape(len(t), -1, 3)
        for g in ("root_rot", "obj_rot"):
            parts[g] = rot.matrix_to_6d(rot.sixd_to_matrix(parts[g]))
        parts["contacts"] = np.clip(parts["contacts"], 0.0, 1.0)
        return cls(np.asarray(t, dtype=np.float64), **parts, joint_names=list(joint_names),
                   keypoint_names=list(keypoint_names))  # fmt: skip

    def take(self, index) -> HoiSequence:
        """The frames at ``index`` (slice, array of indices or mask)."""
        return replace(self, **{k: getattr(self, k)[index] for k in ("t", *GROUPS)})

    def keypoint(self, name: str) -> np.ndarray:
        return self.keypoints[:, self.keypoint_names.index(name)]


@dataclass(frozen=True)
class FeatureLayout:
    """Column slices of the flat features for ``joints`` hinges and ``keypoints`` points."""

    joints: int
    keypoints: int

    @property
    def sizes(self) -> dict[str, int]:
        return {"root_pos": 3, "root_rot": 6, "joints": self.joints, "keypoints": 3 * self.keypoints,
                "obj_pos": 3, "obj_rot": 6, "contacts": 4}  # fmt: skip

    @property
    def slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for g in GROUPS:
            out[g] = slice(start, start + self.sizes[g])
            start += self.sizes[g]
        return out

    @property
    def dim(self) -> int:
        return sum(self.sizes.values())


@dataclass(frozen=True)
class PlanarFrame:
    """A frame on the floor plane: origin ``(x, y, 0)``, rotated ``yaw`` about world z."""

    x: float
    y: float
    yaw: float

    @classmethod
    def of_root(cls, seq: HoiSequence, index: int = 0) -> PlanarFrame:
        """The canonical frame of frame ``index``'s pelvis (heading only; roll/pitch kept)."""
        m = rot.sixd_to_matrix(seq.root_rot[index])
        return cls(float(seq.root_pos[index, 0]), float(seq.root_pos[index, 1]), float(rot.yaw_of(m)))

    def to_dict(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "yaw": self.yaw}


def _transform(seq: HoiSequence, rz: np.ndarray, shift: np.ndarray, before: bool) -> HoiSequence:
    """p -> rz @ (p + shift) if ``before`` else rz @ p + shift; rotations -> rz @ R."""

    def pos(p):
        return (p + shift) @ rz.T if before else p @ rz.T + shift

    def ori(r6):
        return rot.matrix_to_6d(rz @ rot.sixd_to_matrix(r6))

    return replace(seq, root_pos=pos(seq.root_pos), keypoints=pos(seq.keypoints), obj_pos=pos(seq.obj_pos),
                   root_rot=ori(seq.root_rot), obj_rot=ori(seq.obj_rot))  # fmt: skip


def to_canonical(seq: HoiSequence, frame: PlanarFrame) -> HoiSequence:
    """Express a global sequence in ``frame``."""
    return _transform(seq, rot.rot_z(-frame.yaw), np.array([-frame.x, -frame.y, 0.0]), before=True)


def to_global(seq: HoiSequence, frame: PlanarFrame) -> HoiSequence:
    """Inverse of :func:`to_canonical`."""
    return _transform(seq, rot.rot_z(frame.yaw), np.array([frame.x, frame.y, 0.0]), before=False)


def velocities(seq: HoiSequence) -> dict[str, np.ndarray]:
    """Finite-difference velocities (central inside, one-sided at the ends).

    Returns:
        ``root_lin`` [N, 3] m/s, ``root_ang`` [N, 3] rad/s (world axes), ``joints`` [N, J] rad/s,
        ``obj_lin``, ``obj_ang`` [N, 3], ``keypoints`` [N, K, 3] m/s.
    """
    t = seq.t
    if len(t) < 2:
        z = np.zeros((len(t), 3))
        return {"root_lin": z, "root_ang": z, "joints": np.zeros_like(seq.joints), "obj_lin": z,
                "obj_ang": z, "keypoints": np.zeros_like(seq.keypoints)}  # fmt: skip
    return {
        "root_lin": np.gradient(seq.root_pos, t, axis=0),
        "root_ang": angular_velocity(rot.sixd_to_matrix(seq.root_rot), t),
        "joints": np.gradient(seq.joints, t, axis=0),
        "obj_lin": np.gradient(seq.obj_pos, t, axis=0),
        "obj_ang": angular_velocity(rot.sixd_to_matrix(seq.obj_rot), t),
        "keypoints": np.gradient(seq.keypoints, t, axis=0),
    }


def angular_velocity(m: np.ndarray, t: np.ndarray) -> np.ndarray:
    """World-frame angular velocity [N, 3] of rotations [N, 3, 3] by (central) differences."""
    from scipy.spatial.transform import Rotation

    r = Rotation.from_matrix(m)
    fwd = (r[1:] * r[:-1].inv()).as_rotvec() / np.diff(t)[:, None]  # [N-1]
    out = np.empty((len(t), 3))
    out[0], out[-1] = fwd[0], fwd[-1]
    out[1:-1] = 0.5 * (fwd[:-1] + fwd[1:])
    return out
