"""Recording simulation state into an MCAP episode at the configured state rate."""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.artifacts.episode import EpisodeMeta, TransformStream
from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.robot.action import ACTION_NAMES
from pipeline.sim.env import SimEnv

QPOS, QVEL, CTRL, ACTION = "/state/qpos", "/state/qvel", "/state/ctrl", "/action"


def _names(model, kind, count: int, prefix: str) -> list[str]:
    return [mujoco.mj_id2name(model, kind, i) or f"{prefix}{i}" for i in range(count)]


def episode_meta(env: SimEnv, cfg_dict: dict, seed: int, extra: dict | None = None) -> EpisodeMeta:
    """Episode metadata; ``extra.layout`` holds the sampled entity poses, which fixtures need
    for exact replay (their poses live in the model, not in qpos)."""
    scene, sim = env.scene, env.scene.sim_cfg
    layout = env.last_reset.layout if env.last_reset else {}
    return EpisodeMeta(
        task=scene.task.name,
        seed=seed,
        config=cfg_dict,
        model_hash=scene.model_hash,
        kinematic=False,
        rates={
            "physics_hz": sim.physics_hz,
            "control_hz": sim.control_hz,
            "state_hz": sim.state_hz,
            "dataset_hz": sim.dataset_hz,
        },
        extra={
            "layout": {k: {"pos": v.pos.tolist(), "yaw": v.yaw} for k, v in layout.items()},
            **(extra or {}),
        },
    )


class StateRecorder:
    """Writes qpos/qvel/ctrl streams, body transforms and (optionally) actions.

    Args:
        writer: the open episode writer.
        env: the environment.
        transforms: write ``/tf`` with every state. Off, the states are kept and
            ``write_transforms`` adds it later (or never): body poses follow from qpos by
            forward kinematics, so an episode that may be discarded (a generation trial) skips
            their encoding, a fifth of the recording's cost.
        defer: keep every sample and encode them at ``flush`` (or never, for an episode that
            is discarded). Encoded between control ticks, the samples cost 5 % of a generation
            trial's wall time (box_lift_floor); encoded in one loop at the end, a fraction of
            that. The file is the same but for the order of messages of different topics.
    """

    def __init__(self, writer: EpisodeWriter, env: SimEnv, transforms: bool = True, defer: bool = False):
        m = env.model
        self.w, self.env = writer, env
        self.qpos_names = qpos_names(m)
        self.qvel_names = qvel_names(m)
        self.ctrl_names = _names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu, "act")
        self.body_ids = list(range(1, m.nbody))
        self.frame_names = frame_names(m)
        self.transforms, self.defer = transforms, defer
        self._states: list[tuple[float, np.ndarray]] = []
        self._pending: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []
        self._pending_actions: list[tuple[float, np.ndarray]] = []
        self._recorded = self._acted = False

    def record_state(self) -> None:
        d, t = self.env.data, self.env.time
        qpos = d.qpos.copy()
        if self.defer:
            self._pending.append((t, qpos, d.qvel.copy(), d.ctrl.copy()))
        else:
            self._write_state(t, qpos, d.qvel, d.ctrl)
        if self.transforms:
            self.w.add_transforms_sample(t, self.frame_names, *frame_poses(self.env.model, d))
        else:
            self._states.append((t, qpos))

    def _write_state(self, t: float, qpos, qvel, ctrl) -> None:
        # the column names go with a stream's first sample only (the writer compares them with
        # the first's at every sample that has them)
        first = not self._recorded
        self.w.add_stream_sample(QPOS, t, qpos, names=self.qpos_names if first else None)
        self.w.add_stream_sample(QVEL, t, qvel, names=self.qvel_names if first else None)
        self.w.add_stream_sample(CTRL, t, ctrl, names=self.ctrl_names if first else None)
        self._recorded = True

    def flush(self) -> None:
        """Encodes the samples kept by ``defer`` (a no-op without it)."""
        for sample in self._pending:
            self._write_state(*sample)
        for t, action in self._pending_actions:
            self._write_action(t, action)
        self._pending.clear()
        self._pending_actions.clear()

    def write_transforms(self) -> None:
        """Adds ``/tf`` for the states recorded without it (forward kinematics of their qpos)."""
        if self._states:
            t = np.array([s[0] for s in self._states])
            tf = transforms_from_qpos(self.env.model, t, np.stack([s[1] for s in self._states]))
            self.w.add_transforms(tf)
            self._states.clear()

    def record_action(self, action: np.ndarray) -> None:
        if self.defer:
            self._pending_actions.append((self.env.time, np.array(action, dtype=np.float64)))
        else:
            self._write_action(self.env.time, action)

    def _write_action(self, t: float, action: np.ndarray) -> None:
        self.w.add_stream_sample(ACTION, t, action, names=None if self._acted else ACTION_NAMES)
        self._acted = True


class RateRecorder:
    """Records at the state and dataset rates when called after each control tick.

    Args:
        writer: the open episode writer.
        env: the environment.
        action: returns the current hybrid action vector.
        on_state: called with the env at every recorded state (e.g. a success evaluator).
        transforms, defer: see ``StateRecorder``.
    """

    def __init__(self, writer: EpisodeWriter, env: SimEnv, action, on_state=None, transforms: bool = True,
                 defer: bool = False):  # fmt: skip
        self.rec = StateRecorder(writer, env, transforms, defer)
        self.env, self.action, self.on_state = env, action, on_state
        sim = env.scene.sim_cfg
        self.state_dt, self.action_dt = 1.0 / sim.state_hz, 1.0 / sim.dataset_hz
        self.next_state = self.next_action = env.time
        self.frames = 0

    def write_transforms(self) -> None:
        """See ``StateRecorder.write_transforms``."""
        self.rec.write_transforms()

    def flush(self) -> None:
        """See ``StateRecorder.flush``."""
        self.rec.flush()

    def __call__(self, env: SimEnv) -> None:
        t = env.data.time + 1e-9  # called every control tick: one read of the time
        if t >= self.next_state:
            self.rec.record_state()
            if self.on_state is not None:
                self.on_state(env)
            self.frames += 1
            self.next_state += self.state_dt
        if t >= self.next_action:
            self.rec.record_action(self.action())
            self.next_action += self.action_dt


# MuJoCo's camera looks along -z with y up; an image frame (Foxglove, ROS, OpenCV) looks along
# +z with y down: the same axes turned half a turn about x.
_OPTICAL = np.array([0.0, 1.0, 0.0, 0.0])


def frame_names(model) -> list[str]:
    """The ``/tf`` frames: every body but the world, then every camera (by name)."""
    cams = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or f"camera{i}" for i in range(model.ncam)]
    return [model.body(i).name for i in range(1, model.nbody)] + cams


def frame_poses(model, data) -> tuple[np.ndarray, np.ndarray]:
    """World positions [F, 3] and wxyz orientations [F, 4] of ``frame_names``' frames, from
    ``data``'s current kinematics. Cameras are optical frames (z forward, x right, y down),
    which is how Foxglove's 3D panel projects their images."""
    pos = np.concatenate([data.xpos[1:], data.cam_xpos])
    quat = np.empty((model.nbody - 1 + model.ncam, 4))
    quat[: model.nbody - 1] = data.xquat[1:]
    q = np.empty(4)
    for c in range(model.ncam):
        mujoco.mju_mat2Quat(q, data.cam_xmat[c])
        mujoco.mju_mulQuat(quat[model.nbody - 1 + c], q, _OPTICAL)
    return pos, quat


def transforms_from_qpos(model, t: np.ndarray, qpos: np.ndarray) -> TransformStream:
    """``/tf`` (``frame_names``: bodies and cameras) at each [N, nq] ``qpos`` (forward
    kinematics), as ``StateRecorder`` writes it."""
    data = mujoco.MjData(model)
    names = frame_names(model)
    pos, quat = np.empty((len(t), len(names), 3)), np.empty((len(t), len(names), 4))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)  # a camera that tracks a body needs the subtree centres
        mujoco.mj_camlight(model, data)
        pos[i], quat[i] = frame_poses(model, data)
    return TransformStream(t, names, pos, quat)


def qvel_names(m) -> list[str]:
    """``/state/qvel`` columns: a 1-DoF joint's name, ``name:vx``...``name:wz`` for a free
    joint (linear then angular), ``name:wx``...``name:wz`` for a ball joint."""
    names = [f"qvel{i}" for i in range(m.nv)]
    suffix = {
        int(mujoco.mjtJoint.mjJNT_FREE): ["vx", "vy", "vz", "wx", "wy", "wz"],
        int(mujoco.mjtJoint.mjJNT_BALL): ["wx", "wy", "wz"],
    }
    for j in range(m.njnt):
        adr, name = m.jnt_dofadr[j], m.joint(j).name
        if not name:  # unnamed: keep qvel<i>
            continue
        for k, s in enumerate(suffix.get(int(m.jnt_type[j]), [""])):
            names[adr + k] = f"{name}:{s}" if s else name
    return names


def qpos_names(m) -> list[str]:
    names = [f"qpos{i}" for i in range(m.nq)]
    suffix = {
        int(mujoco.mjtJoint.mjJNT_FREE): ["x", "y", "z", "qw", "qx", "qy", "qz"],
        int(mujoco.mjtJoint.mjJNT_BALL): ["qw", "qx", "qy", "qz"],
    }
    for j in range(m.njnt):
        adr, name = m.jnt_qposadr[j], m.joint(j).name
        parts = suffix.get(int(m.jnt_type[j]), [""])
        for k, s in enumerate(parts):
            names[adr + k] = f"{name}:{s}" if s else name
    return names
