"""Success predicates: parsing errors, and each task's predicate true and false on
constructed states."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pipeline.errors import ConfigError
from pipeline.sim.env import SimEnv
from pipeline.task.predicates import parse
from pipeline.task.success import SuccessEvaluator
from tests.conftest import TASKS


@pytest.mark.parametrize(
    ("tree", "message"),
    [
        ({"heigth": {"body": "box"}}, "unknown predicate 'heigth'"),
        ({"height": {"body": "box", "minn": 1}}, r"height.minn: unknown parameter"),
        ({"height": {"min": 1}}, r"height.body: missing parameter"),
        ({"all": []}, "non-empty list"),
        ({"all": [{"joint": {"name": "j"}}], "any": []}, "exactly one key"),
    ],
)
def test_parse_errors_name_the_path(tree, message):
    with pytest.raises(ConfigError, match=message):
        parse(tree, "tasks/x.yaml: success.predicate")


def _place_object_at(env, name, pos):
    ent = env.scene.entities[name]
    env.data.qpos[ent.free_qpos_adr : ent.free_qpos_adr + 3] = pos
    env.data.qvel[:] = 0
    mujoco.mj_forward(env.model, env.data)


def test_box_lift_predicate(scenes):
    _, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(0)
    ev = SuccessEvaluator(scene)
    ev.reset(env.data)
    assert not ev.holds(env.data), "box resting on the table is not a success"
    palm = env.data.site_xpos[scene.robot.palm_site_ids["right"]].copy()
    top = env.data.site_xpos[mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_SITE, "table/top")]
    _place_object_at(env, "box", [palm[0] + 0.1, palm[1], top[2] + 0.3])
    assert ev.holds(env.data), "lifted box next to a hand"
    _place_object_at(env, "box", [palm[0] + 1.0, palm[1], top[2] + 0.3])
    assert not ev.holds(env.data), "lifted but no hand within 0.4 m"
    _place_object_at(env, "box", [palm[0] + 0.1, palm[1], top[2] + 0.15])
    assert not ev.holds(env.data), "box bottom only 5 cm above the top"


def test_push_button_predicate(scenes):
    _, scene = scenes("push_button")
    env = SimEnv(scene)
    env.reset(0)
    ev = SuccessEvaluator(scene)
    ev.reset(env.data)
    adr = scene.model.jnt_qposadr[mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_JOINT, "button_press")]
    assert not ev.holds(env.data)
    env.data.qpos[adr] = -0.005
    mujoco.mj_forward(env.model, env.data)
    assert not ev.holds(env.data), "40 % travel is not pressed"
    env.data.qpos[adr] = -0.011
    mujoco.mj_forward(env.model, env.data)
    assert ev.holds(env.data)


def test_ever_and_final_with_hold(scenes):
    _, scene = scenes("push_button")
    env = SimEnv(scene)
    env.reset(0)
    ev = SuccessEvaluator(scene)
    ev.hold_s = 0.1
    ev.reset(env.data)
    adr = scene.model.jnt_qposadr[mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_JOINT, "button_press")]
    for k, pressed in enumerate([True] * 3 + [False] * 2 + [True] * 8 + [False]):
        env.data.time = 0.02 * k
        env.data.qpos[adr] = -0.011 if pressed else 0.0
        mujoco.mj_forward(env.model, env.data)
        ev.update(env.data)
        if k == 2:
            assert not ev.result().ever, "held 0.04 s < hold_s"
    res = ev.result()
    assert res.ever and not res.final
    assert res.first_success_t == pytest.approx(0.02 * 10)


@pytest.mark.parametrize("task", TASKS)
def test_nominal_start_is_not_a_success(task, scenes):
    _, scene = scenes(task)
    env = SimEnv(scene)
    env.reset(0)
    ev = SuccessEvaluator(scene)
    ev.reset(env.data)
    assert not ev.update(env.data)
    assert np.isfinite(env.data.qpos).all()
