"""The npz motion importer: a synthetic motion round-trips exactly through an MCAP episode."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pipeline.artifacts.episode import EpisodeMeta
from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.sources.npz_motion import (
    Motion,
    episode_to_motion,
    load_motion,
    motion_to_episode,
    save_motion,
)


def synthetic_motion(scene, frames: int = 40, fps: float = 50.0) -> Motion:
    """A kinematically consistent motion: the robot sways its arms and walks slowly while a
    box rises; body poses and velocities from MuJoCo forward kinematics."""
    m, r = scene.model, scene.robot
    data = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    names = list(r.joint_names)
    joint_pos, joint_vel = np.zeros((frames, 36)), np.zeros((frames, 35))
    bodies = [m.body(b).name for b in r.body_ids]
    body_pos, body_quat = np.zeros((frames, len(bodies), 3)), np.zeros((frames, len(bodies), 4))
    lin, ang = np.zeros_like(body_pos), np.zeros_like(body_pos)
    phase = rng.uniform(0, np.pi, size=29)
    for k in range(frames):
        t = k / fps
        q = scene.home_qpos.copy()
        a = r.base_qpos_adr
        q[a] += 0.2 * t
        q[r.qpos_adr] += 0.2 * np.sin(2 * np.pi * 0.5 * t + phase)
        data.qpos[:] = q
        data.qvel[:] = 0
        data.qvel[r.base_dof_adr] = 0.2
        data.qvel[r.dof_adr] = 0.2 * np.pi * np.cos(2 * np.pi * 0.5 * t + phase)
        mujoco.mj_forward(m, data)
        joint_pos[k] = np.concatenate([q[a : a + 7], q[r.qpos_adr]])
        joint_vel[k] = np.concatenate([data.qvel[:6], data.qvel[r.dof_adr]])
        body_pos[k], body_quat[k] = data.xpos[r.body_ids], data.xquat[r.body_ids]
        for i, b in enumerate(r.body_ids):
            vel = np.zeros(6)
            mujoco.mj_objectVelocity(m, data, mujoco.mjtObj.mjOBJ_BODY, b, vel, 0)
            ang[k, i], lin[k, i] = vel[:3], vel[3:]
    obj = np.column_stack([np.full(frames, 1.75), np.zeros(frames), 0.82 + np.linspace(0, 0.2, frames)])
    quat = np.tile([1.0, 0, 0, 0], (frames, 1))
    return Motion(fps, joint_pos, joint_vel, body_pos, body_quat, lin, ang, names, bodies, obj, quat)


def test_npz_round_trip_is_exact(scenes, tmp_path):
    _, scene = scenes("box_lift")
    motion = synthetic_motion(scene)
    save_motion(tmp_path / "motion.npz", motion)
    loaded = load_motion(tmp_path / "motion.npz")
    ep = motion_to_episode(loaded, scene, EpisodeMeta(task="box_lift", seed=0), object_name="box")
    assert ep.meta.kinematic
    write_episode(tmp_path / "ep.mcap", ep)
    back = episode_to_motion(read_episode(tmp_path / "ep.mcap"))
    for key in (
        "joint_pos",
        "joint_vel",
        "body_pos_w",
        "body_quat_w",
        "body_lin_vel_w",
        "body_ang_vel_w",
        "object_pos_w",
        "object_quat_w",
    ):
        assert np.array_equal(getattr(back, key), getattr(motion, key)), key
    assert back.fps == motion.fps and back.joint_names == motion.joint_names
    assert back.body_names == motion.body_names


def test_imported_actions_read_the_motion(scenes):
    _, scene = scenes("box_lift")
    motion = synthetic_motion(scene)
    ep = motion_to_episode(motion, scene, EpisodeMeta(task="box_lift", seed=0), object_name="box")
    action = ep.streams["/action"].data
    assert np.allclose(action[:, 17], 0.2)  # forward base velocity in the heading frame
    assert np.allclose(action[:, 20], motion.joint_pos[:, 2])  # pelvis height


def test_bad_npz_names_file_and_key(tmp_path, scenes):
    _, scene = scenes("box_lift")
    motion = synthetic_motion(scene, frames=5)
    save_motion(tmp_path / "m.npz", motion)
    data = dict(np.load(tmp_path / "m.npz"))
    data.pop("body_quat_w")
    np.savez(tmp_path / "broken.npz", **data)
    with pytest.raises(ArtifactError, match=r"broken.npz: npz motion lacks key\(s\) body_quat_w"):
        load_motion(tmp_path / "broken.npz")
    (tmp_path / "junk.npz").write_text("not an npz")
    with pytest.raises(ArtifactError, match=r"junk\.npz: not a readable npz"):
        load_motion(tmp_path / "junk.npz")
