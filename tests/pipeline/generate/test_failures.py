"""Failure reasons of a trial that ran to the end without success: an object that started off
the floor and now lies on it is dropped, whatever its height; elsewhere the predicate is false."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from pipeline.generate.trial import TrialRunner
from pipeline.sim.env import SimEnv


@pytest.fixture
def env(scenes):
    _, scene = scenes("drill_lift")
    env = SimEnv(scene)
    env.reset(None)
    return env


def _place(env, pos, quat) -> None:
    adr = env.scene.entities["drill"].free_qpos_adr
    env.data.qpos[adr : adr + 3] = pos
    env.data.qpos[adr + 3 : adr + 7] = quat
    env.data.qvel[:] = 0.0
    for _ in range(200):  # let it come to rest where it is put
        mujoco.mj_step(env.model, env.data)


def test_a_drill_on_its_side_on_the_floor_is_dropped(env):
    # lying on its side its origin stays ~11 cm up: the height rule alone called it "not there"
    side = np.array([np.cos(np.pi / 4), 0.0, np.sin(np.pi / 4), 0.0])  # tipped onto its front
    _place(env, [0.7, 0.0, 0.12], side)
    assert env.data.xpos[env.scene.entities["drill"].body_id][2] > 0.08
    assert TrialRunner._why_false(SimpleNamespace(env=env)) == "dropped"


def test_a_drill_left_on_the_table_is_not_dropped(env):
    start = env.data.qpos[env.scene.entities["drill"].free_qpos_adr :][:7].copy()
    _place(env, start[:3], start[3:7])
    assert TrialRunner._why_false(SimpleNamespace(env=env)) == "predicate_false"


def test_every_failed_motion_status_has_a_counted_reason():
    """A failed walk, reach or follow rejects its trial with a reason stats.json counts: no
    status falls through to a default (a new status must be given its reason)."""
    from pipeline.control.status import MotionStatus
    from pipeline.generate.trial import MOTION_FAILURES, REASONS

    failed = {s for s in MotionStatus if s != MotionStatus.done}
    assert set(MOTION_FAILURES) == failed
    assert set(MOTION_FAILURES.values()) <= set(REASONS)
    assert len(set(MOTION_FAILURES.values())) == len(failed)  # each tells its own story
    assert MotionStatus.done not in MOTION_FAILURES
