"""Every task scene builds, randomizes deterministically, renders, and the G1 stands 3 s."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.control.pd import JointPD
from pipeline.control.stand import run_stand
from pipeline.sim.env import SimEnv
from tests.conftest import TASKS


@pytest.mark.parametrize("task", TASKS)
def test_scene_builds_with_actuators_and_cameras(task, scenes):
    cfg, scene = scenes(task)
    m = scene.model
    assert len(scene.robot.joint_names) == 29
    assert m.nu == 29 + 2  # torque motors + palm adhesion
    limits = m.actuator_ctrlrange[scene.robot.motor_ids]
    assert np.all(limits[:, 1] > 0) and np.all(limits[:, 0] == -limits[:, 1])
    knee = scene.robot.joint_names.index("left_knee_joint")
    assert limits[knee, 1] == 139.0
    for cam in cfg.robot.cameras:
        assert m.camera(cam).id >= 0
    for site in ("trunk", "left_hip_yaw", "right_hip_yaw", "left_foot", "right_foot"):
        assert m.site(site).id >= 0
    assert m.opt.timestep == pytest.approx(1.0 / cfg.sim.physics_hz)


@pytest.mark.parametrize("task", TASKS)
def test_robot_stands_three_seconds(task, scenes):
    cfg, scene = scenes(task)
    env = SimEnv(scene)
    env.reset(0)
    result = run_stand(env, JointPD(scene, cfg.robot.stand_gains), 3.0, 0.6, 15.0)
    assert result.stood, result
    assert result.min_pelvis_height > 0.7
    assert result.base_drift_m < 0.1


@pytest.mark.parametrize("task", TASKS)
def test_reset_is_deterministic_and_randomized(task, scenes):
    _, scene = scenes(task)
    env = SimEnv(scene)
    env.reset(3)
    a_qpos, a_body = env.data.qpos.copy(), env.model.body_pos.copy()
    env.reset(3)
    assert np.array_equal(a_qpos, env.data.qpos) and np.array_equal(a_body, env.model.body_pos)
    env.reset(4)
    assert not (np.array_equal(a_qpos, env.data.qpos) and np.array_equal(a_body, env.model.body_pos))


def test_contacts_and_render(scenes):
    cfg, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(0)
    run_stand(env, JointPD(scene, cfg.robot.stand_gains), 0.3, 0.6, 15.0)
    contacts = env.contacts()
    pairs = {frozenset((c.geom1, c.geom2)) for c in contacts}
    assert frozenset(("floor", "left_sole")) in pairs and frozenset(("floor", "right_sole")) in pairs
    assert any({c.body1, c.body2} == {"box", "table"} for c in contacts)
    assert sum(c.normal_force for c in contacts if "sole" in c.geom1 + c.geom2) > 100.0
    img = env.render("ego", 64, 48)
    assert img.shape == (48, 64, 3) and img.dtype == np.uint8 and img.std() > 5
    env.close()
