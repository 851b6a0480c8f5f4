"""Simulation rates and options (``conf/sim``)."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class SimConfig:
    physics_hz: int = MISSING  # MuJoCo timestep = 1 / physics_hz
    control_hz: int = MISSING  # whole-body controller rate
    state_hz: int = MISSING  # MCAP state rate
    dataset_hz: int = MISSING  # policy / LeRobot dataset rate (camera frames too)
    integrator: str = MISSING  # MuJoCo integrator name: euler | implicitfast | rk4
    floor_friction: list[float] = MISSING
    # Offscreen anti-aliasing samples. Headless rendering runs on the CPU (Mesa), where 4x MSAA
    # costs 4x the time of a 128 px frame (measured 29 vs 7 ms); policies see small frames.
    render_samples: int = MISSING
