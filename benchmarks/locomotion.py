"""Locomotion benchmark: the lower-body controller on command scripts, many seeds, in physics.

Each seed randomizes what a real run varies: initial joint perturbation, commanded speed
(+-20 %), floor friction (+-20 %, floor and soles: MuJoCo uses the larger of a pair) and push
time and direction. A fall is any robot body but the feet touching the floor, or the pelvis
below 0.3 m. Each episode is paired with raw ``mj_step`` replaying its controls (and pushes)
from its initial state on the same model right after it (``benchmarks/paired.py``): the
controlled/raw real-time factor ratio is the median over episodes, with its IQR.
Writes benchmarks/results/locomotion.json.

    python benchmarks/locomotion.py [--seeds 20] [--first-seed 0] [--scripts walk_0.25,turn_90] [--control-hz 250]
        [KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.paired import summarize_pairs  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.locomotion import LocomotionController  # noqa: E402
from pipeline.robot.action import UPPER_BODY_JOINTS  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402
from pipeline.spatial import quat_yaw  # noqa: E402
from pipeline.task.schema import EntitySpec, GeomSpec, Placement, TaskConfig  # noqa: E402

WALK_HEIGHT = 0.75  # m, commanded pelvis height while walking
SETTLE_S = 3.0  # s of zero command after each script: the stop must hold too
JOINT_NOISE = 0.02  # rad, uniform +- on every hinge at reset
BOX = {"mass": 2.0, "half": [0.08, 0.09, 0.075]}  # carried box (kg, half-sizes m)
# Upper-body pose that carries a box in front: forearms forward, palms facing inward.
CARRY_ARMS = {"shoulder_pitch": -0.2, "shoulder_roll": 0.0, "elbow": 0.2}
PUSH = {"force": 40.0, "duration": 0.2, "count": 2}


@dataclass
class Script:
    """A command profile: velocity for ``duration`` s, then SETTLE_S of zero command."""

    name: str
    velocity: tuple[float, float, float]  # nominal (vx, vy, yaw_rate)
    distance: float  # m (or rad for turns) the command is held for
    scene: str = "floor"
    squat: bool = False
    pushes: bool = False
    carry: bool = False


SCRIPTS = [
    Script("walk_0.25", (0.25, 0.0, 0.0), 2.0),
    Script("walk_0.4", (0.4, 0.0, 0.0), 2.0),
    Script("turn_90", (0.0, 0.0, 0.5), math.pi / 2),
    Script("side_step_0.5", (0.0, 0.1, 0.0), 0.5),
    Script("backward_1m", (-0.2, 0.0, 0.0), 1.0),
    Script("squat", (0.0, 0.0, 0.0), 0.0, squat=True),
    Script("stand_5s", (0.0, 0.0, 0.0), 0.0),
    Script("carry_box", (0.25, 0.0, 0.0), 2.0, scene="box", carry=True),
    Script("push_walk", (0.25, 0.0, 0.0), 2.0, pushes=True),
]


@dataclass
class Episode:
    success: bool
    fall_reason: str | None
    pos_err: float | None  # m, final base position vs the commanded path
    travelled: float  # m, length of the commanded path
    yaw_err_deg: float
    min_pelvis: float
    sim_s: float
    wall_s: float
    cpu_s: float
    physics_s: float
    raw_wall_s: float  # raw mj_step replaying the episode's controls
    raw_cpu_s: float
    timing: dict[str, float] = field(default_factory=dict)
    replans: int = 0
    box_held: bool | None = None


def floor_task(base: TaskConfig, with_box: bool) -> TaskConfig:
    robot = dataclasses.replace(base.robot, joint_noise=JOINT_NOISE)
    objects = []
    if with_box:
        geom = GeomSpec(name="body", type="box", size=list(BOX["half"]), rgba=[0.76, 0.6, 0.42, 1.0])
        placement = Placement(pos=[0.35, 0.0, 0.88])  # moved into the hands at reset
        objects = [EntitySpec(name="box", placement=placement, mass=BOX["mass"], geoms=[geom])]
    name = "bench_box" if with_box else "bench_floor"
    return dataclasses.replace(base, name=name, fixtures=[], objects=objects, skills=[], robot=robot)


def carry_targets(home: dict[str, float]) -> np.ndarray:
    out = [home.get(joint, 0.0) for joint in UPPER_BODY_JOINTS]
    for i, joint in enumerate(UPPER_BODY_JOINTS):
        for key, value in CARRY_ARMS.items():
            if joint.endswith(f"_{key}_joint"):
                out[i] = value
    return np.array(out)


def place_box_in_hands(env: SimEnv, arms: np.ndarray) -> None:
    """Initial state: arms in the carry pose, the box between the palms (then mj_forward)."""
    r, d, m = env.scene.robot, env.data, env.model
    for name, value in zip(UPPER_BODY_JOINTS, arms, strict=True):
        d.qpos[r.qpos_adr[r.joint_names.index(name)]] = value
    mujoco.mj_kinematics(m, d)
    palms = [d.site_xpos[r.palm_site_ids[s]] for s in ("left", "right")]
    ent = env.scene.entities["box"]
    d.qpos[ent.free_qpos_adr : ent.free_qpos_adr + 3] = 0.5 * (palms[0] + palms[1]) + [0.02, 0.0, 0.0]
    d.qpos[ent.free_qpos_adr + 3 : ent.free_qpos_adr + 7] = [1.0, 0.0, 0.0, 0.0]
    mujoco.mj_forward(m, d)


def run_episode(cfg, env: SimEnv, ctl: LocomotionController, script: Script, seed: int):
    rng = np.random.default_rng(seed)
    m, d, r = env.model, env.data, env.scene.robot
    env.reset(seed)
    friction = 1.0 + rng.uniform(-0.2, 0.2)
    saved = m.geom_friction.copy()
    for g in ("floor", "left_sole", "right_sole"):
        m.geom_friction[m.geom(g).id, 0] *= friction
    speed = 1.0 + rng.uniform(-0.2, 0.2)
    vel = np.array(script.velocity) * speed
    if script.name.startswith("side_step") and seed % 2:
        vel[1] = -vel[1]  # alternate sides over seeds
    rate = np.max(np.abs(vel)) if np.any(vel) else 1.0
    duration = script.distance / rate if np.any(vel) else 5.0
    home = cfg.robot.home
    upper = np.array([home.get(j, 0.0) for j in UPPER_BODY_JOINTS])
    grasp = np.zeros(2)
    if script.carry:
        upper = carry_targets(home)
        place_box_in_hands(env, upper)
        grasp[:] = 1.0
    pushes = []
    if script.pushes:
        starts = np.sort(rng.uniform(1.5, duration - 0.5, PUSH["count"]))
        for t0 in starts:
            ang = rng.choice([-1.0, 1.0]) * math.pi / 2 + rng.uniform(-0.5, 0.5)  # sideways +-30 deg
            pushes.append((t0, ang))
    ctl.reset(env)
    n_sub = max(1, round(cfg.sim.physics_hz * ctl.dt))
    ctrl = np.zeros(m.nu)
    start_xy, start_yaw = base_xy(d, r), base_yaw(d, r)
    total = duration + SETTLE_S
    min_pelvis, physics_s = np.inf, 0.0
    start = mujoco.MjData(m)
    mujoco.mj_copyData(start, m, d)
    log = []  # (ctrl, base force) per control tick, for the raw replay
    t_wall, t_cpu = time.perf_counter(), time.process_time()
    while d.time < total and not ctl.status.fell:
        t = d.time
        cmd = np.array([*(vel if t < duration else np.zeros(3)), WALK_HEIGHT])
        if script.squat:
            cmd[3], upper[2] = _squat(t, cfg.control.locomotion.stand.pelvis_height_range[0])
        d.xfrc_applied[r.base_body] = 0.0
        for t0, ang in pushes:
            if t0 <= t < t0 + PUSH["duration"]:
                d.xfrc_applied[r.base_body, :2] = PUSH["force"] * np.array([math.cos(ang), math.sin(ang)])
        ctrl[r.motor_ids] = ctl.step(env, cmd, upper)
        for side, act in r.adhesion_ids.items():
            ctrl[act] = grasp[0 if side == "left" else 1]
        tp = time.perf_counter()
        env.step(ctrl, n=n_sub)
        physics_s += time.perf_counter() - tp
        log.append((ctrl.copy(), d.xfrc_applied[r.base_body].copy()))
        min_pelvis = min(min_pelvis, float(d.qpos[r.base_qpos_adr + 2]))
    wall, cpu = time.perf_counter() - t_wall, time.process_time() - t_cpu
    raw_wall, raw_cpu = raw_replay(env, start, log, n_sub)  # same friction: before it is restored
    st = ctl.status
    # Commanded path: the heading turns with the commanded yaw rate.
    yaw_cmd = vel[2] * duration
    if abs(vel[2]) > 1e-9:
        ex, ey = vel[0] / vel[2], vel[1] / vel[2]
        s, c = math.sin(yaw_cmd), math.cos(yaw_cmd)
        disp = np.array([ex * s + ey * (c - 1.0), ex * (1.0 - c) + ey * s])
    else:
        disp = vel[:2] * duration
    c0, s0 = math.cos(start_yaw), math.sin(start_yaw)
    target = start_xy + np.array([c0 * disp[0] - s0 * disp[1], s0 * disp[0] + c0 * disp[1]])
    final = base_xy(d, r)
    yaw_err = (base_yaw(d, r) - start_yaw - yaw_cmd + math.pi) % (2 * math.pi) - math.pi
    box_held = None
    if script.carry:
        ent = env.scene.entities["box"]
        box = d.qpos[ent.free_qpos_adr : ent.free_qpos_adr + 3]
        palms = 0.5 * (d.site_xpos[r.palm_site_ids["left"]] + d.site_xpos[r.palm_site_ids["right"]])
        box_held = bool(box[2] > 0.5 and np.linalg.norm(box - palms) < 0.2)
    m.geom_friction[:] = saved
    return Episode(
        success=not st.fell and (box_held is not False),
        fall_reason=st.fall_reason if st.fell else (None if box_held is not False else "box dropped"),
        pos_err=float(np.linalg.norm(final - target)),
        travelled=float(np.linalg.norm(disp)),
        yaw_err_deg=math.degrees(yaw_err),
        min_pelvis=min_pelvis,
        sim_s=float(d.time),
        wall_s=wall,
        cpu_s=cpu,
        physics_s=physics_s,
        raw_wall_s=raw_wall,
        raw_cpu_s=raw_cpu,
        timing=dict(st.timing_s),
        replans=st.replans,
        box_held=box_held,
    )


def base_xy(d, r) -> np.ndarray:
    return d.qpos[r.base_qpos_adr : r.base_qpos_adr + 2].copy()


def base_yaw(d, r) -> float:
    return quat_yaw(d.qpos[r.base_qpos_adr + 3 : r.base_qpos_adr + 7])


def _squat(t: float, lowest: float) -> tuple[float, float]:
    """Pelvis height and waist pitch: down (with the waist) from 0.5 s, back up from 4 s."""
    down = 0.5 <= t < 4.0
    return (lowest, 0.52) if down else (WALK_HEIGHT, 0.0)


def raw_replay(env: SimEnv, start: mujoco.MjData, log, n_sub: int) -> tuple[float, float]:
    """Bare mj_step on the same model replaying an episode's controls and pushes from its
    initial state: (wall s, CPU s) for the same simulated time."""
    m, d = env.model, mujoco.MjData(env.model)
    mujoco.mj_copyData(d, m, start)
    base = env.scene.robot.base_body
    w0, c0 = time.perf_counter(), time.process_time()
    for ctrl, force in log:
        d.ctrl[:] = ctrl
        d.xfrc_applied[base] = force
        mujoco.mj_step(m, d, nstep=n_sub)
    return time.perf_counter() - w0, time.process_time() - c0


def summarize(script: Script, episodes: list[Episode], first_seed: int = 0) -> dict:
    ok = [e for e in episodes if e.success]
    walked = [e for e in episodes if e.travelled > 0.05]
    per_m = [e.pos_err / e.travelled for e in walked]
    return {
        "success_rate": len(ok) / len(episodes),
        "seeds": len(episodes),
        "pos_err_per_m": float(np.mean(per_m)) if per_m else None,
        "pos_err_per_m_max": float(np.max(per_m)) if per_m else None,
        "drift_m": None if walked else float(np.mean([e.pos_err for e in episodes])),
        "yaw_err_deg_mean_abs": float(np.mean([abs(e.yaw_err_deg) for e in episodes])),
        "min_pelvis_height": float(np.min([e.min_pelvis for e in episodes])),
        "failures": {str(first_seed + i): e.fall_reason for i, e in enumerate(episodes) if not e.success},
        "controlled_rtf": sum(e.sim_s for e in episodes) / sum(e.wall_s for e in episodes),
        "controlled_over_raw": _paired(episodes)["ratio"],
    }


def _paired(episodes: list[Episode]) -> dict:
    """Per episode: controlled real-time factor vs its raw replay's (same simulated time)."""
    return summarize_pairs(
        [e.sim_s / e.wall_s for e in episodes],
        [e.sim_s / e.raw_wall_s for e in episodes],
        [e.sim_s / e.cpu_s for e in episodes],
        [e.sim_s / e.raw_cpu_s for e in episodes],
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--first-seed", type=int, default=0, help="seeds first-seed .. first-seed + seeds - 1")
    parser.add_argument("--scripts", default=",".join(s.name for s in SCRIPTS))
    parser.add_argument("--control-hz", type=int, default=None, help="default: conf/sim control_hz")
    parser.add_argument("--out", default=str(ROOT / "benchmarks/results/locomotion.json"))
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. control.locomotion.gait.com_height=0.64")
    args = parser.parse_args()
    overrides = ["task=box_lift", *args.overrides]
    cfg = validate(compose(overrides), "conf/", overrides=overrides)
    wanted = args.scripts.split(",")
    unknown = set(wanted) - {s.name for s in SCRIPTS}
    if unknown:
        parser.error(f"unknown scripts {sorted(unknown)}")
    scripts = [s for s in SCRIPTS if s.name in wanted]
    setups = {}
    results, all_eps = {}, []
    for script in scripts:
        if script.scene not in setups:
            scene = build_scene(cfg.robot, floor_task(cfg.task, script.scene == "box"), cfg.sim)
            env = SimEnv(scene)
            setups[script.scene] = (
                env,
                LocomotionController(scene, cfg.control.locomotion, cfg.robot, args.control_hz),
            )
        env, ctl = setups[script.scene]
        episodes = []
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            episodes.append(run_episode(cfg, env, ctl, script, seed))
        results[script.name] = summarize(script, episodes, args.first_seed)
        all_eps += episodes
        print(f"{script.name}: {json.dumps(results[script.name])}", flush=True)
    sim_s = sum(e.sim_s for e in all_eps)
    timing = {k: sum(e.timing[k] for e in all_eps) / sim_s for k in all_eps[0].timing}
    timing["physics"] = sum(e.physics_s for e in all_eps) / sim_s
    timing["total"] = sum(e.wall_s for e in all_eps) / sim_s
    ctl_hz = round(1.0 / next(iter(setups.values()))[1].dt)
    pairs = _paired(all_eps)
    out = {
        "scripts": results,
        "controlled_rtf": sim_s / sum(e.wall_s for e in all_eps),
        "raw_rtf": pairs["baseline"]["per_s"],
        # controlled / raw real-time factor per episode: median, IQR, episodes
        "controlled_over_raw": pairs["ratio"],
        "controlled_over_raw_iqr": pairs["ratio_iqr"],
        "controlled_over_raw_cpu": pairs["ratio_cpu"],
        "controlled_over_raw_cpu_iqr": pairs["ratio_cpu_iqr"],
        "paired_episodes": pairs["blocks"],
        "timing_s_per_sim_s": timing,
        "replans_per_sim_s": sum(e.replans for e in all_eps) / sim_s,
        "control_hz": ctl_hz,
        "solve_hz": ctl_hz / next(iter(setups.values()))[1].every,
        "physics_hz": cfg.sim.physics_hz,
        "seeds": args.seeds,
        "first_seed": args.first_seed,
        "randomization": {"joint_noise_rad": JOINT_NOISE, "speed": 0.2, "friction": 0.2, "push": PUSH},
    }
    write_result(args.out, out)
    keys = ("controlled_rtf", "raw_rtf", "controlled_over_raw", "controlled_over_raw_iqr", "timing_s_per_sim_s")
    print(json.dumps({k: out[k] for k in keys}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
