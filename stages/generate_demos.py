"""generate_demos: HumanoidMimicGen data generation from the annotated source demo, in
physics, resumable and shardable; writes the accepted demos (MCAP with camera frames), a
LeRobot v3 dataset, stats.json and a per-trial plot.

    python -m stages.generate_demos task=box_lift profile=smoke
    python -m stages.generate_demos generate_demos.shard=1 generate_demos.num_shards=4
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
from collections import Counter

from omegaconf import OmegaConf

from pipeline.artifacts.atomic import remove_path, write_json_atomic, write_text_atomic
from pipeline.artifacts.errors import require_file
from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.artifacts.skills_file import read_skills
from pipeline.config.schema import RootConfig
from pipeline.errors import HoiforgeError
from pipeline.generate.adapt import plans_from_skills
from pipeline.generate.config import shaping_settings
from pipeline.generate.dataset import write_dataset
from pipeline.generate.run import config_digest, prepare_trials_dir, run_trials, select_accepted, trial_mcap
from pipeline.generate.trial import REASONS, TrialRunner
from pipeline.sim.env import SimEnv
from pipeline.sim.scene import build_scene
from pipeline.task.dag import build_dag
from stages.runner import run_stage


def make_env(cfg: RootConfig) -> SimEnv:
    return SimEnv(build_scene(cfg.robot, cfg.task, cfg.sim))


def build_runner(cfg: RootConfig, skills_path: str, source_path: str) -> TrialRunner:
    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    env.reset(None)
    doc = read_skills(skills_path)
    dag = build_dag(cfg.task.skills, f"tasks/{cfg.task.name}.yaml")
    source = read_episode(source_path)
    checker = None
    if cfg.generate_demos.collision_check:
        from pipeline.control.collision.checker import CollisionChecker

        entities = {n: e.subtree_body_ids for n, e in scene.entities.items()}
        # The walk slides the current pose along the path: only the world can collide with it.
        world_only = dataclasses.replace(cfg.control.collision, self_collision=False)
        checker = CollisionChecker(scene.model, scene.robot.body_ids, world_only, entities, env.data)
    return TrialRunner(env, cfg, cfg.generate_demos, plans_from_skills(doc), dag,
                       source.streams["/action"], cfg.sim.state_hz, checker,
                       source.streams.get("/state/qpos"))  # fmt: skip


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    gen, out = cfg.generate_demos, paths.generate_demos
    skills = require_file(paths.annotate_skills.skills, "skills.json (run annotate_skills)")
    source = require_file(paths.annotate_skills.episode, "annotated source demo (run annotate_skills)")
    shaping = shaping_settings(gen)
    full = OmegaConf.to_container(OmegaConf.structured(cfg))
    model_hash = build_scene(cfg.robot, cfg.task, cfg.sim).model_hash
    skills_hash = hashlib.sha256(skills.read_bytes()).hexdigest()
    digest = config_digest({"generate": shaping, **{k: full[k] for k in ("task", "robot", "sim", "control")},
                            "skills": skills_hash, "model": model_hash})  # fmt: skip
    prepare_trials_dir(out.trials, digest)
    make_runner = functools.partial(build_runner, cfg, str(skills), str(source))
    results = run_trials(make_runner, out.trials, gen)
    if gen.num_shards > 1:  # the merge is a run with num_shards=1: it also runs any trial a shard left
        done = sum(r.accepted for i, r in results.items() if i % gen.num_shards == gen.shard)
        print(f"generate_demos {cfg.task.name}: shard {gen.shard}/{gen.num_shards} has {done} accepted trials; "
              f"merge with generate_demos.num_shards=1")  # fmt: skip
        return
    chosen, considered = select_accepted(results, gen.num_demos)
    if not chosen:  # nothing to make a dataset of: the statistics say why, the stage fails
        for stale in (out.episodes, out.dataset):
            remove_path(stale)
        _write_stats(cfg, out, [results[i] for i in considered], [], shaping, {})
        raise HoiforgeError(
            f"generate_demos {cfg.task.name}: no trial accepted in {len(considered)} "
            f"(failures in {out.stats}); no dataset written"
        )
    render = write_dataset(
        functools.partial(make_env, cfg),
        [trial_mcap(out.trials, i) for i in chosen],
        out.episodes,
        out.episode,
        out.dataset,
        paths.dataset_repo_id("generate_demos"),
        gen.render,
        cfg.sim.dataset_hz,
        cfg.task.prompts,
        workers=gen.num_workers,
    )
    _write_stats(cfg, out, [results[i] for i in considered], chosen, shaping, render)
    reasons = Counter(r.reason for r in (results[i] for i in considered) if not r.accepted)
    trials = [results[i] for i in considered]
    print(
        f"generate_demos {cfg.task.name}: {len(chosen)}/{gen.num_demos} accepted in {len(trials)} trials "
        f"({dict(reasons)})"
    )


def _write_stats(cfg: RootConfig, out, trials: list, chosen: list[int], shaping: dict, render: dict) -> None:
    gen = cfg.generate_demos
    reasons = Counter(r.reason for r in trials if not r.accepted)
    sim_s = sum(r.sim_s for r in trials)
    wall = sum(getattr(r, "wall_s", 0.0) or 0.0 for r in trials)
    physics = sum(r.physics_wall_s for r in trials)
    n_ok = max(1, len(chosen))
    write_json_atomic(out.stats, {
        "task": cfg.task.name,
        "requested": gen.num_demos,
        "accepted": len(chosen),
        "attempts": len(trials),
        "generation_success_rate": len(chosen) / max(1, len(trials)),
        "failures": {r: reasons.get(r, 0) for r in REASONS},
        "sim_s_per_accepted": sim_s / n_ok,
        "wall_s_per_accepted": wall / n_ok,
        "physics_share": physics / wall if wall else None,
        "sim_s_per_wall_s": sim_s / wall if wall else None,
        **render,
        "ablations": {k: shaping[k] for k in ("motion_noise", "collision_check", "locomotion_interleaving")}
        | {"init_noise": shaping["init_noise"]},
    })  # fmt: skip
    rows = ["trial,accepted,sim_s,reason"] + [f"{r.trial},{int(r.accepted)},{r.sim_s:.2f},{r.reason}" for r in trials]
    write_text_atomic(out.plots, "\n".join(rows) + "\n")


if __name__ == "__main__":
    run_stage("generate_demos", run)
