"""scene_check: build the task scene, randomize it per seed, and hold the home pose in
physics. Writes one MCAP episode per seed, metrics.json and a pelvis-height plot.

    python -m stages.scene_check task=push_button profile=smoke
"""

from __future__ import annotations

import dataclasses
import time

from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path, write_json_atomic, write_text_atomic
from pipeline.artifacts.mcap_episode import EpisodeWriter
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.record import recorded_config
from pipeline.config.schema import RootConfig
from pipeline.control.pd import JointPD
from pipeline.control.stand import run_stand
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import StateRecorder, episode_meta
from pipeline.sim.scene import build_scene
from pipeline.task.success import SuccessEvaluator
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    sc, out = cfg.scene_check, paths.scene_check
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    pd = JointPD(scene, cfg.robot.stand_gains)
    evaluator = SuccessEvaluator(scene)
    cfg_dict = recorded_config(cfg)
    episodes, plot_rows, wall, physics = [], ["episode,t,pelvis_z"], 0.0, 0.0
    with atomic_path(out.episodes) as tmp_dir:
        tmp_dir.mkdir(parents=True)
        for i in tqdm(range(sc.episodes), desc=f"scene_check {cfg.task.name}", unit="ep"):
            seed = cfg.seed + i
            env.reset(seed)
            evaluator.reset(env.data)
            meta = episode_meta(env, cfg_dict, seed, extra={"stage": "scene_check"})
            target = tmp_dir / out.episode(i).name
            t0 = time.perf_counter()
            with EpisodeWriter(target, meta, mjcf=scene.xml) as writer:
                result = run_stand(
                    env,
                    pd,
                    sc.duration_s,
                    sc.min_pelvis_height,
                    sc.max_tilt_deg,
                    recorder=StateRecorder(writer, env),
                    on_state=lambda e: evaluator.update(e.data),
                )
                success = evaluator.result()
                meta.extra.update(stood=result.stood, success_ever=success.ever)
            wall += time.perf_counter() - t0
            physics += result.duration_s
            summary = dataclasses.asdict(result)
            summary.pop("pelvis_trace")
            episodes.append({"seed": seed, **summary, "success_ever": success.ever})
            plot_rows += [f"{i},{t:.3f},{z:.5f}" for t, z in result.pelvis_trace]
    write_text_atomic(out.plots, "\n".join(plot_rows) + "\n")
    write_json_atomic(out.metrics, {
        "task": cfg.task.name,
        "episodes": len(episodes),
        "stood_rate": sum(e["stood"] for e in episodes) / max(1, len(episodes)),
        "min_pelvis_height": min(e["min_pelvis_height"] for e in episodes),
        "max_tilt_deg": max(e["max_tilt_deg"] for e in episodes),
        "max_base_drift_m": max(e["base_drift_m"] for e in episodes),
        "success_ever_rate": sum(e["success_ever"] for e in episodes) / max(1, len(episodes)),
        "realtime_factor": physics / wall if wall > 0 else None,
        "per_episode": episodes,
    })  # fmt: skip
    fell = [e["seed"] for e in episodes if not e["stood"]]
    print(
        f"scene_check {cfg.task.name}: {len(episodes) - len(fell)}/{len(episodes)} stood"
        + (f" (fell: seeds {fell})" if fell else "")
    )


if __name__ == "__main__":
    run_stage("scene_check", run)
