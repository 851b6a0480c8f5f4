"""generate_demos: HumanoidMimicGen data generation from the annotated source demo, in
physics, resumable and shardable; writes the accepted demos (MCAP with camera frames), a
LeRobot v3 dataset, stats.json and a per-trial plot.

    python -m stages.generate_demos task=box_lift profile=smoke
    python -m stages.generate_demos generate_demos.shard=1 generate_demos.num_shards=4
"""

from __future__ import annotations

import functools

from pipeline.artifacts.atomic import remove_path
from pipeline.artifacts.errors import require_file
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.dataset.writer import EpisodeOutput, make_env, write_dataset
from pipeline.errors import HoiforgeError
from pipeline.generate.config import shaping_settings
from pipeline.generate.run import (
    prepare_trials_dir,
    run_trials,
    select_accepted,
    trial_digest,
    trial_mcap,
)
from pipeline.generate.runner import build_runner
from pipeline.generate.stats import failure_counts, write_stats
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    gen, out = cfg.generate_demos, paths.generate_demos
    skills = require_file(paths.annotate_skills.skills, "skills.json (run annotate_skills)")
    source = require_file(paths.annotate_skills.episode, "annotated source demo (run annotate_skills)")
    prepare_trials_dir(out.trials, trial_digest(cfg, skills))
    results = run_trials(functools.partial(build_runner, cfg, str(skills), str(source)), out.trials, gen)
    if gen.num_shards > 1:  # the merge is a run with num_shards=1: it also runs any trial a shard left
        done = sum(r.accepted for i, r in results.items() if i % gen.num_shards == gen.shard)
        print(f"generate_demos {cfg.task.name}: shard {gen.shard}/{gen.num_shards} has {done} accepted trials; "
              f"merge with generate_demos.num_shards=1")  # fmt: skip
        return
    chosen, considered = select_accepted(results, gen.num_demos)
    trials = [results[i] for i in considered]
    if not chosen:  # nothing to make a dataset of: the statistics say why, the stage fails
        for stale in (out.episodes, out.dataset):
            remove_path(stale)
        write_stats(cfg, out, trials, [], shaping_settings(gen), {})
        raise HoiforgeError(
            f"generate_demos {cfg.task.name}: no trial accepted in {len(considered)} "
            f"(failures in {out.stats}); no dataset written"
        )
    render = write_dataset(
        functools.partial(make_env, cfg),
        [trial_mcap(out.trials, i) for i in chosen],
        out.dataset,
        paths.dataset_repo_id("generate_demos"),
        gen.render,
        cfg.sim.dataset_hz,
        cfg.task.prompts,
        workers=gen.num_workers,
        episodes=EpisodeOutput(out.episodes, out.episode),
        desc="render demos",
    )
    write_stats(cfg, out, trials, chosen, shaping_settings(gen), render)
    print(
        f"generate_demos {cfg.task.name}: {len(chosen)}/{gen.num_demos} accepted in {len(trials)} trials "
        f"({dict(failure_counts(trials))})"
    )


if __name__ == "__main__":
    run_stage("generate_demos", run)
