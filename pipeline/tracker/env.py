"""The tracker's batched environment: N copies of the task scene in one process, each following
a reference clip in MuJoCo physics.

- Actuation: the G1's torque motors driven as joint PD servos by MuJoCo at the physics rate
  (each motor's gain kp and bias -kp q - kd qd, the force clipped to the motor's effort limit:
  the robot's ``stand_gains``). The policy's action sets the joint targets every policy step:
  ``q* = q_ref(next frame) + action_scale * effort / kp * a`` (residual around the reference,
  mjlab's scaling). PD in C at the physics rate costs no Python per physics step.
- Grasp: the palms' adhesion actuators follow the reference's grasp command (the recorded
  controller's signal, or the hand contact labels for kinematic clips): the object moves only
  through contact and adhesion forces.
- Fixture poses (the table's randomised placement) are model data, so every env has its own
  model copy, posed from the clip's recorded layout.
- Start states: the reference state at a clip time from the adaptive sampler.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.sim.robot_spec import match_group
from pipeline.sim.scene import Scene
from pipeline.spatial import yaw_quat
from pipeline.tracker.config import TrainTrackerConfig
from pipeline.tracker.references import Clip, ReferenceKinematics


def servo_model(scene: Scene) -> tuple[mujoco.MjModel, np.ndarray, np.ndarray, np.ndarray]:
    """A copy of the scene's model whose hinge motors are PD servos (ctrl = joint target).

    Returns:
        (model, kp [29], kd [29], effort [29]) in the robot's joint order.
    """
    m = copy.copy(scene.model)
    r = scene.robot
    groups = [match_group(n, scene.robot_cfg.stand_gains, "stand_gains") for n in r.joint_names]
    kp = np.array([g.kp for g in groups])
    kd = np.array([g.kd for g in groups])
    effort = scene.model.actuator_ctrlrange[r.motor_ids, 1].copy()
    for i, a in enumerate(r.motor_ids):
        m.actuator_gaintype[a] = mujoco.mjtGain.mjGAIN_FIXED
        m.actuator_gainprm[a, :] = 0.0
        m.actuator_gainprm[a, 0] = kp[i]
        m.actuator_biastype[a] = mujoco.mjtBias.mjBIAS_AFFINE
        m.actuator_biasprm[a, :] = 0.0
        m.actuator_biasprm[a, 1] = -kp[i]
        m.actuator_biasprm[a, 2] = -kd[i]
        m.actuator_ctrllimited[a] = 0
        m.actuator_forcelimited[a] = 1
        m.actuator_forcerange[a] = [-effort[i], effort[i]]
    return m, kp, kd, effort


@dataclass
class Batch:
    """What the observation, reward and termination code reads, for N envs (world frame)."""

    base_pos: np.ndarray  # [N, 3] pelvis
    base_rot: np.ndarray  # [N, 3, 3]
    base_linvel: np.ndarray  # [N, 3] world
    base_angvel: np.ndarray  # [N, 3] pelvis frame
    q: np.ndarray  # [N, 29]
    qd: np.ndarray  # [N, 29]
    body_pos: np.ndarray  # [N, B, 3]
    body_quat: np.ndarray  # [N, B, 4]
    points: np.ndarray  # [N, 4, 3] palms, lowest sole points
    obj_pos: np.ndarray  # [N, 3]
    obj_quat: np.ndarray  # [N, 4]
    obj_vel: np.ndarray  # [N, 3]
    contacts: np.ndarray  # [N, 4]
    obj_rot: np.ndarray  # [N, 3, 3]
    anchor_rot: np.ndarray  # [N, 3, 3]


class TrackerEnv:
    """N envs over one scene; ``clips`` is the library episodes are drawn from."""

    def __init__(self, scene: Scene, kin: ReferenceKinematics, clips: list[Clip], cfg: TrainTrackerConfig,
                 num_envs: int, policy_hz: float):  # fmt: skip
        self.scene, self.kin, self.clips, self.cfg = scene, kin, clips, cfg
        self.num_envs = num_envs
        base, self.kp, self.kd, self.effort = servo_model(scene)
        self.base_model = base
        self.decimation = max(1, round(scene.sim_cfg.physics_hz / policy_hz))
        self.dt = self.decimation * base.opt.timestep
        self.models = [copy.copy(base) for _ in range(num_envs)]
        self.datas = [mujoco.MjData(m) for m in self.models]
        r = scene.robot
        self.qpos_adr, self.dof_adr, self.motor_ids = r.qpos_adr, r.dof_adr, r.motor_ids
        self.adhesion = np.array([r.adhesion_ids["left"], r.adhesion_ids["right"]])
        self.base_q, self.base_v = r.base_qpos_adr, r.base_dof_adr
        self.home = scene.home_qpos[r.qpos_adr].copy()
        self.scale = cfg.action_scale * self.effort / self.kp
        self.fixtures = {e.name: scene.entities[e.name].body_id for e in scene.task.fixtures}
        self._home_pose = {n: (base.body_pos[b].copy(), base.body_quat[b].copy()) for n, b in self.fixtures.items()}
        self.obj_dof = next(e.free_dof_adr for e in scene.entities.values() if e.body_id == kin.object_id)
        lo, hi = base.jnt_range[[base.dof_jntid[a] for a in self.dof_adr]].T
        mid, half = (lo + hi) / 2, (hi - lo) / 2
        self.soft_lo, self.soft_hi = mid - 0.9 * half, mid + 0.9 * half
        self.act_dim = len(self.qpos_adr)
        # per-env episode state
        self.clip_id = np.zeros(num_envs, dtype=np.int64)
        self.frame = np.zeros(num_envs, dtype=np.int64)
        self.start_frame = np.zeros(num_envs, dtype=np.int64)
        self.steps = np.zeros(num_envs, dtype=np.int64)
        self.missing = np.zeros((num_envs, 2), dtype=np.int64)  # frames an expected hand contact is missing
        self.last_action = np.zeros((num_envs, self.act_dim))
        self.prev_action = np.zeros((num_envs, self.act_dim))
        self.max_steps = max(1, round(cfg.episode_s / self.dt))
        self._flatten()

    # ----------------------------------------------------------------- state
    def place(self, i: int, clip_id: int, frame: int) -> None:
        """Env ``i`` at the reference state of ``clip_id`` at ``frame``."""
        clip = self.clips[clip_id]
        m, d = self.models[i], self.datas[i]
        for name, b in self.fixtures.items():
            if name in clip.layout:
                pos, yaw = clip.layout[name]
                m.body_pos[b], m.body_quat[b] = pos, yaw_quat(yaw)
            else:
                m.body_pos[b], m.body_quat[b] = self._home_pose[name]
        mujoco.mj_resetData(m, d)
        d.qpos[:] = clip.qpos[frame]
        d.qvel[:] = clip.qvel[frame]
        d.ctrl[self.motor_ids] = d.qpos[self.qpos_adr]
        d.ctrl[self.adhesion] = clip.grasp[frame]
        mujoco.mj_forward(m, d)
        self.clip_id[i], self.frame[i], self.start_frame[i], self.steps[i] = clip_id, frame, frame, 0
        self.missing[i] = 0
        self.last_action[i] = 0.0
        self.prev_action[i] = 0.0

    def get_state(self) -> dict:
        """Everything an exact resume needs (physics, fixture poses, episode counters)."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        phys = []
        for m, d in zip(self.models, self.datas, strict=True):
            s = np.empty(mujoco.mj_stateSize(m, spec))
            mujoco.mj_getState(m, d, s, spec)
            phys.append(s)
        return {
            "physics": np.stack(phys),
            "fixtures": {
                n: np.stack([np.concatenate([m.body_pos[b], m.body_quat[b]]) for m in self.models])
                for n, b in self.fixtures.items()
            },
            **{
                k: getattr(self, k).copy()
                for k in ("clip_id", "frame", "start_frame", "steps", "missing", "last_action", "prev_action")
            },
        }

    def set_state(self, state: dict) -> None:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        for k in ("clip_id", "frame", "start_frame", "steps", "missing", "last_action", "prev_action"):
            getattr(self, k)[:] = state[k]
        for i, (m, d) in enumerate(zip(self.models, self.datas, strict=True)):
            for n, b in self.fixtures.items():
                m.body_pos[b], m.body_quat[b] = state["fixtures"][n][i, :3], state["fixtures"][n][i, 3:]
            mujoco.mj_setState(m, d, state["physics"][i], spec)
            mujoco.mj_kinematics(m, d)  # (mj_forward would also touch solver state)

    # ------------------------------------------------------------------ step
    def step_physics(self, actions: np.ndarray) -> None:
        """Joint targets around the next reference frame for one policy step, then physics."""
        for i, (m, d) in enumerate(zip(self.models, self.datas, strict=True)):
            clip = self.clips[self.clip_id[i]]
            nxt = min(self.frame[i] + 1, len(clip) - 1)
            d.ctrl[self.motor_ids] = clip.qpos[nxt, self.qpos_adr] + self.scale * actions[i]
            d.ctrl[self.adhesion] = clip.grasp[self.frame[i]]
            mujoco.mj_step(m, d, nstep=self.decimation)
            # mj_step leaves positions of the substep's start: the derived poses of the new state
            mujoco.mj_kinematics(m, d)
            self.frame[i] = nxt
        self.prev_action[:] = self.last_action
        self.last_action[:] = actions
        self.steps += 1

    def read(self, envs=None) -> Batch:
        """The state of ``envs`` (default all) as arrays."""
        envs = range(self.num_envs) if envs is None else envs
        kin, n = self.kin, len(envs)
        nb = len(kin.body_ids)
        a = self.act_dim
        shapes = [(n, 3), (n, 3, 3), (n, 3), (n, 3), (n, a), (n, a), (n, nb, 3), (n, nb, 4), (n, 4, 3), (n, 3), (n, 4),
                  (n, 3), (n, 4), (n, 3, 3), (n, 3, 3)]  # fmt: skip
        out = Batch(*(np.empty(s) for s in shapes))
        bq, bv, ov = self.base_q, self.base_v, self.obj_dof
        oq = kin.obj_qpos
        anchor = kin.body_ids[kin.anchor]
        for j, i in enumerate(envs):
            d = self.datas[i]
            out.base_pos[j] = d.qpos[bq : bq + 3]
            out.base_rot[j] = d.xmat[self.scene.robot.base_body].reshape(3, 3)
            out.base_linvel[j] = d.qvel[bv : bv + 3]
            out.base_angvel[j] = d.qvel[bv + 3 : bv + 6]
            out.q[j] = d.qpos[self.qpos_adr]
            out.qd[j] = d.qvel[self.dof_adr]
            out.body_pos[j] = d.xpos[kin.body_ids]
            out.body_quat[j] = d.xquat[kin.body_ids]
            out.points[j] = kin.points(d)
            out.obj_pos[j] = d.qpos[oq : oq + 3]
            out.obj_quat[j] = d.qpos[oq + 3 : oq + 7]
            out.obj_vel[j] = d.qvel[ov : ov + 3]
            out.contacts[j] = kin.contacts(out.points[j], out.obj_pos[j], out.obj_quat[j])
            out.obj_rot[j] = d.xmat[kin.object_id].reshape(3, 3)
            out.anchor_rot[j] = d.xmat[anchor].reshape(3, 3)
        return out

    def _flatten(self) -> None:
        """Every clip's reference quantities in one array per key (rows: clip offset + frame),
        so a batch's reference is one gather per key."""
        clips, bq, bv = self.clips, self.base_q, self.base_v
        cat = np.concatenate
        self._offset = np.concatenate([[0], np.cumsum([len(c) for c in clips])[:-1]]).astype(np.int64)
        self._length = np.array([len(c) for c in clips], dtype=np.int64)
        a = self.kin.anchor
        self._flat = {
            "q": cat([c.qpos[:, self.qpos_adr] for c in clips]),
            "qd": cat([c.qvel[:, self.dof_adr] for c in clips]),
            "base_pos": cat([c.qpos[:, bq : bq + 3] for c in clips]),
            "base_linvel": cat([c.qvel[:, bv : bv + 3] for c in clips]),
            "body_pos": cat([c.body_pos for c in clips]),
            "body_quat": cat([c.body_quat for c in clips]),
            "points": cat([c.points for c in clips]),
            "obj_pos": cat([c.obj_pos for c in clips]),
            "obj_quat": cat([c.obj_quat for c in clips]),
            "contacts": cat([c.contacts for c in clips]),
            "anchor_rot": quat_to_mat(cat([c.body_quat[:, a] for c in clips])),
            "obj_rot": quat_to_mat(cat([c.obj_quat for c in clips])),
        }

    def reference(self, offset: int = 0, envs=None) -> dict[str, np.ndarray]:
        """Reference quantities at each env's frame + ``offset`` (clamped to the clip's end)."""
        envs = np.arange(self.num_envs) if envs is None else np.asarray(envs)
        c = self.clip_id[envs]
        rows = self._offset[c] + np.minimum(self.frame[envs] + offset, self._length[c] - 1)
        return {k: v[rows] for k, v in self._flat.items()}

    def at_clip_end(self) -> np.ndarray:
        return self.frame >= self._length[self.clip_id] - 1

    def label(self, envs=None) -> tuple[np.ndarray, np.ndarray]:
        """The distillation label of each env's current frame and whether it has one.

        The recording controller's torque tau at the frame, as the PD target that produces it
        at the recorded state (q* = q + (tau + kd qd) / kp), in action units around the next
        reference frame. It depends on the frame, not on the env's state: the servo's feedback
        corrects a state off the reference, so the label holds for visited states too.
        """
        envs = range(self.num_envs) if envs is None else envs
        out = np.zeros((len(envs), self.act_dim))
        ok = np.zeros(len(envs), dtype=bool)
        for j, i in enumerate(envs):
            clip, k = self.clips[self.clip_id[i]], self.frame[i]
            if clip.torque is None:
                continue
            nxt = min(k + 1, len(clip) - 1)
            q, qd = clip.qpos[k, self.qpos_adr], clip.qvel[k, self.dof_adr]
            target = q + (clip.torque[k] + self.kd * qd) / self.kp
            out[j] = (target - clip.qpos[nxt, self.qpos_adr]) / self.scale
            ok[j] = True
        return out, ok


def quat_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle (rad) between wxyz quaternions, any leading shape."""
    dot = np.abs(np.sum(a * b, axis=-1))
    return 2.0 * np.arccos(np.clip(dot, -1.0, 1.0))


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """[..., 4] wxyz -> [..., 3, 3]."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ], axis=-1).reshape(*q.shape[:-1], 3, 3)  # fmt: skip
