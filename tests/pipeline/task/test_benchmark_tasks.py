"""Every task in tasks/: static checks, randomized resets that settle, and the success
predicate on the task's own constructed example states."""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
import pytest

from pipeline.control.pd import JointPD
from pipeline.control.stand import run_stand
from pipeline.errors import ConfigError
from pipeline.sim.env import SimEnv
from pipeline.sim.layout import sample_layout
from pipeline.spatial import rotate_z
from pipeline.task.examples import apply_example
from pipeline.task.predicates import check_task
from pipeline.task.success import SuccessEvaluator
from tests.conftest import TASKS

SEEDS = [None, 0, 1]
SETTLE_S = 0.5
MAX_SHIFT_M = 0.005  # an object resting at its start pose moves less than this
MAX_TILT_DEG = 2.0


def _entity(task, name):
    return next(e for e in [*task.fixtures, *task.objects] if e.name == name)


def _within(value: float, bounds, what: str) -> None:
    lo, hi = bounds
    assert lo - 1e-9 <= value <= hi + 1e-9, f"{what}: {value:.4f} outside [{lo}, {hi}]"


@pytest.mark.parametrize("task", TASKS)
def test_task_is_consistent_and_has_examples(task, scenes):
    _, scene = scenes(task)
    t = scene.task
    check_task(t, f"tasks/{task}.yaml")  # predicate names, skills' objects and order, examples
    outcomes = [ex.success for ex in t.examples]
    assert outcomes.count(True) >= 1 and outcomes.count(False) >= 2, "need >= 1 true, >= 2 false"
    names = [ex.name for ex in t.examples]
    assert len(set(names)) == len(names), "example names must be unique"
    assert t.skills, "a task declares at least one skill"


@pytest.mark.parametrize("task", TASKS)
def test_examples_evaluate_as_declared(task, scenes):
    _, scene = scenes(task)
    env = SimEnv(scene)
    ev = SuccessEvaluator(scene)
    wrong = []
    for ex in scene.task.examples:
        env.reset(None)
        ev.reset(env.data)
        apply_example(env, ex)
        assert np.isfinite(env.data.qpos).all()
        if ev.holds(env.data) != ex.success:
            wrong.append(f"{ex.name} (expected {ex.success})")
    assert not wrong, f"predicate disagrees on: {', '.join(wrong)}"


def _check_layout_ranges(task, layout) -> None:
    """Each entity's sampled offset from its (sampled) reference lies in its declared ranges."""
    nominal = sample_layout(task, None)
    for name, pose in layout.items():
        ent = _entity(task, name)
        ref = ent.placement.relative_to
        base = np.zeros(3)
        if ref is not None:
            owner, site = ref.split("/")
            local = next(s.pos for s in _entity(task, owner).sites if s.name == site)
            base = layout[owner].pos + rotate_z(np.asarray(local, float), layout[owner].yaw)
        d = pose.pos - base - np.asarray(ent.placement.pos, float)
        for k, axis in enumerate("xyz"):
            _within(d[k], getattr(ent.randomize, axis), f"{name}.{axis}")
        _within(math.degrees(pose.yaw - nominal[name].yaw), ent.randomize.yaw_deg, f"{name}.yaw")


def _contacts(env) -> list[tuple[int, int, float]]:
    d = env.data
    return [(int(d.contact[i].geom1), int(d.contact[i].geom2), float(d.contact[i].dist)) for i in range(d.ncon)]


def _robot_touches_non_floor(env) -> list[str]:
    m = env.model
    robot = set(env.scene.robot.body_ids.tolist())
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    hits = []
    for g1, g2, _ in _contacts(env):
        in_robot = [m.geom_bodyid[g] in robot for g in (g1, g2)]
        if sum(in_robot) == 1 and floor not in (g1, g2):
            hits.append(m.geom(g2 if in_robot[0] else g1).name)
    return hits


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("task", TASKS)
def test_reset_in_ranges_and_objects_rest(task, seed, scenes):
    cfg, scene = scenes(task)
    t = scene.task
    env = SimEnv(scene)
    info = env.reset(seed)
    again = sample_layout(t, None if seed is None else np.random.default_rng(seed))
    assert all(np.array_equal(again[k].pos, v.pos) for k, v in info.layout.items()), "deterministic"
    if seed is not None:
        _check_layout_ranges(t, info.layout)
        d = info.robot_pose.pos[:2] - np.asarray(t.robot.pos, float)
        _within(d[0], t.robot.randomize.x, "robot.x")
        _within(d[1], t.robot.randomize.y, "robot.y")
    assert not _robot_touches_non_floor(env), f"robot starts touching {_robot_touches_non_floor(env)}"
    deep = [(env.model.geom(a).name, env.model.geom(b).name) for a, b, dist in _contacts(env) if dist < -0.003]
    assert not deep, f"deep initial contacts {deep}"

    objects = [scene.entities[o.name].body_id for o in t.objects]
    start_pos = env.data.xpos[objects].copy()
    start_z = env.data.xmat[objects].reshape(-1, 3, 3)[:, :, 2].copy()
    touched: set[str] = set()
    pd = JointPD(scene, cfg.robot.stand_gains)
    result = run_stand(env, pd, SETTLE_S, 0.6, 15.0, on_state=lambda e: touched.update(_robot_touches_non_floor(e)))
    assert np.isfinite(env.data.qpos).all() and np.isfinite(env.data.qvel).all()
    assert result.stood, result
    assert not touched, f"the standing robot touches {sorted(touched)}"
    shift = np.linalg.norm(env.data.xpos[objects] - start_pos, axis=1)
    z_axes = env.data.xmat[objects].reshape(-1, 3, 3)[:, :, 2]
    tilt = np.degrees(np.arccos(np.clip(np.sum(z_axes * start_z, axis=1), -1.0, 1.0)))
    for o, s, a in zip(t.objects, shift, tilt, strict=True):
        assert s < MAX_SHIFT_M, f"{o.name} moved {s * 100:.1f} cm while resting"
        assert a < MAX_TILT_DEG, f"{o.name} tilted {a:.1f} deg while resting"


def test_check_task_names_geoms_and_examples(scenes):
    base = scenes("box_lift")[1].task
    task = copy.deepcopy(base)
    task.success.predicate = {"contact": {"a": "box", "b": "table/lid"}}
    with pytest.raises(ConfigError, match="unknown entity, body or geom 'table/lid'"):
        check_task(task, "tasks/box_lift.yaml")
    task = copy.deepcopy(base)
    task.success.predicate = {"contact": {"a": "box", "b": "table/top"}}  # a geom: fine
    check_task(task, "tasks/box_lift.yaml")
    task.examples[0].objects["table"] = task.examples[0].objects["box"]
    with pytest.raises(ConfigError, match="unknown object 'table'"):
        check_task(task, "tasks/box_lift.yaml")
    task = copy.deepcopy(base)
    task.examples[0].joints["lid_hinge"] = 0.1
    with pytest.raises(ConfigError, match="unknown task joint 'lid_hinge'"):
        check_task(task, "tasks/box_lift.yaml")


def test_robot_start_joints_replace_home(scenes):
    _, scene = scenes("box_table_to_shelf")
    env = SimEnv(scene)
    env.reset(None)
    r = scene.robot
    for name, value in scene.task.robot.joints.items():
        assert env.data.qpos[r.qpos_adr[r.joint_names.index(name)]] == pytest.approx(value)
