"""A skill's stance and what follows the last skill: the stance walk's tighter tolerance, the
stance where the source stopped walking when its segment starts mid-walk, and the source's
palm motion after the last skill (a retreat) as displacements in the object's frame."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from pipeline.artifacts.episode import Stream
from pipeline.control.facade.config import WalkToConfig
from pipeline.generate.adapt import SkillPlan
from pipeline.generate.source import SourceReplay
from pipeline.generate.trial import TrialRunner
from pipeline.sim.env import SimEnv
from pipeline.spatial import yaw_quat

STATE_HZ = 50.0


@pytest.fixture(scope="module")
def env(scenes):
    return SimEnv(scenes("box_table_to_shelf")[1])


def _source(env, qpos: np.ndarray, action: np.ndarray) -> SourceReplay:
    t_q = np.arange(len(qpos)) / STATE_HZ
    t_a = np.arange(len(action)) / 25.0
    states = Stream(t_q, qpos, [str(i) for i in range(qpos.shape[1])])
    return SourceReplay(env, Stream(t_a, action, [str(i) for i in range(23)]), states, STATE_HZ, [0.3, 0.15, 0.5])


def _plan(frames, n) -> SkillPlan:
    poses = np.zeros((n, 7))
    poses[:, 0] = np.arange(n)  # frame index, to see where the replay starts
    poses[:, 3] = 1.0
    return SkillPlan(
        "place", "shelf", ["right_palm"], np.zeros(3), {"right_palm": poses}, frames, {"right_palm": poses}
    )


def _source_states(env, n: int) -> np.ndarray:
    env.reset(None)
    return np.tile(env.data.qpos.copy(), (n, 1))


def test_stance_walk_is_tighter_and_only_for_that_walk():
    walk_to = WalkToConfig(1.0, 1.5, [0.3, 0.15, 0.5], 0.05, 0.05, 5.0, 0.5, 0.75)
    seen = []
    controller = SimpleNamespace(cfg=SimpleNamespace(facade=SimpleNamespace(walk_to=walk_to)))
    controller.walk_to = lambda *goal, timeout_s, **options: seen.append(options)
    fake = SimpleNamespace(controller=controller, gen=SimpleNamespace(
        walk_timeout_s=30.0, stance_tolerance=SimpleNamespace(position=0.03, yaw_deg=3.0)))  # fmt: skip
    TrialRunner._walk(fake, (1.0, 0.0, 0.0), [0.2, 0.1, 0.3], stance=True)
    TrialRunner._walk(fake, (1.0, 0.0, 0.0), None)
    assert seen[0] == {"max_speed": [0.2, 0.1, 0.3], "tolerance": 0.03, "yaw_tolerance_deg": 3.0}
    assert seen[1] == {}, "a detour waypoint keeps the facade's"


def test_stance_is_where_the_source_stopped_walking(env):
    """The segment starts at state frame 100 while the source walks (action samples up to 75,
    state frame 150): the stance is the pelvis at frame 150 in the shelf's frame, the replay
    starts there (its first pose is frame 50 of the segment)."""
    n = 300
    qpos = _source_states(env, n)
    a = env.scene.robot.base_qpos_adr
    qpos[150:, a : a + 2] += [0.2, -0.1]
    qpos[150:, a + 3 : a + 7] = yaw_quat(-math.pi / 2)
    action = np.zeros((150, 23))
    action[20:76, 17] = 0.2  # walking until t = 3.0 s (state frame 150)
    plan = _source(env, qpos, action).after_walk(_plan((100, 250), 151))
    assert plan.frames == (150, 250) and plan.poses["right_palm"][0, 0] == 50.0
    assert len(plan.poses["right_palm"]) == 101 and len(plan.measured["right_palm"]) == 101
    body = mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_BODY, "shelf")
    mujoco.mj_kinematics(env.model, env.data)
    p, r = env.data.xpos[body], env.data.xmat[body].reshape(3, 3)
    yaw = math.atan2(r[1, 0], r[0, 0])
    d = qpos[150, a : a + 2] - p[:2]
    c, s = math.cos(yaw), math.sin(yaw)
    want = [c * d[0] + s * d[1], -s * d[0] + c * d[1], (-math.pi / 2 - yaw + math.pi) % (2 * math.pi) - math.pi]
    assert plan.stance == pytest.approx(want, abs=1e-6)
    action[:] = 0.0  # the source stood still in the segment: the plan is unchanged
    same = _source(env, qpos, action).after_walk(_plan((100, 250), 151))
    assert same.frames == (100, 250) and same.stance == pytest.approx(np.zeros(3))


def test_tail_is_the_source_palm_motion_after_the_last_skill(env):
    """After the segment's end (frame 100) the source moves the robot 10 cm up in 1 s, then
    stands: the tail is that motion in the shelf's frame, cut where it stopped."""
    n = 300
    qpos = _source_states(env, n)
    a = env.scene.robot.base_qpos_adr
    rise = np.clip((np.arange(n) - 100) / STATE_HZ, 0.0, 1.0) * 0.1
    qpos[:, a + 2] += rise
    tail = _source(env, qpos, np.zeros((150, 23))).tail(dataclasses.replace(_plan((0, 100), 101)))["right_palm"]
    body = mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_BODY, "shelf")
    r = env.data.xmat[body].reshape(3, 3)
    assert len(tail) == pytest.approx(STATE_HZ + 1, abs=1), "up to the last frame it moved"
    assert (r @ tail[-1]) == pytest.approx([0.0, 0.0, 0.1], abs=1e-6)
    assert tail[0] == pytest.approx(np.zeros(3))
    qpos[:, a + 2] -= rise  # nothing moved after the skill: no tail
    assert _source(env, qpos, np.zeros((150, 23))).tail(_plan((0, 100), 101)) == {}
