"""Tracker benchmark: the train_tracker env's throughput against raw physics, a short training
run (distillation + PPO) and the tracking it gives, and the tracker as a controller against
the whole-body controller, all measured in one run.

- ``env_steps_per_s``: physics steps per wall second through the tracker env (16 envs, PD
  servos, observation, reward, termination, resets; policy inference excluded), paired in
  interleaved blocks with ``raw_steps_per_s``: bare ``mj_step`` on the same (servo) scene
  model. Target >= 0.5 x raw.
- ``samples_per_s``, ``train_wall_s``: PPO samples per wall second; the whole training
  (distillation set, distillation, PPO) wall time.
- ``sets``: train (fit check), held_out (generated demos not trained on) and, when the DiT has
  written samples, dit: clips, success_rate, mpkpe_mm, object_pos_err_cm, contact_f1 of whole
  clips tracked from their start; ``held_out_after_distill``: the same before PPO (after the
  distillation and its DAgger rounds; ``distill.dagger``: failures per round).
- ``controller_rtf``: simulated s per wall s of one clip tracked by the policy (batch 1,
  inference included) against ``wbc_rtf``, the whole-body controller replaying the same
  demo's recorded actions (benchmarks/generate.py's ``BareController``). Target >= 2x.

Writes benchmarks/results/tracker.json.

    python benchmarks/tracker.py [--clips 30] [--iterations 40] [--dagger-rounds 6] [--artifacts-root DIR]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks.generate import BareController  # noqa: E402
from benchmarks.paired import paired  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.paths import resolve  # noqa: E402
from pipeline.tracker.env import TrackerEnv  # noqa: E402
from pipeline.tracker.evaluate import evaluate_set  # noqa: E402
from pipeline.tracker.library import build_library, extra_set_folders  # noqa: E402
from pipeline.tracker.sampler import StartSampler  # noqa: E402
from pipeline.tracker.task import TrackingTask  # noqa: E402
from pipeline.tracker.train import Trainer  # noqa: E402


def _config(task: str, root: Path, clips: int, iterations: int, epochs: int, eval_clips: int, dagger: int):
    overrides = [f"task={task}", f"artifacts_root={root}", f"train_tracker.references.max_clips={clips}",
                 f"train_tracker.distill.dagger_rounds={dagger}", "train_tracker.distill.dagger_steps=150",
                 f"train_tracker.ppo.iterations={iterations}", f"train_tracker.distill.epochs={epochs}",
                 f"train_tracker.eval.clips={eval_clips}", f"train_tracker.eval.train_clips={eval_clips}",
                 "train_tracker.num_threads=1"]  # fmt: skip
    cfg, choices = compose(overrides, return_choices=True)
    return validate(cfg, "conf/", choices=choices, overrides=overrides)


def throughput(lib, tc, blocks: int = 8, steps: int = 5) -> dict:
    env = TrackerEnv(lib.scene, lib.kin, lib.sets["train"], tc, tc.num_envs, tc.policy_hz)
    task = TrackingTask(env, tc, lib.bps, StartSampler([len(c) for c in env.clips], lib.dt, tc.sampler, 0))
    task.reset_all()
    rng = np.random.default_rng(0)
    work = steps * env.num_envs * env.decimation  # physics steps per block, both sides
    raw = mujoco.MjData(env.base_model)
    clip = env.clips[0]

    def candidate():
        for _ in range(steps):
            task.step(0.1 * rng.standard_normal((env.num_envs, env.act_dim)))

    def baseline():
        mujoco.mj_resetData(env.base_model, raw)
        raw.qpos[:] = clip.qpos[0]
        raw.ctrl[env.motor_ids] = clip.qpos[0, env.qpos_adr]
        mujoco.mj_step(env.base_model, raw, nstep=work)

    r = paired(candidate, baseline, blocks=blocks, warmup=1, work=work)
    return {"env_steps_per_s": r["candidate"]["per_s"], "raw_steps_per_s": r["baseline"]["per_s"],
            "env_policy_steps_per_s": r["candidate"]["per_s"] / env.decimation,
            "env_to_raw": r["ratio"], "env_to_raw_iqr": r["ratio_iqr"], "env_to_raw_cpu": r["ratio_cpu"],
            "num_envs": env.num_envs, "blocks": r["blocks"]}  # fmt: skip


def controller_speed(cfg, lib, ac, episode: Path, clip) -> dict:
    """One held-out demo: the tracker (batch 1, inference included) and the whole-body controller."""
    tc = cfg.train_tracker
    env = TrackerEnv(lib.scene, lib.kin, [clip], tc, 1, tc.policy_hz)
    env.place(0, 0, 0)
    from pipeline.tracker.observations import observe

    t0 = time.perf_counter()
    for _ in range(len(clip) - 1):
        obs = observe(env, env.read(), tc, lib.bps)
        with torch.no_grad():
            a = ac.act_mean(torch.from_numpy(obs)).numpy().astype(np.float64)
        env.step_physics(a)
    tracker_wall = time.perf_counter() - t0
    bare = BareController(cfg)
    sim, wall, _cpu = bare.replay(episode)
    tracker_rtf = (len(clip) - 1) * lib.dt / tracker_wall
    return {"clip": clip.name, "controller_rtf": tracker_rtf, "wbc_rtf": sim / wall,
            "controller_speedup": tracker_rtf / (sim / wall)}  # fmt: skip


def _strip(m: dict) -> dict:
    return {k: v for k, v in m.items() if k != "per_clip"}


def bench(task: str, root: Path, clips: int, iterations: int, epochs: int, eval_clips: int, dagger: int) -> dict:
    torch.set_num_threads(1)
    cfg = _config(task, root, clips, iterations, epochs, eval_clips, dagger)
    tc = cfg.train_tracker
    root = resolve(cfg.artifacts_root)
    episodes = getattr(ArtifactPaths(root, task), tc.references.source_stage).episodes
    t0 = time.perf_counter()
    lib = build_library(cfg, episodes, extra_set_folders(tc, root))
    load_s = time.perf_counter() - t0
    speed = throughput(lib, tc)
    distilled: dict = {}
    with tempfile.TemporaryDirectory(prefix="hoiforge-tracker-") as tmp:
        trainer = Trainer(lib, tc, cfg.seed, Path(tmp) / "checkpoint.pt", None, "bench")
        t0 = time.perf_counter()

        def after(ac):  # what distillation alone gives (its wall time is not training's)
            e0 = time.perf_counter()
            distilled.update(evaluate_set(ac, lib, lib.sets["held_out"], tc))
            distilled["eval_s"] = time.perf_counter() - e0

        result = trainer.run(resume=False, after_distill=after)
        train_wall = time.perf_counter() - t0 - distilled.get("eval_s", 0.0)
    sets = {name: _strip(evaluate_set(result.ac, lib, c, tc, set_name=name)) for name, c in lib.sets.items()}
    held = lib.sets["held_out"][0]
    ctl = controller_speed(cfg, lib, result.ac, episodes / held.name, held)
    return {
        "task": task,
        **speed,
        "samples_per_s": result.ppo["samples_per_s"],
        "train_wall_s": train_wall,
        "ppo": {k: result.ppo[k] for k in ("iterations", "samples", "wall_s")},
        "distill": result.distill,
        "library_load_s": load_s,
        "held_out_after_distill": _strip(distilled),  # distillation + DAgger, before PPO
        "sets": sets,
        **ctl,
        "dit_samples": "dit" in lib.sets,
        "targets": {
            "env_to_raw": 0.5,
            "held_out_success": 0.9,
            "dit_success": 0.6,
            "held_out_mpkpe_mm": 50,
            "controller_speedup": 2.0,
        },
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="box_lift")
    ap.add_argument("--clips", type=int, default=30, help="episodes read (every 3rd held out)")
    ap.add_argument("--iterations", type=int, default=40, help="PPO iterations")
    ap.add_argument("--epochs", type=int, default=10, help="distillation epochs")
    ap.add_argument("--eval-clips", type=int, default=10, help="clips tracked per set")
    ap.add_argument("--dagger-rounds", type=int, default=6, help="DAgger rounds after the distillation")
    ap.add_argument("--artifacts-root", default="artifacts", help="where <task>/generate_demos/episodes are")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "tracker.json"))
    args = ap.parse_args()
    r = bench(
        args.task,
        Path(args.artifacts_root),
        args.clips,
        args.iterations,
        args.epochs,
        args.eval_clips,
        args.dagger_rounds,
    )
    h = r["sets"]["held_out"]
    print(f"{args.task}: env {r['env_steps_per_s']:.0f} physics steps/s vs raw {r['raw_steps_per_s']:.0f} "
          f"(ratio {r['env_to_raw']:.2f}); PPO {r['samples_per_s']:.0f} samples/s; held-out success "
          f"{h['success_rate']:.2f} (after distillation {r['held_out_after_distill']['success_rate']:.2f}), MPKPE "
          f"{h['mpkpe_mm']:.0f} mm; tracker RTF {r['controller_rtf']:.2f} vs whole-body controller "
          f"{r['wbc_rtf']:.2f}")  # fmt: skip
    path = write_result(args.out, {"benchmark": "tracker", **r})
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
