"""The controller facade in physics: stand, reach, unreachable targets, falls."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.control.facade.controller import DONE, FELL, UNREACHABLE, WholeBodyController
from pipeline.control.ik.solver import PalmTarget
from pipeline.sim.env import SimEnv


@pytest.fixture
def controller(scenes):
    cfg, scene = scenes("box_lift")
    env = SimEnv(scene)
    env.reset(None)
    return WholeBodyController(env, cfg)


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
    assert result.details["palm_errors"]["right_palm"] < controller.cfg.reach.tolerance
    assert np.linalg.norm(_palm(controller) - target) < controller.cfg.reach.tolerance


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
