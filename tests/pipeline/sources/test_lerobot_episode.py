"""The LeRobot importer reads back an episode the project wrote (render_dataset's layout)."""

from __future__ import annotations

import numpy as np

from pipeline.artifacts.episode import EpisodeMeta
from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for
from pipeline.control.pd import JointPD
from pipeline.control.stand import hold_action
from pipeline.robot.action import ACTION_NAMES
from pipeline.robot.observation import proprioception, state_names
from pipeline.sim.env import SimEnv
from pipeline.sources.lerobot_episode import import_lerobot_episode


def test_reads_an_episode_the_project_wrote(scenes, tmp_path):
    cfg, scene = scenes("push_button")
    env = SimEnv(scene)
    env.reset(1)
    pd = JointPD(scene, cfg.robot.stand_gains)
    target = env.data.qpos[scene.robot.qpos_adr].copy()
    states, actions = [], []
    for _ in range(20):  # 25 Hz frames of a PD stand
        states.append(proprioception(env.data.qpos, env.data.qvel, env.data.ctrl, scene))
        actions.append(hold_action(env, target))
        for _ in range(20):
            pd.apply(env.data, target)
            env.step()
    feats = features_for(state_names(scene.robot.joint_names), ACTION_NAMES, {"ego": (32, 32)})
    frames = {
        "observation.state": np.array(states, np.float32),
        "action": np.array(actions, np.float32),
        "observation.images.ego": np.zeros((20, 32, 32, 3), np.uint8),
    }
    with LeRobotWriter(tmp_path / "ds", "hoiforge/test", 25, feats) as w:
        w.add_episode(frames, task="Press red button.")
    ep = import_lerobot_episode(tmp_path / "ds", 0, scene, EpisodeMeta(task="push_button", seed=1))
    assert ep.meta.kinematic and ep.meta.extra["source"] == "lerobot"
    qpos = ep.streams["/state/qpos"].data
    assert qpos.shape == (20, scene.model.nq)
    np.testing.assert_allclose(qpos[:, scene.robot.qpos_adr], frames["observation.state"][:, :29], atol=1e-6)
    np.testing.assert_allclose(ep.streams["/action"].data, frames["action"], atol=1e-6)
    # Orientation rebuilt from gravity matches the simulated one's tilt.
    rebuilt = proprioception(qpos[-1], ep.streams["/state/qvel"].data[-1], ep.streams["/state/ctrl"].data[-1], scene)
    np.testing.assert_allclose(rebuilt[58:61], states[-1][58:61], atol=1e-5)
