"""Holding the home pose under joint PD, with a fall check: the scene's basic health test."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pipeline.control.pd import JointPD
from pipeline.robot.action import UPPER_BODY_JOINTS, HybridAction
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import StateRecorder
from pipeline.spatial import tilt_deg


@dataclass
class StandResult:
    stood: bool
    duration_s: float
    min_pelvis_height: float
    max_tilt_deg: float
    base_drift_m: float
    fell_at_s: float | None
    pelvis_trace: list[tuple[float, float]] = field(default_factory=list)  # (t, z) at state rate


def hold_action(env: SimEnv, q_target: np.ndarray) -> np.ndarray:
    """The hybrid action that 'hold this pose, stand still' corresponds to."""
    r = env.scene.robot
    upper = np.array([q_target[r.joint_names.index(j)] for j in UPPER_BODY_JOINTS])
    height = float(env.data.qpos[r.base_qpos_adr + 2])
    return HybridAction(upper, np.array([0.0, 0.0, 0.0, height]), np.zeros(2)).to_vector()


def run_stand(
    env: SimEnv,
    pd: JointPD,
    duration_s: float,
    min_pelvis_height: float,
    max_tilt_deg: float,
    recorder: StateRecorder | None = None,
    on_state=None,
) -> StandResult:
    """Hold the pose the env was reset to for ``duration_s`` of physics.

    PD torques are updated every physics step (like a motor driver's loop: sampled at
    ``sim.control_hz`` the lightly damped arm joints oscillate), state recorded at
    ``sim.state_hz`` and the action at ``sim.dataset_hz``. ``on_state(env)`` is called at the
    state rate.
    """
    sim, r = env.scene.sim_cfg, env.scene.robot
    n_phys = round(duration_s * sim.physics_hz)
    state_every = max(1, sim.physics_hz // sim.state_hz)
    action_every = max(1, sim.physics_hz // sim.dataset_hz)
    q_target = env.data.qpos[r.qpos_adr].copy()
    action = hold_action(env, q_target)
    a = r.base_qpos_adr
    start_xy = env.data.qpos[a : a + 2].copy()
    min_h, max_tilt, fell_at = np.inf, 0.0, None
    trace = []
    for k in range(n_phys + 1):
        if k % state_every == 0:
            z = float(env.data.qpos[a + 2])
            tilt = tilt_deg(env.data.qpos[a + 3 : a + 7])
            min_h, max_tilt = min(min_h, z), max(max_tilt, tilt)
            trace.append((env.time, z))
            if fell_at is None and (z < min_pelvis_height or tilt > max_tilt_deg):
                fell_at = env.time
            if recorder is not None:
                recorder.record_state()
            if on_state is not None:
                on_state(env)
        if recorder is not None and k % action_every == 0:
            recorder.record_action(action)
        if k == n_phys:
            break
        pd.apply(env.data, q_target)
        env.step()
    drift = float(np.linalg.norm(env.data.qpos[a : a + 2] - start_xy))
    return StandResult(fell_at is None, duration_s, float(min_h), float(max_tilt), drift, fell_at, trace)
