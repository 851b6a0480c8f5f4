"""Generation benchmark: HumanoidMimicGen trials per task, next to the bare controller and raw
physics measured in the same run.

For each task: run its scripted source demo and the annotation into a scratch artifacts root,
then ``--trials`` generation trials (trial indices 0..N-1, the stage's own seeds; no camera
rendering, which only accepted demos need and the stage reports separately). Right after each
accepted trial, the bare controller replays its recorded hybrid actions from its recorded
initial state (the same walks, reaches and grasps through the facade, without IK, planning,
collision checks, recording or success checks): its real-time factor is the cost of
controlled physics for the same motions, measured under the same load, and raw ``mj_step``
replaying its controls gives physics throughput.

``efficiency`` = generation's simulated seconds per wall second / the bare controller's
real-time factor (1.0: planning, IK, collision checks and recording cost nothing);
``efficiency_cpu`` is the same ratio in process CPU time, which other jobs on the machine do
not skew. Each accepted trial and its replay are one pair (``benchmarks/paired.py``):
``efficiency_paired`` is the median over those pairs with its IQR and the number of pairs.
Writes benchmarks/results/generate.json.

    python benchmarks/generate.py [--tasks box_lift,push_button] [--trials 10] [--profile default]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

from benchmarks.paired import summarize_pairs  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.mcap_episode import read_episode  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.control.facade.config import ControllerConfig  # noqa: E402
from pipeline.control.facade.controller import WholeBodyController  # noqa: E402
from pipeline.generate.run import prepare_trials_dir, run_one, trial_mcap  # noqa: E402
from pipeline.generate.runner import build_runner  # noqa: E402
from pipeline.paths import TASKS_DIR  # noqa: E402
from pipeline.sim.env import SimEnv  # noqa: E402
from pipeline.sim.recorder import ACTION, QPOS, QVEL  # noqa: E402
from pipeline.sim.scene import build_scene  # noqa: E402
from pipeline.skills.annotate import annotate_source  # noqa: E402
from pipeline.sources.demo import record_source_demo  # noqa: E402


def load(task: str, profile: str, trials: int):
    overrides = [f"task={task}", f"profile={profile}", f"generate_demos.num_demos={trials}",
                 f"generate_demos.max_trials={trials}", "generate_demos.num_workers=1"]  # fmt: skip
    cfg, choices = compose(overrides, return_choices=True)
    return validate(cfg, "conf/", choices=choices, overrides=overrides)


class BareController:
    """The facade alone replaying an accepted trial's recorded hybrid actions (the same walks,
    stances, reaches and grasps, at the dataset rate) from its recorded initial state: no IK,
    planning, collision checks, recording or success checks. ``totals`` sums its real-time
    factor's parts and raw mj_step's on the same controls over the replays (the same motion mix
    as generation, so efficiency compares like with like; a separate walk-and-stand reference
    favoured tasks that mostly stand)."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.env = SimEnv(build_scene(cfg.robot, cfg.task, cfg.sim))
        self.controller = WholeBodyController(self.env, ControllerConfig.of(cfg))
        self.totals = {"episodes": 0, "sim_s": 0.0, "wall_s": 0.0, "cpu_s": 0.0, "raw_sim_s": 0.0,
                       "raw_wall_s": 0.0}  # fmt: skip
        self.status: list[str] = []

    def replay(self, path: Path) -> tuple[float, float, float]:
        """Replay one accepted trial: its (simulated s, wall s, CPU s)."""
        env, controller, cfg, tot = self.env, self.controller, self.cfg, self.totals
        ctrls: list[np.ndarray] = []
        controller.on_tick[:] = [lambda e: ctrls.append(e.data.ctrl.copy())]
        per_tick = max(1, round(cfg.sim.physics_hz / cfg.sim.control_hz))
        dt = 1.0 / cfg.sim.dataset_hz
        ep = read_episode(path)
        env.reset(ep.meta.seed)  # the trial's fixture layout
        env.data.qpos[:] = ep.streams[QPOS].data[0]
        env.data.qvel[:] = ep.streams[QVEL].data[0]
        mujoco.mj_forward(env.model, env.data)
        controller.reset()
        start = mujoco.MjData(env.model)
        mujoco.mj_copyData(start, env.model, env.data)
        t0, w0, c0 = env.time, time.perf_counter(), time.process_time()
        result = None
        for action in ep.streams[ACTION].data:
            result = controller.act(action, dt)
            if not result.ok:  # open loop, a replay may end early; its time still counts
                break
        wall, cpu, sim = time.perf_counter() - w0, time.process_time() - c0, env.time - t0
        tot["wall_s"] += wall
        tot["cpu_s"] += cpu
        tot["sim_s"] += sim
        self.status.append(result.status if result is not None else "empty")
        data = mujoco.MjData(env.model)
        mujoco.mj_copyData(data, env.model, start)
        w0 = time.perf_counter()
        for u in ctrls:
            data.ctrl[:] = u
            for _ in range(per_tick):
                mujoco.mj_step(env.model, data)
        tot["raw_wall_s"] += time.perf_counter() - w0
        tot["raw_sim_s"] += len(ctrls) * per_tick * env.model.opt.timestep
        tot["episodes"] += 1
        controller.on_tick.clear()
        return sim, wall, cpu

    def summary(self) -> dict:
        t = self.totals
        return {"episodes": t["episodes"], "replay_status": self.status, "sim_s": t["sim_s"], "wall_s": t["wall_s"],
                "rtf": t["sim_s"] / t["wall_s"] if t["wall_s"] else None, "cpu_s": t["cpu_s"],
                "cpu_rtf": t["sim_s"] / t["cpu_s"] if t["cpu_s"] else None,
                "raw_rtf": t["raw_sim_s"] / t["raw_wall_s"] if t["raw_wall_s"] else None}  # fmt: skip


def bench_task(task: str, profile: str, trials: int, root: Path) -> dict:
    cfg = load(task, profile, trials)
    paths = ArtifactPaths(root, task)
    w0 = time.perf_counter()
    record_source_demo(cfg, paths)
    annotate_source(cfg, paths)
    prep_s = time.perf_counter() - w0
    out = root / task / "bench_trials"
    prepare_trials_dir(out, "benchmark")
    runner = build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))
    bare = BareController(cfg)
    # Trials in index order as the stage runs them (one worker), each accepted one replayed by
    # the bare controller right after it: both phases run under the same load, so the ratio is
    # generation's own overhead on a machine that other jobs share (measured three replays after
    # all trials, one run's box_lift_floor came out at 0.73 and the next at 0.81).
    results, trial_wall, trial_cpu, wall0 = [], 0.0, 0.0, time.perf_counter()
    pairs: dict[str, list[float]] = {"gen": [], "bare": [], "gen_cpu": [], "bare_cpu": []}
    for i in tqdm(range(trials), desc=f"benchmark {task}", unit="trial"):
        w, c = time.perf_counter(), time.process_time()
        r = run_one(runner, out, i, cfg.generate_demos.keep_rejected)
        wall, cpu = time.perf_counter() - w, time.process_time() - c
        trial_wall += wall
        trial_cpu += cpu
        results.append(r)
        if r.accepted:
            sim, bare_wall, bare_cpu = bare.replay(trial_mcap(out, i))
            if sim > 0:
                pairs["gen"].append(r.sim_s / wall)
                pairs["gen_cpu"].append(r.sim_s / cpu)
                pairs["bare"].append(sim / bare_wall)
                pairs["bare_cpu"].append(sim / bare_cpu)
    wall = time.perf_counter() - wall0
    base = bare.summary()
    accepted = sum(r.accepted for r in results)
    sim_s = sum(r.sim_s for r in results)
    physics = sum(r.physics_wall_s for r in results)
    failures: dict[str, int] = {}
    for r in results:
        if not r.accepted:
            failures[r.reason] = failures.get(r.reason, 0) + 1
    gen_rtf = sim_s / trial_wall
    gen_cpu_rtf = sim_s / trial_cpu  # the trials' own process time (no runner construction)
    paired = summarize_pairs(pairs["gen"], pairs["bare"], pairs["gen_cpu"], pairs["bare_cpu"])
    return {
        "trials": len(results),
        "accepted": accepted,
        "success_rate": accepted / len(results),
        "demos_per_cpu_min": accepted / (trial_cpu / 60.0),
        "physics_share": physics / trial_wall,
        "efficiency": gen_rtf / base["rtf"] if base["rtf"] else None,
        "efficiency_cpu": gen_cpu_rtf / base["cpu_rtf"] if base["cpu_rtf"] else None,
        # per accepted trial: its real-time factor / its bare replay's (median, IQR, pairs)
        "efficiency_paired": paired["ratio"],
        "efficiency_paired_iqr": paired["ratio_iqr"],
        "efficiency_paired_cpu": paired.get("ratio_cpu"),
        "efficiency_paired_cpu_iqr": paired.get("ratio_cpu_iqr"),
        "paired_trials": paired["blocks"],
        "generation_rtf": gen_rtf,
        "sim_s_per_trial": sim_s / len(results),
        "wall_s_per_trial": trial_wall / len(results),
        "wall_s_total": wall,
        "failures": failures,
        "source_and_annotate_wall_s": prep_s,
        "bare_controller": base,
        "raw_physics_rtf": base["raw_rtf"],
    }


def _fmt(x) -> str:
    """Two decimals for a figure or a [low, high] range (None: none measured)."""
    if x is None:
        return "-"
    return "-".join(f"{v:.2f}" for v in x) if isinstance(x, list) else f"{x:.2f}"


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
                      f"efficiency {r['efficiency']:.2f} (CPU {r['efficiency_cpu']:.2f}; paired "
                      f"{_fmt(r['efficiency_paired'])}, IQR {_fmt(r['efficiency_paired_iqr'])}, "
                      f"{r['paired_trials']} pairs)  "
                      f"({r['failures']})")  # fmt: skip
    ok = [r for r in tasks.values() if "error" not in r]
    summary = {
        "tasks_ok": len(ok),
        "min_success_rate": min((r["success_rate"] for r in ok), default=None),
        "min_efficiency": min((r["efficiency"] for r in ok), default=None),
        "min_efficiency_cpu": min((r["efficiency_cpu"] for r in ok), default=None),
        "min_efficiency_paired": min((r["efficiency_paired"] for r in ok if r["efficiency_paired"]), default=None),
        "targets": {"success_rate": 0.8, "efficiency": 0.75},
    }
    path = write_result(args.out, {"benchmark": "generate", "profile": args.profile, "trials": args.trials,
                                   "tasks": tasks, "summary": summary})  # fmt: skip
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
