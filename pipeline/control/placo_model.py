"""The G1 for placo: the same MJCF MuJoCo simulates (robot only, with the extra frames placo's
HumanoidRobot wants), written once to a cache file and loaded with ``placo.Flags.mjcf``."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from pipeline.paths import resolve
from pipeline.robot.config import RobotConfig
from pipeline.sim.robot_spec import load_robot_spec

CACHE = "assets/cache/placo"
# placo's MJCF loader puts the root at the MJCF's pelvis height; base z is relative to it.
PLACO_BASE_OFFSET = 0.793


def placo_mjcf(robot: RobotConfig) -> Path:
    """Path of the robot-only MJCF (cached by content)."""
    xml = load_robot_spec(robot).to_xml()
    digest = hashlib.sha256(xml.encode()).hexdigest()[:16]
    out = resolve(CACHE) / f"{robot.name}-{digest}.xml"
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_name(f".{out.name}.tmp-{os.getpid()}")
        tmp.write_text(xml)
        os.replace(tmp, out)
    return out


def load_placo_robot(robot: RobotConfig, humanoid: bool = True):
    """A ``placo.HumanoidRobot`` (or plain ``RobotWrapper``) on the project's G1 model."""
    import placo

    path = str(placo_mjcf(robot))
    if humanoid:
        return placo.HumanoidRobot(path, placo.Flags.mjcf)
    return placo.RobotWrapper(path, placo.Flags.mjcf)
