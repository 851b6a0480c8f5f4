"""The tracker's env in real physics: stepping, rewards at and away from the reference,
termination, contact guidance."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline.tracker.env import TrackerEnv
from pipeline.tracker.observations import observe
from pipeline.tracker.rewards import rewards
from pipeline.tracker.termination import terminations


def _env(library, cfg, n=2):
    tc = cfg.train_tracker
    return TrackerEnv(library.scene, library.kin, library.sets["train"], tc, n, tc.policy_hz)


def test_env_steps_physics(library, tracker_cfg):
    env = _env(library, tracker_cfg)
    env.place(0, 0, 0)
    env.place(1, 0, 10)
    t0 = [d.time for d in env.datas]
    q0 = env.read().q.copy()
    for _ in range(5):
        env.step_physics(np.zeros((2, env.act_dim)))
    assert env.decimation == 10
    assert [d.time - t for d, t in zip(env.datas, t0, strict=True)] == pytest.approx([0.1, 0.1])
    s = env.read()
    assert not np.allclose(s.q, q0)  # physics moved the joints
    assert np.all(s.base_pos[:, 2] > 0.6)  # the robot still stands on its PD servos
    assert list(env.frame) == [5, 15]


def test_reward_is_one_at_the_reference_and_falls_with_error(library, tracker_cfg):
    tc = tracker_cfg.train_tracker
    env = _env(library, tracker_cfg, 1)
    env.place(0, 0, 20)
    total, terms = rewards(env, env.read(), env.reference(0), tc.reward, True)
    assert total[0] == pytest.approx(1.0, abs=1e-6)
    last = 1.0
    for shift in (0.05, 0.15, 0.4):
        env.place(0, 0, 20)
        d = env.datas[0]
        d.qpos[env.base_q] += shift  # the whole robot off by `shift` m
        d.qpos[env.kin.obj_qpos + 2] += shift
        import mujoco

        mujoco.mj_kinematics(env.models[0], d)
        total, terms = rewards(env, env.read(), env.reference(0), tc.reward, True)
        assert total[0] < last
        assert terms["body_pos"][0] == pytest.approx(np.exp(-(shift**2) / tc.reward.body_pos.sigma**2), rel=1e-6)
        last = total[0]


def test_termination_fires(library, tracker_cfg):
    import mujoco

    tc = tracker_cfg.train_tracker
    env = _env(library, tracker_cfg, 1)
    env.place(0, 0, 5)
    ref = env.reference(0)
    assert not any(v[0] for v in terminations(env, env.read(), ref, tc.termination, True).values())
    d = env.datas[0]
    d.qpos[env.kin.obj_qpos] += 0.3
    mujoco.mj_kinematics(env.models[0], d)
    assert terminations(env, env.read(), ref, tc.termination, True)["object"][0]
    env.place(0, 0, 5)
    d.qpos[env.base_q + 2] -= 0.3
    mujoco.mj_kinematics(env.models[0], d)
    assert terminations(env, env.read(), ref, tc.termination, True)["anchor_height"][0]
    # an expected left-hand contact that is missing: fires after hand_contact_frames frames
    env.place(0, 0, 5)
    ref = dict(ref, contacts=np.array([[1.0, 0.0, 1.0, 1.0]]))
    fired = [terminations(env, env.read(), ref, tc.termination, True)["hand_contact"][0]
             for _ in range(tc.termination.hand_contact_frames + 1)]  # fmt: skip
    assert not any(fired[:-1]) and fired[-1]
    env.place(0, 0, 5)
    assert not any(terminations(env, env.read(), ref, tc.termination, False)["hand_contact"][0]
                   for _ in range(tc.termination.hand_contact_frames + 1))  # fmt: skip


def test_contact_guidance_off_removes_contact_terms(library, tracker_cfg):
    tc = tracker_cfg.train_tracker
    off = dataclasses.replace(tc, contact_guidance=False)
    env = _env(library, tracker_cfg, 1)
    env.place(0, 0, 5)
    s = env.read()
    on_dim = observe(env, s, tc, library.bps).shape[1]
    off_dim = observe(env, s, off, library.bps).shape[1]
    assert on_dim - off_dim == 4 * (1 + len(tc.obs.future_steps))
    assert "contact" in rewards(env, s, env.reference(0), tc.reward, True)[1]
    assert "contact" not in rewards(env, s, env.reference(0), off.reward, False)[1]


def test_distillation_label_reproduces_the_recorded_torque(library, tracker_cfg):
    """The label, as a servo target, gives the recorded controller's torque at the recorded state."""
    env = _env(library, tracker_cfg, 1)
    clip = library.sets["train"][0]
    env.place(0, 0, 7)
    label, ok = env.label()
    assert ok[0]
    target = clip.qpos[8, env.qpos_adr] + env.scale * label[0]
    q, qd = clip.qpos[7, env.qpos_adr], clip.qvel[7, env.dof_adr]
    tau = env.kp * (target - q) - env.kd * qd
    np.testing.assert_allclose(tau, clip.torque[7], atol=1e-9)
