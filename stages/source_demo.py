"""source_demo: the task's one source demonstration, as artifacts/<task>/source/episode.mcap.

``source_demo.kind`` selects it: ``scripted`` (the task's ``demo:`` script run in physics by
the controller facade; the stage fails unless it succeeds on the nominal layout), ``npz`` (a
retargeted motion) or ``lerobot`` (a dataset episode); imports are kinematic.

    python -m stages.source_demo task=push_button
"""

from __future__ import annotations

from pipeline.artifacts.atomic import atomic_path, write_json_atomic
from pipeline.artifacts.episode import EpisodeMeta
from pipeline.artifacts.mcap_episode import read_episode_meta, write_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.errors import HoiforgeError
from pipeline.paths import resolve
from pipeline.sim.env import SimEnv
from pipeline.sim.scene import build_scene
from pipeline.sources.lerobot_episode import import_lerobot_episode
from pipeline.sources.npz_motion import load_motion, motion_to_episode
from pipeline.sources.scripted import run_demo
from stages.runner import run_stage, stage_params

PARAMS = ("artifacts_root", "task", "robot", "sim", "control", "source_demo")


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    sd, out = cfg.source_demo, paths.source
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    params = stage_params(cfg, PARAMS)
    summary: dict = {"task": cfg.task.name, "kind": sd.kind}
    if sd.kind == "scripted":
        with atomic_path(out.episode) as tmp:
            result = run_demo(env, cfg, tmp, params, sd.seed)
            if not result.success:
                raise HoiforgeError(
                    f"tasks/{cfg.task.name}.yaml: scripted source demo failed ({result.status}): "
                    f"{result.reason or 'task predicate never held'}"
                )
        summary |= {"success": True, "duration_s": result.duration_s,
                    "phases": [{k: p[k] for k in ("label", "kind", "start_frame", "end_frame")}
                               for p in result.phases]}  # fmt: skip
    else:
        meta = EpisodeMeta(task=cfg.task.name, seed=-1, config=params, model_hash=scene.model_hash,
                           rates={"state_hz": cfg.sim.state_hz}, extra={"stage": "source_demo"})  # fmt: skip
        if sd.kind == "npz":
            episode = motion_to_episode(load_motion(resolve(sd.path)), scene, meta, sd.object)
        else:
            episode = import_lerobot_episode(resolve(sd.path), sd.episode_index, scene, meta)
        write_episode(out.episode, episode)
        summary |= {"success": None, "duration_s": float(episode.streams["/state/qpos"].t[-1])}
    meta = read_episode_meta(out.episode)
    summary["kinematic"] = meta.kinematic
    write_json_atomic(out.metrics, summary)
    print(f"source_demo {cfg.task.name}: {sd.kind} episode, {summary['duration_s']:.1f} s -> {out.episode}")


if __name__ == "__main__":
    run_stage("source_demo", run)
