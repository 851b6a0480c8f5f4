"""Sphere collision model vs MuJoCo's own contact detection, and batched check throughput.

Random configurations per task: joint angles uniform within limits (a fifth of them) or the
home pose plus Gaussian noise (0.15 rad, the rest); the base 0.3-1.2 m from a random task
entity, facing it +-60 deg, 5 cm below to 3 cm above standing height, tilted up to 5 deg; on
several task layouts (``SimEnv.reset(seed)``). Ground truth: ``mj_collision`` on the same
configuration, any contact involving the robot except those the checker allows (soles on the
floor). A false negative is a MuJoCo contact the spheres miss; a false positive a sphere
overlap without a MuJoCo contact (expected near contact: the spheres are inflated by the
margin; the benchmark reports MuJoCo's distance of the flagged pair). A check is one whole
robot configuration against the scene, forward kinematics and self-collision included; rates
are single-threaded, in wall time and in process CPU time (what other jobs on a shared machine
disturb least). Writes benchmarks/results/collision.json.

    python benchmarks/collision.py [--tasks box_lift,push_button] [--configs 20000]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # the reported rate is one core's

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.report import write_result  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.collision import checker_for_scene  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402

LAYOUTS = 4  # task layouts (reset seeds) per task
UNIFORM_SHARE = 0.2  # configurations with joints uniform in their limits (mostly self-colliding)
JOINT_SIGMA = 0.15  # rad, noise about the home pose for the others
REPEATS = 3  # throughput: best of


def sample_configs(scene, env, rng: np.random.Generator, n: int) -> np.ndarray:
    """Full qpos vectors around the current layout (see the module docstring)."""
    m, r = scene.model, scene.robot
    jids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name) for name in r.joint_names]
    lo, hi = m.jnt_range[jids, 0], m.jnt_range[jids, 1]
    q = np.tile(env.data.qpos, (n, 1))
    home = scene.home_qpos[r.qpos_adr]
    uniform = rng.uniform(lo, hi, size=(n, len(jids)))
    noisy = np.clip(home + rng.normal(0.0, JOINT_SIGMA, size=(n, len(jids))), lo, hi)
    q[:, r.qpos_adr] = np.where(rng.random(n)[:, None] < UNIFORM_SHARE, uniform, noisy)
    targets = np.array([env.data.xpos[e.body_id] for e in scene.entities.values()])
    centre = targets[rng.integers(len(targets), size=n)]
    heading = rng.uniform(-math.pi, math.pi, n)
    dist = rng.uniform(0.3, 1.2, n)
    a = r.base_qpos_adr
    q[:, a] = centre[:, 0] - dist * np.cos(heading)
    q[:, a + 1] = centre[:, 1] - dist * np.sin(heading)
    q[:, a + 2] = r.stand_base_z + rng.uniform(-0.05, 0.03, n)
    yaw = heading + rng.uniform(-math.pi / 3, math.pi / 3, n)
    tilt_axis = rng.uniform(-math.pi, math.pi, n)
    tilt = rng.uniform(0.0, math.radians(5.0), n)
    # yaw about z, then a tilt about a horizontal axis: q = q_tilt * q_yaw
    qy = np.stack([np.cos(yaw / 2), 0 * yaw, 0 * yaw, np.sin(yaw / 2)], axis=1)
    qt = np.stack(
        [
            np.cos(tilt / 2),
            np.sin(tilt / 2) * np.cos(tilt_axis),
            np.sin(tilt / 2) * np.sin(tilt_axis),
            0 * tilt,
        ],
        axis=1,
    )
    q[:, a + 3 : a + 7] = _quat_mul(qt, qy)
    return q


def _quat_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = p.T
    w2, x2, y2, z2 = q.T
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=1,
    )


def mujoco_verdicts(model, data, qpos: np.ndarray, checker) -> tuple[np.ndarray, float]:
    """Per configuration: does MuJoCo report a robot contact the checker does not allow?"""
    robot = set(checker.spheres.robot.body.tolist()) | set(checker.fk.bodies)
    allowed_geom_pairs = _allowed_pairs(model, checker)
    out = np.zeros(len(qpos), dtype=bool)
    saved = data.qpos.copy()
    t0 = time.perf_counter()
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        for k in range(data.ncon):
            c = data.contact[k]
            b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
            if (b1 in robot or b2 in robot) and (c.geom1, c.geom2) not in allowed_geom_pairs:
                out[i] = True
                break
    rate = len(qpos) / (time.perf_counter() - t0)
    data.qpos[:] = saved
    mujoco.mj_kinematics(model, data)
    return out, rate


def _allowed_pairs(model, checker) -> set[tuple[int, int]]:
    """Geom pairs (both orders) the checker allows: a robot geom whose spheres are all allowed
    against a plane (the soles on the floor)."""
    rs = checker.spheres.robot
    nw = len(checker.world_bodies)
    out = set()
    for i, plane in enumerate(checker.spheres.planes):
        for g in np.unique(rs.geom):
            if checker.allowed[rs.geom == g, nw + i].all():
                out |= {(int(g), plane), (plane, int(g))}
    return out


def false_positive_clearance(model, data, qpos, result, idx, checker, limit: int = 500) -> dict:
    """MuJoCo's own distance (``mj_geomDistance``) between the geoms of the pair the spheres
    flagged, for up to ``limit`` false positives: how close the spheres' "collision" really was."""
    robot_geoms = {}
    for g in range(model.ngeom):
        if model.geom_contype[g] or model.geom_conaffinity[g]:
            robot_geoms.setdefault(int(model.geom_bodyid[g]), []).append(g)
    out = []
    fromto = np.zeros(6)
    for i in idx[:limit]:
        data.qpos[:] = qpos[i]
        mujoco.mj_kinematics(model, data)
        other = int(result.other[i])
        others = robot_geoms[other - model.ngeom] if other >= model.ngeom else [other]
        out.append(
            min(
                mujoco.mj_geomDistance(model, data, g1, g2, 1.0, fromto)
                for g1 in robot_geoms[int(result.body[i])]
                for g2 in others
            )
        )
    if not out:
        return {}
    mm = 1000.0 * np.array(out)
    return {"p50": float(np.median(mm)), "p95": float(np.percentile(mm, 95)), "max": float(mm.max())}


def throughput(checker, qpos: np.ndarray) -> dict:
    """Best-of-REPEATS checks/s of the whole batch (wall and process CPU time: other jobs on a
    shared machine slow the first, hardly the second), and a breakdown of one pass in CPU time."""
    best, best_cpu = 0.0, 0.0
    for _ in range(REPEATS):
        w0, c0 = time.perf_counter(), time.process_time()
        checker.check(qpos)
        best = max(best, len(qpos) / (time.perf_counter() - w0))
        best_cpu = max(best_cpu, len(qpos) / (time.process_time() - c0))
    block = qpos[:4096]
    clock = time.process_time
    t0 = clock()
    checker.fk.forward(block)
    t_fk = clock() - t0
    t0 = clock()
    c = checker.sphere_centres(block)
    t_centres = clock() - t0
    # The check's own order: world (clusters first), then self pairs bounded by the world's
    # least distance.
    t0 = clock()
    centre = checker.clusters.centres(c)
    radius = np.maximum(checker.spheres.robot.radii[:, None] - checker.shrinkage, 0.0).astype(np.float32)
    world, _, _ = checker.world.distances(c, centre, radius, checker.allowed, checker.world_pose, checker.plane_pose)
    t_world = clock() - t0
    t0 = clock()
    checker.self_pairs.distances(c, centre, limit=world)
    t_self = clock() - t0
    t0 = clock()
    checker.check(block)
    t_all = clock() - t0
    us = 1e6 / len(block)
    return {
        "checks_per_s": best,
        "checks_per_cpu_s": best_cpu,
        "breakdown_cpu_us_per_check": {
            "forward_kinematics": t_fk * us,
            "sphere_centres": (t_centres - t_fk) * us,
            "clusters_world_and_floor": t_world * us,
            "self_collision": t_self * us,
            "total": t_all * us,
        },
    }


def run_task(task: str, n: int, seed: int) -> dict:
    cfg = validate(compose([f"task={task}"]), "conf/")
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    env.reset(None)
    t0 = time.perf_counter()
    checker = checker_for_scene(scene, cfg.control.collision, env.data)
    build_s = time.perf_counter() - t0
    rng = np.random.default_rng(seed)
    truth, pred, all_q = [], [], []
    mj_rates, clearance = [], []
    for layout in range(LAYOUTS):
        env.reset(seed + layout)
        checker.set_world(env.data)
        q = sample_configs(scene, env, rng, n // LAYOUTS)
        result = checker.check(q)
        gt, rate = mujoco_verdicts(scene.model, env.data, q, checker)
        truth.append(gt)
        pred.append(result.collides)
        all_q.append(q)
        mj_rates.append(rate)
        fp = np.flatnonzero(result.collides & ~gt)
        clearance.append(false_positive_clearance(scene.model, env.data, q, result, fp, checker))
    truth, pred = np.concatenate(truth), np.concatenate(pred)
    fn = truth & ~pred
    fp = ~truth & pred
    perf = throughput(checker, np.concatenate(all_q))
    return {
        "configs": len(truth),
        "mujoco_colliding_share": float(truth.mean()),
        "false_negatives": int(fn.sum()),
        "false_positives": int(fp.sum()),
        "false_negative_rate": float(fn.sum() / max(1, truth.sum())),
        "false_positive_rate": float(fp.sum() / max(1, (~truth).sum())),
        # MuJoCo distance of the flagged pair in false positives, mm (first layout)
        "false_positive_true_clearance_mm": clearance[0],
        "robot_spheres": len(checker.spheres.robot),
        "world_spheres": len(checker.spheres.world),
        "model_build_s": build_s,
        "mujoco_checks_per_s": float(np.mean(mj_rates)),
        **perf,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="box_lift,push_button")
    parser.add_argument("--configs", type=int, default=20000, help="per task")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=str(ROOT / "benchmarks/results/collision.json"))
    args = parser.parse_args()
    tasks = {t: run_task(t, args.configs, args.seed) for t in args.tasks.split(",")}
    cfg = validate(compose([]), "conf/").control.collision
    result = {
        # Rates over all tasks: FN per MuJoCo-colliding configuration, FP per MuJoCo-free one.
        "false_negative_rate": sum(t["false_negatives"] for t in tasks.values())
        / max(1, sum(round(t["configs"] * t["mujoco_colliding_share"]) for t in tasks.values())),
        "false_positive_rate": sum(t["false_positives"] for t in tasks.values())
        / max(1, sum(round(t["configs"] * (1 - t["mujoco_colliding_share"])) for t in tasks.values())),
        "checks_per_s": min(t["checks_per_s"] for t in tasks.values()),
        "checks_per_cpu_s": min(t["checks_per_cpu_s"] for t in tasks.values()),
        "margin_m": cfg.margin,
        "tasks": tasks,
        "single_thread": True,
    }
    write_result(args.out, result)
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
