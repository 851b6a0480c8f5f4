"""The lower-body controller in physics: a short walk, standing, a squat, fall detection."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline.config.compose import compose
from pipeline.config.validate import validate
from pipeline.errors import ConfigError
from pipeline.robot.action import UPPER_BODY_JOINTS
from tests.conftest import load_config

WALK_HEIGHT = 0.75


@pytest.fixture(scope="module")
def setup():
    from pipeline.control.locomotion import LocomotionController
    from pipeline.sim.env import SimEnv
    from pipeline.sim.scene import build_scene

    cfg = load_config("task=box_lift", "profile=smoke")
    task = dataclasses.replace(cfg.task, name="floor", fixtures=[], objects=[], skills=[])
    scene = build_scene(cfg.robot, task, cfg.sim)
    env = SimEnv(scene)
    ctl = LocomotionController(scene, cfg.control.locomotion, cfg.robot)
    upper = np.array([cfg.robot.home.get(j, 0.0) for j in UPPER_BODY_JOINTS])
    return cfg, env, ctl, upper


def _run(setup, seconds: float, command, push=None) -> None:
    """Run the controller; ``command(t)`` gives the 4-D command, ``push(t)`` a pelvis force."""
    cfg, env, ctl, upper = setup
    r = env.scene.robot
    n_sub = round(cfg.sim.physics_hz * ctl.dt)
    ctrl = np.zeros(env.model.nu)
    while env.time < seconds:
        env.data.xfrc_applied[r.base_body, :3] = 0.0 if push is None else push(env.time)
        ctrl[r.motor_ids] = ctl.step(env, np.asarray(command(env.time), dtype=float), upper)
        env.step(ctrl, n=n_sub)
    env.data.xfrc_applied[r.base_body] = 0.0


def _reset(setup):
    _, env, ctl, _ = setup
    env.reset(None)
    ctl.reset(env)
    return env, ctl


def test_config_validates_and_rejects_unknown_keys():
    cfg = validate(compose(["task=box_lift"]), "conf/")
    loco = cfg.control.locomotion
    assert loco.gait.single_support_s > 0 and loco.solver.contact.mu > 0
    assert loco.fall.min_pelvis_height == pytest.approx(0.3)
    with pytest.raises(ConfigError, match="bogus"):
        validate(compose(["task=box_lift", "+control.locomotion.gait.bogus=1"]), "conf/")


def test_short_walk_moves_forward_and_stops(setup):
    env, ctl = _reset(setup)
    x0 = float(env.data.qpos[0])
    _run(setup, 4.0, lambda t: (0.25, 0.0, 0.0, WALK_HEIGHT) if t < 1.5 else (0.0, 0.0, 0.0, WALK_HEIGHT))
    assert not ctl.status.fell, ctl.status.fall_reason
    assert ctl.status.mode == "standing"  # the stop completed
    assert float(env.data.qpos[0]) - x0 > 0.2
    assert abs(float(env.data.qpos[1])) < 0.05


def test_stand_holds(setup):
    env, ctl = _reset(setup)
    xy0 = env.data.qpos[:2].copy()
    _run(setup, 2.0, lambda t: (0.0, 0.0, 0.0, WALK_HEIGHT))
    assert not ctl.status.fell and ctl.status.mode == "standing"
    assert np.linalg.norm(env.data.qpos[:2] - xy0) < 0.05
    assert float(env.data.qpos[2]) == pytest.approx(WALK_HEIGHT, abs=0.02)


def test_squat_lowers_the_pelvis(setup):
    env, ctl = _reset(setup)
    _run(setup, 2.5, lambda t: (0.0, 0.0, 0.0, 0.55))
    assert not ctl.status.fell
    assert float(env.data.qpos[2]) < 0.58


def test_deep_squat_survives_a_waist_step_on_the_way_up(setup):
    """Down to the range's low end with the waist pitched 0.52 rad, then the waist target
    jumps to 0 at the bottom and the pelvis goes back up (the rise tipped the robot backward
    from 0.45 m before the hip hinge and the upper-body slew limit)."""
    cfg, _, _, upper = setup
    env, ctl = _reset(setup)
    stand = cfg.control.locomotion.stand
    low = stand.pelvis_height_range[0]
    r = env.scene.robot
    n_sub = round(cfg.sim.physics_hz * ctl.dt)
    ctrl = np.zeros(env.model.nu)
    waist = UPPER_BODY_JOINTS.index("waist_pitch_joint")
    bottom = {}
    while env.time < 7.5:
        down = env.time < 4.0
        targets = upper.copy()
        targets[waist] = 0.52 if down else 0.0
        ctrl[r.motor_ids] = ctl.step(env, np.array([0.0, 0.0, 0.0, low if down else WALK_HEIGHT]), targets)
        env.step(ctrl, n=n_sub)
        if down:
            R = ctl.robot.get_T_world_frame("pelvis")[:3, :3]
            bottom = {"z": float(env.data.qpos[2]), "pitch": float(np.arctan2(-R[2, 0], R[0, 0]))}
    assert not ctl.status.fell, ctl.status.fall_reason
    assert bottom["z"] == pytest.approx(low, abs=0.02)
    # the hinge pitches the pelvis forward at the bottom, as commanded
    assert bottom["pitch"] == pytest.approx(stand.hip_hinge.pitch(low), abs=0.05)
    assert float(env.data.qpos[2]) == pytest.approx(WALK_HEIGHT, abs=0.02)


def test_upper_body_targets_are_slew_limited(setup):
    cfg, _, _, upper = setup
    _, ctl = _reset(setup)
    waist = UPPER_BODY_JOINTS.index("waist_pitch_joint")
    targets = upper.copy()
    targets[waist] = 0.5
    step = cfg.control.locomotion.stand.upper_body_rate * ctl.dt * ctl.every
    start = ctl._upper[waist]
    out = ctl._slew_upper_body(targets)
    assert out[waist] == pytest.approx(start + step)
    for _ in range(1000):
        out = ctl._slew_upper_body(targets)
    assert np.allclose(out, targets)  # the target is reached, not just approached


def test_fall_is_detected_and_reported(setup):
    env, ctl = _reset(setup)
    _run(setup, 2.0, lambda t: (0.0, 0.0, 0.0, WALK_HEIGHT), push=lambda t: (0.0, 800.0, 0.0))
    st = ctl.status
    assert st.fell and st.mode == "fallen"
    assert st.fall_reason and ("floor" in st.fall_reason or "pelvis" in st.fall_reason)
    assert st.fell_at is not None and st.fell_at < 2.0
    assert not np.any(ctl.step(env, np.zeros(4), setup[3]))  # limp once fallen


def test_footstep_shift_moves_the_planned_footsteps(setup):
    """Regression: a slice of placo's Supports is a copy, so the push-recovery shift was lost."""
    from pipeline.control.locomotion.gait import _shift_future_footsteps

    _, _, ctl, _ = setup
    gait = ctl.gait
    left, right = np.eye(4), np.eye(4)
    left[1, 3], right[1, 3] = 0.12, -0.12
    gait.start(0.0, left, right, np.array([0.0, 0.0, 0.66]), np.array([0.1, 0.0, 0.0]))
    t = 0.5  # single support after the start
    assert gait.wpg.can_replan_supports(gait.trajectory, t)
    supports = gait.wpg.replan_supports(gait.footsteps, gait.trajectory, t, 0.0)
    before = [f.frame[:2, 3].copy() for f in supports[1].footsteps]
    _shift_future_footsteps(supports, np.array([0.0, -0.05]))
    after = [f.frame[:2, 3] for f in supports[1].footsteps]
    moved = [not np.allclose(a, b) for a, b in zip(after, before, strict=True)]
    assert any(moved) and not all(moved)  # the landing foot moves, the stance foot stays
    gait.trajectory = None


def test_push_correction_anchors_the_walk_on_the_corrected_footsteps(setup):
    """After a footstep correction the push logic and the CoM plan return to the plan from
    before it moved by the correction, not to placo's replan from its unpushed CoM."""
    _, _, ctl, _ = setup
    gait = ctl.gait
    left, right = np.eye(4), np.eye(4)
    left[1, 3], right[1, 3] = 0.12, -0.12
    gait.start(0.0, left, right, np.array([0.0, 0.0, 0.66]), np.array([0.1, 0.0, 0.0]))
    before = gait.trajectory
    t, offset = 0.5, np.array([0.0, -0.05])
    com = np.asarray(before.get_p_world_CoM(t))[:2]
    assert gait.update(t, offset, (com, np.asarray(before.get_v_world_CoM(t))[:2]))
    anchor, shift = gait.anchor
    assert anchor is before and np.allclose(shift, offset)
    s = t + 2 * gait.step_period
    w = gait.omega
    assert np.allclose(gait.anchored_dcm(t)(s), np.asarray(before.get_p_world_DCM(s, w)) + offset)
    # placo's own replan lags the corrected walk there (the reason for the anchor)
    assert np.linalg.norm(np.asarray(gait.trajectory.get_p_world_DCM(s, w)) - gait.anchored_dcm(t)(s)) > 0.005
    gait.trajectory = None


def test_torques_are_held_between_solves(setup):
    env, ctl = _reset(setup)
    assert ctl.every == round(1.0 / (ctl.dt * setup[0].control.locomotion.solve_hz))
    cmd = np.array([0.0, 0.0, 0.0, WALK_HEIGHT])
    taus = [ctl.step(env, cmd, setup[3]) for _ in range(2 * ctl.every)]
    for k in range(1, ctl.every):
        assert np.array_equal(taus[k], taus[0])


def test_side_push_while_walking_adapts_the_footsteps(setup):
    _, ctl = _reset(setup)

    def push(t):
        return (0.0, 40.0, 0.0) if 1.5 <= t < 1.7 else (0.0, 0.0, 0.0)

    _run(setup, 3.0, lambda t: (0.25, 0.0, 0.0, WALK_HEIGHT), push=push)
    assert ctl.status.push_adaptations > 0


def test_side_push_while_walking_is_recovered(setup):
    """A 40 N, 0.2 s side push in single support (the benchmark's push_walk push): the footsteps
    move with the DCM error, the CoM is replanned from the measured state, and the walk goes on
    and stops standing. Without the measured-state replan (placo replans from its planned CoM)
    the robot falls within about a second of this push. The corrections are walked back over
    the following steps: the robot ends on its line (it stopped 10 cm beside it without that)."""
    env, ctl = _reset(setup)
    y0 = float(env.data.qpos[1])

    def push(t):
        return (-3.0, -40.0, 0.0) if 2.2 <= t < 2.4 else (0.0, 0.0, 0.0)

    _run(setup, 6.5, lambda t: (0.25, 0.0, 0.0, WALK_HEIGHT) if t < 4.5 else (0.0, 0.0, 0.0, WALK_HEIGHT), push=push)
    st = ctl.status
    assert not st.fell, st.fall_reason
    assert st.push_adaptations > 0
    assert st.mode == "standing"
    assert float(env.data.qpos[2]) > 0.7
    assert abs(float(env.data.qpos[1]) - y0) < 0.04


def test_sole_corner_frames_are_the_contact_rectangle(setup):
    from pipeline.control.locomotion.wbc import corner_frames

    cfg, _, ctl, _ = setup
    _reset(setup)
    c = cfg.control.locomotion.solver.contact
    r = ctl.robot
    for side in ("left", "right"):
        T = r.get_T_world_frame(f"{side}_foot")
        local = [np.linalg.inv(T) @ r.get_T_world_frame(name)[:, 3] for name in corner_frames(side)]
        assert sorted((round(p[0], 6), round(p[1], 6), round(p[2], 6)) for p in local) == sorted(
            (round(sx * c.length / 2, 6), round(sy * c.width / 2, 6), 0.0) for sx in (1, -1) for sy in (1, -1)
        )


def test_single_support_yaw_moment_stays_in_the_sole_wrench_cone(setup):
    """A stance sole can hold a yaw moment only up to mu (length + width) / 2 times its load
    (less with tangential force or an off-centre CoP); placo's planar contact had no bound and
    the QP asked for more, so the sole spun (docs/control.md). Asked to turn the pelvis hard on
    one foot, the QP's stance wrench stays within the bound."""
    cfg = setup[0]
    env, ctl = _reset(setup)
    c = cfg.control.locomotion.solver.contact
    ctl.step(env, np.array([0.0, 0.0, 0.0, WALK_HEIGHT]), setup[3])
    wbc, stand = ctl.wbc, ctl._stand
    wbc.set_feet(stand.feet, stand.feet_vel, {"left": True, "right": False})
    wbc.set_pelvis(stand.yaw + 0.5, WALK_HEIGHT)
    _, ok = wbc.solve()
    assert ok
    w = wbc.contact_wrench("left")
    assert w[2] > 100.0 and not np.any(wbc.contact_wrench("right"))
    assert abs(w[5]) <= c.mu * (c.length + c.width) / 2 * w[2] + 1e-6
    wbc.set_pelvis(stand.yaw, WALK_HEIGHT)


def test_stance_feet_are_held_where_they_landed(setup):
    """While walking, a foot that landed off its footstep (beyond gait.stance_feet_measured_from)
    is targeted where it is (measured xy and yaw, at rest), not where the plan put it; one that
    landed on it stays on the plan."""
    _, ctl = _reset(setup)
    _run(setup, 1.5, lambda t: (0.25, 0.0, 0.0, WALK_HEIGHT))
    assert ctl.status.walking
    plan = ctl.gait.sample(ctl._t)
    limits = list(ctl.cfg.gait.stance_feet_measured_from)
    try:
        for lim, held in (([0.0, 0.0], True), ([1.0, 90.0], False)):  # every landing is off / on
            ctl.cfg.gait.stance_feet_measured_from = lim
            ctl._held.clear()
            ref = ctl._feet_from_contact(plan)
            stance = [s for s in ("left", "right") if ref.support[s]]
            assert stance
            for side in stance:
                T = ctl.robot.get_T_world_frame(f"{side}_foot")
                want = T[:2, 3] if held else plan.feet[side][:2, 3]
                assert np.allclose(ref.feet[side][:2, 3], want, atol=1e-9)
                if held:
                    assert np.allclose(ref.feet_vel[side], 0.0)
    finally:
        ctl.cfg.gait.stance_feet_measured_from = limits
