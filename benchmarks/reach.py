"""Reaching in physics: palm targets that are reachable by construction (forward kinematics of
random feasible whole-body poses with the feet on the floor), at table, shelf and floor
height, executed from the standing pose by the controller facade (whole-body IK, then the
lower-body controller tracking the upper-body targets and pelvis height).
Writes benchmarks/results/reach.json.

    python benchmarks/reach.py [--per-band 6] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.report import write_result  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.facade.config import ControllerConfig  # noqa: E402
from pipeline.control.facade.controller import WholeBodyController  # noqa: E402
from pipeline.control.ik.sampling import random_feasible_pose  # noqa: E402
from pipeline.control.ik.solver import PalmTarget  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402

# Palm heights (m) of the three bands and the pelvis heights their poses are sampled with.
BANDS = {"floor": ((0.10, 0.45), (0.50, 0.62)), "table": ((0.70, 0.95), (0.62, 0.78)),
         "shelf": ((1.00, 1.25), (0.70, 0.78))}  # fmt: skip


def _self_contact(scene, data) -> bool:
    """Feasible means collision-free too: no robot-robot contact, nothing but soles on the floor."""
    m, robot = scene.model, set(scene.robot.body_ids.tolist())
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    for i in range(data.ncon):
        c = data.contact[i]
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if b1 in robot and b2 in robot:
            return True
        if floor in (c.geom1, c.geom2) and "sole" not in m.geom(c.geom1).name + m.geom(c.geom2).name:
            return True
    return False


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-band", type=int, default=6)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=str(ROOT / "benchmarks/results/reach.json"))
    args = parser.parse_args()
    cfg = validate(compose(["task=box_lift"]), "conf/")
    # An empty floor around the robot: the task's fixtures are 2 m away.
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    env.reset(None)
    home = env.data.qpos.copy()
    controller = WholeBodyController(env, ControllerConfig.of(cfg))
    rng = np.random.default_rng(args.seed)
    data = mujoco.MjData(scene.model)
    rows, t0, sim_s = [], time.perf_counter(), 0.0
    for band, ((zlo, zhi), pelvis) in BANDS.items():
        found, tries = 0, 0
        while found < args.per_band and tries < 200 * args.per_band:
            tries += 1
            side = ("left", "right")[int(rng.integers(2))]
            pose = random_feasible_pose(controller.ik, home, rng, pelvis, spread=0.6)
            data.qpos[:] = pose
            mujoco.mj_forward(scene.model, data)
            target = data.site_xpos[scene.robot.palm_site_ids[side]].copy()
            if not zlo <= target[2] <= zhi or _self_contact(scene, data):
                continue
            found += 1
            env.reset(None)
            controller.reset()
            controller.stand(0.3)
            result = controller.reach([PalmTarget(f"{side}_palm", target)])
            sim_s += 0.3 + result.duration_s
            err = float(np.linalg.norm(env.data.site_xpos[scene.robot.palm_site_ids[side]] - target))
            rows.append({"band": band, "side": side, "target": target.round(4).tolist(),
                         "status": result.status, "reason": result.reason, "error_m": err,
                         "joint_set": result.details.get("joint_set"),
                         "fell": result.status == "fell"})  # fmt: skip
            print(
                f"{band:5s} {side:5s} z={target[2]:.2f} {result.status:11s} err={err:.3f} "
                f"set={result.details.get('joint_set')} {result.reason}"
            )
    wall = time.perf_counter() - t0
    ok = [r for r in rows if r["error_m"] < 0.02 and r["status"] == "done"]
    sets: dict[str, int] = {}
    for r in rows:
        sets[str(r["joint_set"])] = sets.get(str(r["joint_set"]), 0) + 1
    out = {
        "targets": len(rows),
        "success_rate": len(ok) / max(1, len(rows)),
        "median_error_m": float(np.median([r["error_m"] for r in rows])) if rows else None,
        "falls": sum(r["fell"] for r in rows),
        "by_band": {b: {"n": sum(r["band"] == b for r in rows),
                        "success_rate": sum(r in ok for r in rows if r["band"] == b)
                        / max(1, sum(r["band"] == b for r in rows))} for b in BANDS},
        "joint_sets": sets,
        "success_threshold_m": 0.02,
        "sim_s": sim_s,
        "wall_s": wall,
        "rows": rows,
    }  # fmt: skip
    write_result(args.out, out)
    print(json.dumps({k: v for k, v in out.items() if k != "rows"}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
