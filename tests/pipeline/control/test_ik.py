"""Whole-body IK: reachable targets are reached with the smallest joint set, unreachable ones
are reported as such, the feet stay put and the CoM stays over them."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from pipeline.control.ik.solver import PalmTarget, WholeBodyIK
from pipeline.sim.env import SimEnv


@pytest.fixture(scope="module")
def setup(scenes):
    cfg, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(None)
    return cfg, scene, env, WholeBodyIK(scene, cfg.control.ik, cfg.robot)


def _site(model, data, name):
    return data.site_xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)].copy()


def _fk_palms(scene, qpos, changes: dict[str, float]):
    data = mujoco.MjData(scene.model)
    data.qpos[:] = qpos
    for name, value in changes.items():
        data.qpos[scene.robot.qpos_adr[scene.robot.joint_names.index(name)]] = value
    mujoco.mj_kinematics(scene.model, data)
    return data


def test_arm_reachable_target_uses_the_arm_with_the_legs_balancing(setup):
    cfg, scene, env, ik = setup
    q0 = env.data.qpos.copy()
    rng = np.random.default_rng(0)
    arm = [n for n in scene.robot.joint_names if n.startswith("right_") and ("shoulder" in n or "elbow" in n)]
    tested = 0
    while tested < 5:
        changes = {n: q0[scene.robot.qpos_adr[scene.robot.joint_names.index(n)]] + rng.uniform(-0.3, 0.3) for n in arm}
        data = _fk_palms(scene, q0, changes)
        if ik.self_collision(data.qpos):
            continue  # the wrist inside the hip: not a posture the arm can reach
        tested += 1
        target = PalmTarget("right_palm", _site(scene.model, data, "right_palm"))
        result = ik.solve(q0, [target])
        assert result.success, result.reason
        assert result.joint_set == "arm"
        assert result.position_errors["right_palm"] <= cfg.control.ik.position_tolerance
        # the waist stays; the legs only balance as the standing controller does: pelvis height
        # held, pelvis level, CoM over the feet's midpoint; the other arm holds its pose (free,
        # it was swung to its limits as a counterweight)
        held = [a for n, a in zip(scene.robot.joint_names, scene.robot.qpos_adr, strict=True)
                if n.startswith(("waist", "left_shoulder", "left_elbow", "left_wrist"))]  # fmt: skip
        assert np.allclose(result.qpos[held], q0[held])
        assert _pelvis_z(scene, result.qpos) == pytest.approx(_pelvis_z(scene, q0), abs=1e-4)
        solved = _fk_palms(scene, result.qpos, {})
        mujoco.mj_comPos(scene.model, solved)
        assert solved.xmat[scene.robot.base_body].reshape(3, 3)[2, 2] > np.cos(np.radians(0.5))
        feet = np.mean([_site(scene.model, solved, f)[:2] for f in ("left_foot", "right_foot")], axis=0)
        assert np.linalg.norm(solved.subtree_com[scene.robot.base_body][:2] - feet) < 2e-3
        for foot in ("left_foot", "right_foot"):
            assert np.allclose(_site(scene.model, solved, foot), _site(scene.model, env.data, foot), atol=2e-3)


def test_higher_target_escalates_and_keeps_feet_and_com(setup):
    _, scene, env, ik = setup
    q0 = env.data.qpos.copy()
    palm = _site(scene.model, env.data, "right_palm")
    result = ik.solve(q0, [PalmTarget("right_palm", palm + [0.25, 0.0, -0.2])])
    assert result.success, result.reason
    assert result.joint_set != "arm" and result.tried[0] == "arm"
    data = mujoco.MjData(scene.model)
    data.qpos[:] = result.qpos
    mujoco.mj_kinematics(scene.model, data)
    for foot in ("left_foot", "right_foot"):
        assert np.allclose(_site(scene.model, data, foot), _site(scene.model, env.data, foot), atol=2e-3)
    mujoco.mj_comPos(scene.model, data)
    com = data.subtree_com[scene.robot.base_body][:2]
    feet = np.array([_site(scene.model, data, f)[:2] for f in ("left_foot", "right_foot")])
    assert feet[:, 0].min() - 0.1 < com[0] < feet[:, 0].max() + 0.1
    assert feet[:, 1].min() < com[1] < feet[:, 1].max()


def test_unreachable_target_is_reported(setup):
    _, scene, env, ik = setup
    q0 = env.data.qpos.copy()
    palm = _site(scene.model, env.data, "right_palm")
    result = ik.solve(q0, [PalmTarget("right_palm", palm + [1.5, 0.0, 0.0])])
    assert not result.success
    assert result.reason.startswith("unreachable")
    assert result.tried == [s.name for s in ik.cfg.joint_sets]


def test_reject_hook_turns_a_solution_down(setup):
    _, scene, env, ik = setup
    q0 = env.data.qpos.copy()
    palm = _site(scene.model, env.data, "left_palm")
    result = ik.solve(q0, [PalmTarget("left_palm", palm + [0.03, 0, 0.03])], reject=lambda q: "collides")
    assert not result.success and "collides" in result.reason


def _pelvis_z(scene, qpos) -> float:
    return float(qpos[scene.robot.base_qpos_adr + 2])


def test_floor_target_keeps_the_pelvis_inside_the_controllers_range(setup):
    cfg, scene, env, ik = setup
    lo, hi = cfg.control.locomotion.stand.pelvis_height_range
    assert tuple(ik.pelvis_range) == (lo, hi)  # the locomotion value, not a copy
    assert ik.cfg.hip_hinge == cfg.control.locomotion.stand.hip_hinge
    q0 = env.data.qpos.copy()
    targets = [
        PalmTarget("left_palm", np.array([0.3, 0.17, 0.25])),
        PalmTarget("right_palm", np.array([0.3, -0.17, 0.25])),
    ]
    # Palms 0.25 m above the floor (a floor box's top): reached by squatting inside the range,
    # with the pelvis pitched forward as the controller's hip hinge pitches it at that height.
    result = ik.solve(q0, targets, joint_sets=["full_body"])
    assert result.success, result.reason
    z = _pelvis_z(scene, result.qpos)
    assert lo - 1e-3 <= z <= hi + 1e-3
    w, x, y, zq = result.qpos[scene.robot.base_qpos_adr + 3 : scene.robot.base_qpos_adr + 7]
    pitch = np.arcsin(2.0 * (w * y - zq * x))
    expected = cfg.control.locomotion.stand.hip_hinge.pitch(z)
    assert expected > 0.1 and pitch == pytest.approx(expected, abs=np.radians(1.0))
    # With the bound raised above that squat the pelvis stays on the bound, or the targets
    # are reported unreachable: never a squat the controller clips.
    high = WholeBodyIK(scene, dataclasses.replace(cfg.control.ik, pelvis_height_range=[z + 0.05, hi]), cfg.robot)
    bounded = high.solve(q0, targets, joint_sets=["full_body"])
    if bounded.success:
        assert _pelvis_z(scene, bounded.qpos) >= z + 0.05 - 1e-3
    else:
        assert bounded.reason.startswith("unreachable")


def test_solutions_are_level_and_centred_like_the_standing_controller(setup):
    # the pelvis pitched as the controller holds it at the solution's height (stand.hip_hinge:
    # level above the hinge height, forward below), the CoM over the feet
    cfg, scene, env, ik = setup
    q0 = env.data.qpos.copy()
    palm = _site(scene.model, env.data, "right_palm")
    result = ik.solve(q0, [PalmTarget("right_palm", palm + [0.15, 0.0, -0.2])], joint_sets=["arm_legs", "full_body"])
    assert result.success, result.reason
    data = _fk_palms(scene, result.qpos, {})
    mujoco.mj_comPos(scene.model, data)
    R = data.xmat[scene.robot.base_body].reshape(3, 3)
    pitch = cfg.control.ik.hip_hinge.pitch(_pelvis_z(scene, result.qpos))
    assert np.degrees(abs(np.arccos(np.clip(R[2, 2], -1, 1)) - pitch)) < 1.0
    feet = np.mean([_site(scene.model, data, f)[:2] for f in ("left_foot", "right_foot")], axis=0)
    assert np.linalg.norm(data.subtree_com[scene.robot.base_body][:2] - feet) < 5e-3


def test_cross_body_reach_does_not_put_the_arm_through_the_torso(setup):
    _, _, env, ik = setup
    q0 = env.data.qpos.copy()
    # The right palm to the left of the chest: the plain arm-only solution puts the upper arm
    # 10 cm into the torso (it jammed and threw the robot over in physics).
    result = ik.solve(q0, [PalmTarget("right_palm", np.array([0.188, 0.218, 1.153]))])
    assert result.success, result.reason
    assert ik.self_collision(result.qpos) is None
