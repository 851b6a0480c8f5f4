"""Simulation throughput: the project's env API vs raw ``mujoco.mj_step`` on the same model,
measured in the same run as paired interleaved blocks (``benchmarks/paired.py``): each env
block (PD stand through the env API) is paired with a raw block replaying an env block's
controls, and the reported ratio is the median over the pairs with its IQR.
Writes benchmarks/results/sim_step.json.

    python benchmarks/sim_step.py [--task box_lift] [--seconds 3] [--blocks 30]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.paired import paired  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.pd import JointPD  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="box_lift")
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated seconds per block")
    parser.add_argument("--blocks", type=int, default=30, help="pairs of env and raw blocks")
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

    env_steps(n)  # the controls the first raw block replays
    stood = bool(env.data.qpos[scene.robot.base_qpos_adr + 2] > 0.6)
    r = paired(lambda: env_steps(n), lambda: raw_steps(n), blocks=args.blocks, work=n)
    result = {
        "task": args.task,
        "physics_hz": cfg.sim.physics_hz,
        "steps_per_block": n,
        "env_steps_per_s": r["candidate"]["per_s"],
        "raw_steps_per_s": r["baseline"]["per_s"],
        "env_over_raw": r["ratio"],
        "env_over_raw_iqr": r["ratio_iqr"],
        "env_over_raw_cpu": r["ratio_cpu"],
        "env_over_raw_cpu_iqr": r["ratio_cpu_iqr"],
        "blocks": r["blocks"],
        "env_realtime_factor": r["candidate"]["per_s"] / cfg.sim.physics_hz,
        "robot_stood": stood,
        "paired": r,
    }
    write_result(args.out, result)
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
