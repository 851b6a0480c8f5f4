"""Simulation throughput: the project's env API vs raw ``mujoco.mj_step`` on the same model,
measured in the same run. Writes benchmarks/results/sim_step.json.

    python benchmarks/sim_step.py [--task box_lift] [--seconds 3]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.report import write_result  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.pd import JointPD  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402


def _rate(fn, n: int, repeats: int = 3) -> float:
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(n)
        best = max(best, n / (time.perf_counter() - t0))
    return best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="box_lift")
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated seconds per repeat")
    parser.add_argument("--out", default=str(ROOT / "benchmarks/results/sim_step.json"))
    args = parser.parse_args()
    cfg, choices = compose([f"task={args.task}"], return_choices=True)
    cfg = validate(cfg, "conf/", choices)
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    n = int(args.seconds * cfg.sim.physics_hz)

    env = SimEnv(scene)
    pd = JointPD(scene, cfg.robot.stand_gains)

    ctrls = np.zeros((n, scene.model.nu))

    def env_steps(k: int) -> None:  # PD stand through the env API, one physics step per call
        env.reset(0)
        target = env.data.qpos[scene.robot.qpos_adr].copy()
        for i in range(k):
            pd.apply(env.data, target)
            ctrls[i] = env.data.ctrl
            env.step()

    model, data = scene.model, mujoco.MjData(scene.model)

    def raw_steps(k: int) -> None:
        """Bare mj_step on the same model replaying the env run's controls: the same
        trajectory, so the same contacts, without the API and the controller."""
        mujoco.mj_resetData(model, data)
        data.qpos[:] = env.initial_qpos
        mujoco.mj_forward(model, data)
        for i in range(k):
            data.ctrl[:] = ctrls[i]
            mujoco.mj_step(model, data)

    env_rate = _rate(env_steps, n)
    raw = _rate(raw_steps, n)
    stood = bool(env.data.qpos[scene.robot.base_qpos_adr + 2] > 0.6)
    result = {
        "task": args.task,
        "physics_hz": cfg.sim.physics_hz,
        "steps": n,
        "env_steps_per_s": env_rate,
        "raw_steps_per_s": raw,
        "env_over_raw": env_rate / raw,
        "env_realtime_factor": env_rate / cfg.sim.physics_hz,
        "robot_stood": stood,
    }
    write_result(args.out, result)
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
