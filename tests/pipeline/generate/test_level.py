"""Levelling a held object before its release: the tilt (no turn about the vertical), the
palms turned about the object's support so that the object comes level, the source's tilt at
rest after its release, and the replay cut at a release with the levelling between."""

from __future__ import annotations

import math
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from pipeline.artifacts.episode import Stream
from pipeline.control.ik.solver import PalmTarget
from pipeline.generate.level import Leveller, release_step, rotation, support_points, tilt
from pipeline.generate.source import SourceReplay
from pipeline.generate.trial import TrialRunner
from pipeline.sim.env import SimEnv

STATE_HZ = 50.0


@pytest.fixture
def env(scenes):
    env = SimEnv(scenes("drill_lift")[1])
    env.reset(None)
    env.data.qpos[env.scene.entities["drill"].free_qpos_adr + 2] -= 0.001  # 0.5 mm into the top
    mujoco.mj_forward(env.model, env.data)
    return env


def _quat(axis, deg) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, np.asarray(axis, float), math.radians(deg))
    return q


def _pose(env, rot: np.ndarray, about: np.ndarray) -> None:
    """The drill turned by ``rot`` about the world point ``about`` from where it stands now."""
    adr = env.scene.entities["drill"].free_qpos_adr
    q = env.data.qpos
    q[adr : adr + 3] = about + rot @ (q[adr : adr + 3] - about)
    turned, r = np.zeros(4), np.zeros(4)
    mujoco.mju_mat2Quat(r, rot.ravel())
    mujoco.mju_mulQuat(turned, r, q[adr + 3 : adr + 7].copy())
    q[adr + 3 : adr + 7] = turned
    mujoco.mj_forward(env.model, env.data)


def _back_edge(env) -> tuple[np.ndarray, np.ndarray]:
    """A point on the drill battery's back bottom edge and the edge's direction (world)."""
    body = env.scene.entities["drill"].body_id
    rot, pos = env.data.xmat[body].reshape(3, 3), env.data.xpos[body]
    return pos + rot @ np.array([-0.05, 0.0, -0.12]), rot[:, 1]


def test_tilt_leaves_the_turn_about_the_vertical_out():
    yaw = rotation(np.array([0.0, 0.0, 0.7]))
    assert np.allclose(tilt(yaw, np.array([0.0, 0.0, 1.0])), 0.0)
    tilted = rotation(np.array([0.0, 0.0, 0.7])) @ rotation(np.array([0.15, -0.05, 0.0]))
    err = tilt(tilted, np.array([0.0, 0.0, 1.0]))
    assert abs(err[2]) < 1e-12  # horizontal: no yaw
    assert np.allclose(rotation(err) @ tilted @ np.array([0.0, 0.0, 1.0]), [0.0, 0.0, 1.0])
    # a source that left its object 3 deg off: that tilt is the goal, not the world vertical
    source_up = rotation(np.array([0.05, 0.0, 0.0])).T @ np.array([0.0, 0.0, 1.0])
    assert np.allclose(tilt(rotation(np.array([0.05, 0.0, 0.0])), source_up), 0.0)


def test_release_is_the_first_step_a_grasp_turns_off():
    signals = [[0.0, 1.0]] * 5 + [[0.0, 0.0]] * 3
    assert release_step(lambda k: signals[k], 8, np.array([0.0, 1.0])) == 5
    assert release_step(lambda k: signals[k], 8, np.array([0.0, 0.0])) == 5  # on since step 0
    assert release_step(lambda k: signals[k + 5], 3, np.array([0.0, 1.0])) == 0  # at the start
    assert release_step(lambda k: [1.0, 1.0], 4, np.array([0.0, 0.0])) is None  # a grasp


def test_palms_turn_the_object_level_about_its_support(env):
    edge, axis = _back_edge(env)
    _pose(env, rotation(axis * math.radians(-8.0)), edge)  # onto its back edge, 8 deg
    up = np.array([0.0, 0.0, 1.0])
    palm = PalmTarget("right_palm", edge + np.array([0.05, 0.0, 0.25]), np.eye(3))
    other = PalmTarget("left_palm", np.array([0.3, 0.3, 1.0]), np.eye(3))
    lv = Leveller(env, "drill", up, [palm, other], {"right"}, gain=1.0, max_angle=math.radians(20.0))
    assert math.degrees(np.linalg.norm(lv.error())) == pytest.approx(8.0, abs=0.1)
    pivot = np.mean(support_points(env, "drill"), axis=0)
    assert np.linalg.norm(np.cross(pivot - edge, axis)) < 0.005  # it stands on that edge

    right, left = lv(0)
    assert left is other  # the palm that does not hold it stays
    assert math.degrees(lv.turned) == pytest.approx(8.0, abs=0.1)
    assert np.allclose(lv(0)[0].pos, right.pos)  # asked twice in one step (escalation): turned once
    assert math.degrees(lv.turned) == pytest.approx(8.0, abs=0.1)
    assert np.allclose(right.pos, lv.rot @ palm.pos + lv.shift) and np.allclose(right.rot, lv.rot)
    # the same rigid motion puts the drill (held rigidly by that palm) level
    _pose(env, lv.rot, pivot)
    assert np.linalg.norm(tilt(env.data.xmat[env.scene.entities["drill"].body_id].reshape(3, 3), up)) < 1e-3
    # later targets (the release, the retreat) move as the hold did, without swinging out
    assert np.allclose(lv.apply([palm])[0].pos, right.pos)
    retreat = PalmTarget("right_palm", palm.pos + [0.0, 0.0, 0.15], np.eye(3))
    assert np.allclose(lv.apply([retreat])[0].pos - retreat.pos, right.pos - palm.pos)


def test_a_turn_is_bounded_and_needs_a_support(env):
    edge, axis = _back_edge(env)
    _pose(env, rotation(axis * math.radians(-8.0)), edge)
    palm = PalmTarget("right_palm", edge + np.array([0.05, 0.0, 0.25]), None)
    lv = Leveller(env, "drill", np.array([0.0, 0.0, 1.0]), [palm], {"right"}, 1.0, math.radians(2.0))
    lv(0)
    assert math.degrees(lv.turned) == pytest.approx(2.0)
    # swinging: held, not turned (its tilt now says nothing of how it will rest)
    swinging = Leveller(env, "drill", np.array([0.0, 0.0, 1.0]), [palm], {"right"}, 1.0, math.radians(20.0))
    env.data.qvel[env.scene.entities["drill"].free_dof_adr + 3] = 1.0
    mujoco.mj_forward(env.model, env.data)
    assert not swinging.still()
    assert np.allclose(swinging(0)[0].pos, palm.pos) and swinging.turned == 0.0
    env.data.qvel[:] = 0.0
    _pose(env, np.eye(3), edge)
    env.data.qpos[env.scene.entities["drill"].free_qpos_adr + 2] += 0.2  # lifted off the table
    mujoco.mj_forward(env.model, env.data)
    lifted = Leveller(env, "drill", np.array([0.0, 0.0, 1.0]), [palm], {"right"}, 1.0, math.radians(20.0))
    assert not support_points(env, "drill")
    assert np.allclose(lifted(0)[0].pos, palm.pos) and lifted.turned == 0.0


def test_rest_tilt_is_where_the_source_left_the_object_standing(env):
    adr = env.scene.entities["drill"].free_qpos_adr
    base = env.data.qpos.copy()
    held, rocking, flat = _quat([1, 0, 0], 3.0), [_quat([1, 0, 0], a) for a in (2.0, -2.0)], _quat([1, 0, 0], 0.5)
    frames = [held] * 10 + [rocking[(k // 5) % 2] for k in range(40)] + [flat] * 30
    qpos = np.tile(base, (len(frames), 1))
    qpos[:, adr + 3 : adr + 7] = frames
    t = np.arange(len(frames)) / STATE_HZ
    action = Stream(t, np.zeros((len(t), 23)), [str(i) for i in range(23)])
    states = Stream(t, qpos, [str(i) for i in range(qpos.shape[1])])
    source = SourceReplay(env, action, states, STATE_HZ, [0.3, 0.15, 0.5])
    # from the release (frame 10) on: rocking back and forth (with a 0.2 s period, which the
    # ends of a 0.2 s window alone would call still) is not rest; the last 0.5 deg is
    want = np.zeros(9)
    mujoco.mju_quat2Mat(want, flat)
    assert np.allclose(source.rest_up("drill", 10 / STATE_HZ), want.reshape(3, 3)[2])


def test_replay_is_cut_at_the_release_and_levelled_between(env):
    calls = []
    grasps = [[0.0, 1.0]] * 6 + [[0.0, 0.0]] * 4

    def follow(targets, grasp, steps, hz, noise=None):
        calls.append(("follow", [targets(k)[0].pos[0] for k in range(steps)], [grasp(k)[1] for k in range(steps)]))
        return SimpleNamespace(ok=True, status="done", details={})

    controller = SimpleNamespace(follow=follow, action=SimpleNamespace(grasp=np.zeros(2)))
    gen = SimpleNamespace(level_release=SimpleNamespace(max_s=1.0))
    fake = SimpleNamespace(controller=controller, env=env, gen=gen, _levelled=None)

    def level(hold, t_release, names, result, noise):
        calls.append(("level", hold[0].pos[0], t_release))
        fake._levelled = SimpleNamespace(apply=lambda ts: [PalmTarget(t.site, t.pos + 100.0, t.rot) for t in ts])
        return True

    fake._level = level
    result = SimpleNamespace(skills=[])
    targets = lambda k: [PalmTarget("right_palm", np.array([float(k), 0.0, 0.0]))]  # noqa: E731
    ok = TrialRunner._replay(fake, targets, lambda k: np.asarray(grasps[k]), 10, lambda k: 10.0 + k, ["place"], result)
    assert ok
    assert calls[0] == ("follow", [0.0, 1.0, 2.0, 3.0, 4.0, 5.0], [1.0] * 6)  # held up to the release
    assert calls[1] == ("level", 5.0, 16.0)  # the last held targets; the release's source time
    assert calls[2] == ("follow", [106.0, 107.0, 108.0, 109.0], [0.0] * 4)  # released where levelled
    assert [s["skills"] for s in result.skills] == [["place"], ["place", "release"]]
    # no levelling configured: one follow, as replayed
    calls.clear()
    fake.gen.level_release.max_s, fake._levelled = 0.0, None
    TrialRunner._replay(fake, targets, lambda k: np.asarray(grasps[k]), 10, lambda k: 10.0 + k, ["place"], result)
    assert [c[0] for c in calls] == ["follow"]
