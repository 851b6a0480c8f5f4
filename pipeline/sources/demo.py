"""The task's one source demonstration (``source_demo``): the task's ``demo:`` script run in
physics by the controller facade (``scripted``; it must succeed on the nominal layout), a
retargeted motion (``npz``) or a dataset episode (``lerobot``); imports are kinematic."""

from __future__ import annotations

from pipeline.artifacts.atomic import atomic_path, write_json_atomic
from pipeline.artifacts.episode import EpisodeMeta
from pipeline.artifacts.mcap_episode import read_episode_meta, write_episode
from pipeline.config.record import recorded_config
from pipeline.errors import HoiforgeError
from pipeline.paths import resolve
from pipeline.sim.env import SimEnv
from pipeline.sim.scene import build_scene
from pipeline.sources.lerobot_episode import import_lerobot_episode
from pipeline.sources.npz_motion import load_motion, motion_to_episode
from pipeline.sources.scripted import run_demo

# The config a source episode records (its stage's dvc.yaml params).
PARAMS = ("artifacts_root", "task", "robot", "sim", "control", "source_demo")


def record_source_demo(cfg, paths) -> dict:
    """Write ``paths.source.episode`` and its ``metrics.json`` for ``cfg.source_demo``; returns
    the metrics (the summary of what was written)."""
    sd, out = cfg.source_demo, paths.source
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    params = recorded_config(cfg, PARAMS)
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
    return summary
