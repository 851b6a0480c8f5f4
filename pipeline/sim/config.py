"""Simulation rates and options (``conf/sim``)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from omegaconf import MISSING

from pipeline.checks import at_least, positive


class Integrator(StrEnum):
    euler = "euler"
    implicitfast = "implicitfast"
    rk4 = "rk4"


@dataclass
class SimConfig:
    physics_hz: int = positive()  # MuJoCo timestep = 1 / physics_hz
    control_hz: int = positive()  # whole-body controller rate
    state_hz: int = positive()  # MCAP state rate
    dataset_hz: int = positive()  # policy / LeRobot dataset rate (camera frames too)
    integrator: Integrator = MISSING  # MuJoCo's integrator
    floor_friction: list[float] = at_least(0.0)
    # Offscreen anti-aliasing samples. Headless rendering runs on the CPU (Mesa), where 4x MSAA
    # costs 4x the time of a 128 px frame (measured 29 vs 7 ms); policies see small frames.
    render_samples: int = at_least(0)
