"""The G1 for placo: the same MJCF MuJoCo simulates (robot only, with the extra frames placo's
HumanoidRobot wants), written once to a cache file and loaded with ``placo.Flags.mjcf``."""

from __future__ import annotations

import hashlib
from pathlib import Path

import mujoco
import numpy as np

from pipeline.artifacts.atomic import write_text_atomic
from pipeline.native_logs import PLACO_ROUTINE, filtered_native_output
from pipeline.paths import resolve
from pipeline.robot.config import RobotConfig
from pipeline.sim.robot_spec import load_robot_spec

CACHE = "assets/cache/placo"
# placo's MJCF loader puts the root at the MJCF's pelvis height; base z is relative to it.
PLACO_BASE_OFFSET = 0.793


Frames = dict[str, tuple[str, list[float]]]


def placo_mjcf(robot: RobotConfig, frames: Frames | None = None) -> Path:
    """Path of the robot-only MJCF (cached by content).

    ``frames`` adds frames for placo only (MuJoCo never sees them): new site name ->
    ``(site, offset)``, the offset in that existing site's frame (e.g. sole corners from the
    ``left_foot`` site).
    """
    spec = load_robot_spec(robot)
    for name, (ref, offset) in sorted((frames or {}).items()):
        site = spec.site(ref)
        rotated = np.zeros(3)
        mujoco.mju_rotVecQuat(rotated, np.asarray(offset, float), np.asarray(site.quat, float))
        pos = np.asarray(site.pos, float) + rotated
        site.parent.add_site(name=name, pos=pos, quat=site.quat, size=[0.005, 0.005, 0.005], group=5)
    xml = spec.to_xml()
    digest = hashlib.sha256(xml.encode()).hexdigest()[:16]
    out = resolve(CACHE) / f"{robot.name}-{digest}.xml"
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out, xml)
    return out


def load_placo_robot(robot: RobotConfig, humanoid: bool = True, frames: Frames | None = None):
    """A ``placo.HumanoidRobot`` (or plain ``RobotWrapper``) on the project's G1 model, with
    the extra placo-only ``frames`` of ``placo_mjcf``."""
    import placo

    path = str(placo_mjcf(robot, frames))
    # placo prints the path it loads and the G1's self-collisions in the neutral pose (expected:
    # adjacent links' meshes touch) at every load; anything else it prints still shows.
    with filtered_native_output(PLACO_ROUTINE):
        if humanoid:
            return placo.HumanoidRobot(path, placo.Flags.mjcf)
        return placo.RobotWrapper(path, placo.Flags.mjcf)
