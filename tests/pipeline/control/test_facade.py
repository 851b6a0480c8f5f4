"""The controller facade in physics: stand, reach, unreachable targets, falls; the sphere-model
judgement of follow's IK solutions."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline.control.collision import checker_for_scene
from pipeline.control.facade.config import ControllerConfig
from pipeline.control.facade.controller import WholeBodyController
from pipeline.control.ik.solver import IKResult, PalmTarget
from pipeline.control.status import DONE, FELL, UNREACHABLE
from pipeline.sim.env import SimEnv


@pytest.fixture
def controller(scenes):
    cfg, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(None)
    return WholeBodyController(env, ControllerConfig.of(cfg))


def _palm(c, side="right"):
    return c.env.data.site_xpos[c.scene.robot.palm_site_ids[side]].copy()


def test_stand_holds(controller):
    result = controller.stand(1.0)
    assert result.status == DONE, result
    assert controller.env.data.qpos[controller.scene.robot.base_qpos_adr + 2] > 0.7


def test_reach_in_physics(controller):
    target = _palm(controller) + [0.1, -0.05, 0.15]
    result = controller.reach([PalmTarget("right_palm", target)])
    assert result.status == DONE, result
    assert result.details["palm_errors"]["right_palm"] < controller.cfg.facade.reach.tolerance
    assert np.linalg.norm(_palm(controller) - target) < controller.cfg.facade.reach.tolerance


def test_unreachable_target_is_reported_without_moving(controller):
    before = controller.env.data.qpos.copy()
    result = controller.reach([PalmTarget("left_palm", _palm(controller, "left") + [2.0, 0, 0])])
    assert result.status == UNREACHABLE and result.reason.startswith("unreachable")
    assert np.array_equal(before, controller.env.data.qpos)


def test_fall_is_detected_and_reported(controller):
    pelvis = controller.scene.robot.base_body
    # Backward: nothing stands behind the robot, so it falls rather than hitting a fixture.
    controller.on_tick.append(lambda env: env.data.xfrc_applied.__setitem__((pelvis, 0), -600.0))
    result = controller.stand(3.0)
    assert result.status == FELL, result
    assert result.reason


def test_squat_reaches_the_lowest_height_and_rises(controller):
    lo = controller.loco.cfg.stand.pelvis_height_range[0]
    z = controller.scene.robot.base_qpos_adr + 2
    controller.action.command[3] = lo
    controller.action.upper_body[2] = 0.52  # waist pitch, as the floor reach uses it
    result = controller.stand(4.5)
    assert result.status == DONE, result
    # The standing controller closes the loop on the measured height (the QP alone sat 2 cm high).
    assert abs(controller.env.data.qpos[z] - lo) < 0.01
    controller.action.command[3] = 0.75
    controller.action.upper_body[2] = 0.0
    result = controller.stand(3.0)
    assert result.status == DONE, result
    assert abs(controller.env.data.qpos[z] - 0.75) < 0.01


@pytest.fixture
def checked(scenes):
    """A controller with the generator's world-only collision checker (box_lift)."""
    cfg, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(None)
    world_only = dataclasses.replace(cfg.control.collision, self_collision=False)
    return WholeBodyController(env, ControllerConfig.of(cfg), checker_for_scene(scene, world_only, env.data))


def _posture(c, base_xy, joints):
    r = c.scene.robot
    q = c.env.data.qpos.copy()
    q[r.base_qpos_adr : r.base_qpos_adr + 3] = [*base_xy, r.stand_base_z]
    q[r.base_qpos_adr + 3 : r.base_qpos_adr + 7] = [1.0, 0.0, 0.0, 0.0]
    for name, value in joints.items():
        q[r.qpos_adr[r.joint_names.index(name)]] = value
    return q


def test_solutions_are_judged_by_the_facade_contact_rule(checked):
    c = checked
    down = {"right_shoulder_pitch_joint": -0.3, "right_elbow_joint": 1.0}
    # The hand through the table top: a hand may touch, as in physics.
    assert not c.judge.collides(_posture(c, (1.51, -0.38), down), carrying=False)
    # Hand and elbow in the box: the elbow may touch only what the hands carry.
    q = _posture(c, (1.5, 0.139), down)
    assert c.judge.collides(q, carrying=False)
    assert not c.judge.collides(q, carrying=True)
    # The torso never, carrying or not.
    assert c.judge.collides(_posture(c, (1.55, 0.139), down), carrying=True)


def test_rank_prefers_collision_free_then_still_legs(controller):
    c = controller
    q = c.env.data.qpos

    def sol(joint_set, error, success):
        return IKResult(success, q, joint_set, {"right_palm": error}, missed=not success)

    rank = c.judge.rank
    short_arm, waist = sol("arm", 0.02, False), sol("arm_torso", 0.001, True)
    # An arm 2 cm short beats a waist that reaches through the shelf ...
    assert rank(short_arm, False, False) < rank(waist, True, False)
    # ... and, carrying with the legs still, a squat that reaches; otherwise the reach wins.
    squat = sol("arm_legs", 0.001, True)
    assert rank(short_arm, False, True) < rank(squat, False, True)
    assert rank(squat, False, False) < rank(short_arm, False, False)
    # A miss beyond follow.max_ik_error is no posture to track, collision-free or not.
    far = sol("arm", c.cfg.facade.follow.max_ik_error + 0.01, False)
    assert rank(waist, True, True) < rank(far, False, True)
