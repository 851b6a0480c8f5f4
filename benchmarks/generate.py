"""Generation benchmark: HumanoidMimicGen trials per task, next to the bare controller and raw
physics measured in the same run.

For each task: run its scripted source demo and the annotation into a scratch artifacts root,
then ``--trials`` generation trials (trial indices 0..N-1, the stage's own seeds; no camera
rendering, which only accepted demos need and the stage reports separately). The bare
controller then replays the recorded hybrid actions of up to three accepted trials from their
recorded initial states (the same walks, reaches and grasps through the facade, without IK,
planning, collision checks, recording or success checks): its real-time factor is the cost of
controlled physics for the same motions, and raw ``mj_step`` replaying its controls gives
physics throughput.

``efficiency`` = generation's simulated seconds per wall second / the bare controller's
real-time factor (1.0: planning, IK, collision checks and recording cost nothing);
``efficiency_cpu`` is the same ratio in process CPU time, which other jobs on the machine do
not skew.
Writes benchmarks/results/generate.json.

    python benchmarks/generate.py [--tasks box_lift,push_button] [--trials 10] [--profile default]
"""

from __future__ import annotations

import argparse
import functools
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.mcap_episode import read_episode  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.facade.controller import WholeBodyController  # noqa: E402
from pipeline.generate.run import prepare_trials_dir, run_trials, trial_mcap  # noqa: E402
from pipeline.paths import TASKS_DIR  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.recorder import ACTION, QPOS, QVEL  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402
from stages import annotate_skills, generate_demos, source_demo  # noqa: E402

REPLAYS = 3  # accepted trials the bare controller replays


def load(task: str, profile: str, trials: int):
    overrides = [f"task={task}", f"profile={profile}", f"generate_demos.num_demos={trials}",
                 f"generate_demos.max_trials={trials}", "generate_demos.num_workers=1"]  # fmt: skip
    cfg, choices = compose(overrides, return_choices=True)
    return validate(cfg, "conf/", choices=choices, overrides=overrides)


def bare_controller(cfg, episodes: list[Path]) -> dict:
    """The facade alone replaying accepted trials' recorded hybrid actions (the same walks,
    stances, reaches and grasps, at the dataset rate) from their recorded initial states: no
    IK, planning, collision checks, recording or success checks. Returns its real-time factor
    and raw mj_step's on the same controls (the same motion mix as generation, so efficiency
    compares like with like; a separate walk-and-stand reference favoured tasks that mostly
    stand)."""
    env = SimEnv(build_scene(cfg.robot, cfg.task, cfg.sim))
    controller = WholeBodyController(env, cfg)
    ctrls: list[np.ndarray] = []
    controller.on_tick[:] = [lambda e: ctrls.append(e.data.ctrl.copy())]
    per_tick = max(1, round(cfg.sim.physics_hz / cfg.sim.control_hz))
    dt = 1.0 / cfg.sim.dataset_hz
    sim_s = wall = cpu = raw_sim = raw_wall = 0.0
    status = []
    for path in episodes:
        ep = read_episode(path)
        env.reset(ep.meta.seed)  # the trial's fixture layout
        env.data.qpos[:] = ep.streams[QPOS].data[0]
        env.data.qvel[:] = ep.streams[QVEL].data[0]
        mujoco.mj_forward(env.model, env.data)
        controller.reset()
        start = mujoco.MjData(env.model)
        mujoco.mj_copyData(start, env.model, env.data)
        ctrls.clear()
        t0, w0, c0 = env.time, time.perf_counter(), time.process_time()
        result = None
        for action in ep.streams[ACTION].data:
            result = controller.act(action, dt)
            if not result.ok:  # open loop, a replay may end early; its time still counts
                break
        wall += time.perf_counter() - w0
        cpu += time.process_time() - c0
        sim_s += env.time - t0
        status.append(result.status if result is not None else "empty")
        data = mujoco.MjData(env.model)
        mujoco.mj_copyData(data, env.model, start)
        w0 = time.perf_counter()
        for u in ctrls:
            data.ctrl[:] = u
            for _ in range(per_tick):
                mujoco.mj_step(env.model, data)
        raw_wall += time.perf_counter() - w0
        raw_sim += len(ctrls) * per_tick * env.model.opt.timestep
    controller.on_tick.clear()
    return {"episodes": len(episodes), "replay_status": status, "sim_s": sim_s, "wall_s": wall,
            "rtf": sim_s / wall if wall else None, "cpu_s": cpu, "cpu_rtf": sim_s / cpu if cpu else None,
            "raw_rtf": raw_sim / raw_wall if raw_wall else None}  # fmt: skip


def bench_task(task: str, profile: str, trials: int, root: Path) -> dict:
    cfg = load(task, profile, trials)
    paths = ArtifactPaths(root, task)
    w0 = time.perf_counter()
    source_demo.run(cfg, paths)
    annotate_skills.run(cfg, paths)
    prep_s = time.perf_counter() - w0
    out = root / task / "bench_trials"
    prepare_trials_dir(out, "benchmark")
    build = functools.partial(generate_demos.build_runner, cfg, str(paths.annotate_skills.skills),
                              str(paths.annotate_skills.episode))  # fmt: skip
    build_cpu = 0.0

    def make():
        nonlocal build_cpu
        c0 = time.process_time()
        runner = build()
        build_cpu += time.process_time() - c0
        return runner

    cpu0, w0 = time.process_time(), time.perf_counter()
    results = run_trials(make, out, cfg.generate_demos)
    cpu_min, wall = (time.process_time() - cpu0) / 60.0, time.perf_counter() - w0
    accepted_files = [trial_mcap(out, i) for i in sorted(results) if results[i].accepted][:REPLAYS]
    bare = bare_controller(cfg, accepted_files)
    rs = [results[i] for i in sorted(results)]
    accepted = sum(r.accepted for r in rs)
    sim_s = sum(r.sim_s for r in rs)
    trial_wall = sum(r.wall_s for r in rs)
    physics = sum(r.physics_wall_s for r in rs)
    failures: dict[str, int] = {}
    for r in rs:
        if not r.accepted:
            failures[r.reason] = failures.get(r.reason, 0) + 1
    gen_rtf = sim_s / trial_wall
    # The same ratio in CPU time (the trials' process time, the runner's construction left out as
    # the wall figure leaves it out): on a machine shared with other jobs, the wall ratio compares
    # two phases run under different load (0.67-1.29 across one run's tasks, beside 4 other
    # processes on 2 cores), CPU time is what each phase itself spent.
    gen_cpu_rtf = sim_s / (cpu_min * 60.0 - build_cpu)
    return {
        "trials": len(rs),
        "accepted": accepted,
        "success_rate": accepted / len(rs),
        "demos_per_cpu_min": accepted / cpu_min,
        "physics_share": physics / trial_wall,
        "efficiency": gen_rtf / bare["rtf"] if bare["rtf"] else None,
        "efficiency_cpu": gen_cpu_rtf / bare["cpu_rtf"] if bare["cpu_rtf"] else None,
        "generation_rtf": gen_rtf,
        "sim_s_per_trial": sim_s / len(rs),
        "wall_s_per_trial": trial_wall / len(rs),
        "wall_s_total": wall,
        "failures": failures,
        "source_and_annotate_wall_s": prep_s,
        "bare_controller": bare,
        "raw_physics_rtf": bare["raw_rtf"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", default=",".join(sorted(p.stem for p in TASKS_DIR.glob("*.yaml"))))
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--profile", default="default")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "generate.json"))
    args = ap.parse_args()
    tasks: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="hoiforge-bench-") as tmp:
        for task in args.tasks.split(","):
            try:
                tasks[task] = bench_task(task, args.profile, args.trials, Path(tmp))
            except Exception as exc:  # a task without a working source demo is reported, not fatal
                traceback.print_exc()
                tasks[task] = {"error": f"{type(exc).__name__}: {exc}".splitlines()[0]}
            r = tasks[task]
            if "error" in r:
                print(f"{task:24s} error: {r['error']}")
            else:
                print(f"{task:24s} {r['accepted']:3d}/{r['trials']:<3d} success {r['success_rate']:.0%}  "
                      f"{r['demos_per_cpu_min']:.1f} demos/CPU-min  physics {r['physics_share']:.0%}  "
                      f"efficiency {r['efficiency']:.2f} (CPU {r['efficiency_cpu']:.2f})  "
                      f"({r['failures']})")  # fmt: skip
    ok = [r for r in tasks.values() if "error" not in r]
    summary = {
        "tasks_ok": len(ok),
        "min_success_rate": min((r["success_rate"] for r in ok), default=None),
        "min_efficiency": min((r["efficiency"] for r in ok), default=None),
        "min_efficiency_cpu": min((r["efficiency_cpu"] for r in ok), default=None),
        "targets": {"success_rate": 0.8, "efficiency": 0.75},
    }
    path = write_result(args.out, {"benchmark": "generate", "profile": args.profile, "trials": args.trials,
                                   "tasks": tasks, "summary": summary})  # fmt: skip
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
