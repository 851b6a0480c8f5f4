"""train_dit: train the SimGenHOI key-action DiT on the selected task's episodes
(``train_dit.source_stage``, generate_demos by default) plus ``train_dit.extra_sources`` (other
tasks: one model across tasks), evaluate it per task on held-out episodes against two
baselines, and write generated motions as kinematic MCAP episodes.

    python -m stages.train_dit task=box_lift        # after generate_demos task=box_lift
    python -m stages.train_dit train_dit.group=multitask \
        'train_dit.extra_sources=[{task: push_button, stage: generate_demos}]'

Outputs (artifacts/<train_dit.group>/train_dit/): checkpoint.pt, dvclive/ (loss curve),
metrics.json (summary), eval/<task>/metrics.json, eval/<task>/samples/*.mcap.
"""

from __future__ import annotations

import dataclasses

import torch

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.hoi.corpus import load_corpus
from pipeline.hoi.generator import check_sampling
from pipeline.hoi.heldout import evaluate_task, mean_rows
from pipeline.hoi.sources import train_sources
from pipeline.hoi.training import train
from pipeline.hoi.trainset import build_generator, checkpoint_fingerprint, data_summary, training_set
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    torch.manual_seed(cfg.seed)
    tc = cfg.train_dit
    out = ArtifactPaths(paths.root, tc.group).train_dit
    check_sampling(tc.sampling, tc.train.noise_max_fraction)
    sources = train_sources(cfg.task.name, tc.source_stage, tc.extra_sources)
    corpus = load_corpus(paths.root, sources, tc.data, cfg.robot, cfg.sim)
    ts = training_set(corpus, tc)
    gen = build_generator(corpus, ts.samples, tc)
    data_fp = ts.data_fp
    fp = checkpoint_fingerprint(tc, data_fp, cfg.seed)
    result = train(gen, ts.samples, tc.train, out.checkpoint, out.live, cfg.seed, fp)
    final = result.losses[-1][1] if result.losses else None
    print(f"train_dit: {result.steps} steps on {len(ts.samples)} windows (resumed at {result.resumed_from}), "
          f"loss {final}")  # fmt: skip
    train_info = {"steps": result.steps, "resumed_from": result.resumed_from, "windows": len(ts.samples)}
    summary = {
        "train": {**train_info, "final_loss": final, "wall_s": result.wall_s, "total_wall_s": result.total_wall_s},
        "sampling": dataclasses.asdict(tc.sampling),
        "postprocess": dataclasses.asdict(tc.postprocess),
        "data": data_summary(sources, corpus, data_fp),
        "tasks": {},
    }
    for name, td in corpus.items():
        task_metrics = evaluate_task(gen, td, ts.train_keys[name], tc, out)
        task_metrics["keyactions"] = mean_rows(ts.reports[name])
        write_json_atomic(out.task_metrics(name), task_metrics)
        summary["tasks"][name] = {k: task_metrics[k] for k in ("model", "nearest_neighbour", "mean_trajectory")}
        summary["tasks"][name]["compression_ratio"] = task_metrics["keyactions"].get("compression_ratio")
    write_json_atomic(out.metrics, summary)


if __name__ == "__main__":
    run_stage("train_dit", run)
