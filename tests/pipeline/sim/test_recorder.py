"""A deferred recorder writes the same streams as one that encodes every sample as it comes."""

from __future__ import annotations

import numpy as np

from pipeline.artifacts.mcap_episode import EpisodeWriter, read_episode
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import ACTION, QPOS, RateRecorder, episode_meta


def _record(env: SimEnv, path, defer: bool, flush: bool = True) -> None:
    env.reset(0)
    rng = np.random.default_rng(0)
    with EpisodeWriter(path, episode_meta(env, {}, 0)) as writer:
        rec = RateRecorder(writer, env, lambda: np.arange(23, dtype=float) + env.time, transforms=False,
                           defer=defer)  # fmt: skip
        rec(env)
        for _ in range(60):  # a few state and action periods, the arms moving
            env.data.ctrl[:] = rng.normal(0.0, 5.0, env.model.nu)
            env.step(n=4)
            rec(env)
        if flush:
            rec.flush()
        rec.write_transforms()


def test_deferred_streams_equal_immediate(scenes, tmp_path):
    _, scene = scenes("box_lift")
    env = SimEnv(scene)
    _record(env, tmp_path / "now.mcap", defer=False)
    _record(env, tmp_path / "later.mcap", defer=True)
    now, later = read_episode(tmp_path / "now.mcap"), read_episode(tmp_path / "later.mcap")
    assert set(now.streams) == set(later.streams) and {QPOS, ACTION} <= set(now.streams)
    for topic, stream in now.streams.items():
        np.testing.assert_array_equal(stream.t, later.streams[topic].t)
        np.testing.assert_array_equal(stream.data, later.streams[topic].data)
        assert stream.names == later.streams[topic].names
    assert len(now.streams[QPOS].t) > 5
    np.testing.assert_array_equal(now.transforms.pos, later.transforms.pos)


def test_deferred_without_flush_writes_no_streams(scenes, tmp_path):
    _, scene = scenes("box_lift")
    _record(SimEnv(scene), tmp_path / "dropped.mcap", defer=True, flush=False)
    assert not read_episode(tmp_path / "dropped.mcap").streams


def test_cameras_are_optical_frames_in_tf_and_joints_are_named(scenes, tmp_path):
    """Foxglove places the ego image with the camera's /tf frame (z forward, x right, y down)
    and its calibration: a point straight ahead of MuJoCo's camera projects to the image
    centre, one above it to a smaller row; the rendered episode gets the same frames."""
    import mujoco

    from pipeline.artifacts.mcap_episode import JOINTS_TOPIC
    from pipeline.sim.recorder import QVEL, StateRecorder, transforms_from_qpos

    _, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(0)
    path = tmp_path / "tf.mcap"
    with EpisodeWriter(path, episode_meta(env, {}, 0)) as writer:
        rec = StateRecorder(writer, env)
        for _ in range(3):
            env.step(n=4)
            rec.record_state()
    episode = read_episode(path)
    tf, m, d = episode.transforms, env.model, env.data
    cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "ego")
    k = tf.names.index("ego")
    np.testing.assert_array_equal(tf.pos[-1, k], d.cam_xpos[cam])
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, tf.quat_wxyz[-1, k])
    rot, mj = rot.reshape(3, 3), d.cam_xmat[cam].reshape(3, 3)
    np.testing.assert_allclose(rot[:, 2], -mj[:, 2], atol=1e-12)  # looks where MuJoCo's camera looks
    np.testing.assert_allclose(rot[:, 1], -mj[:, 1], atol=1e-12)  # image rows grow downwards
    ahead_up = d.cam_xpos[cam] - 2.0 * mj[:, 2] + 0.1 * mj[:, 1]
    x, y, z = rot.T @ (ahead_up - tf.pos[-1, k])
    assert z > 0 and abs(x) < 1e-9 and y < 0  # in front, centred, above the centre row
    # the names a reader sees: joints by name, no dof<i>
    assert not any(n.startswith("dof") for n in episode.streams[QVEL].names)
    assert scene.robot.joint_names[0] in episode.streams[QVEL].names
    with open(path, "rb") as f:
        from mcap.reader import make_reader

        topics = {c.topic for c in make_reader(f).get_summary().channels.values()}
    assert JOINTS_TOPIC in topics
    # forward kinematics of the recorded qpos gives the same camera frames (the rendered path)
    qpos = episode.streams[QPOS]
    fk = transforms_from_qpos(m, qpos.t, qpos.data)
    assert fk.names == tf.names
    np.testing.assert_allclose(fk.pos[:, k], tf.pos[:, k], atol=0.05)  # recorded one step apart at most
