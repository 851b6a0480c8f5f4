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

import copy
import dataclasses
import hashlib
import time

import numpy as np
import torch

from pipeline.artifacts.atomic import atomic_path, write_json_atomic
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.hoi.bps import basis_points, bps_encode
from pipeline.hoi.corpus import load_corpus
from pipeline.hoi.dataset import Normalizer, TaskContext, key_sequence, samples_of
from pipeline.hoi.dit.configuration_dit import DitShape
from pipeline.hoi.evaluate import (
    EvalSetup,
    evaluate_motion,
    mean_trajectory,
    nearest_neighbour,
    physical_metrics,
)
from pipeline.hoi.generator import HoiGenerator, check_sampling
from pipeline.hoi.keyactions import extract_key_actions, report
from pipeline.hoi.kinematics import Kinematics, write_kinematic_episode
from pipeline.hoi.postprocess import KeyPostprocess
from pipeline.hoi.query import query_from_keys
from pipeline.hoi.retrieval import retrieved_keys
from pipeline.hoi.sources import train_sources
from pipeline.hoi.text import make_text_encoder
from pipeline.hoi.training import fingerprint, train
from stages.runner import run_stage


def _mean(rows: list[dict]) -> dict:
    return {k: float(np.nanmean([r[k] for r in rows])) for k in rows[0]} if rows else {}


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    torch.manual_seed(cfg.seed)
    tc = cfg.train_dit
    out = ArtifactPaths(paths.root, tc.group).train_dit
    check_sampling(tc.sampling)
    sources = train_sources(cfg.task.name, tc.source_stage, tc.extra_sources)
    corpus = load_corpus(paths.root, sources, tc.data, cfg.robot, cfg.sim)
    samples, reports, train_keys = [], {}, {}
    for name, td in corpus.items():
        keys = train_keys[name] = [key_sequence(s, tc.keyactions, tc.window.keys) for s in td.train]
        samples += [x for k in keys for x in samples_of(k, name, tc.window)]
        reports[name] = [report(s, extract_key_actions(s, tc.keyactions), tc.keyactions).to_dict() for s in td.train]
    encoder = make_text_encoder(tc.text.encoder, tc.text.dim)
    basis = basis_points(tc.bps.points, tc.bps.radius, tc.bps.seed)
    contexts = {n: TaskContext(n, td.prompts, encoder.encode(td.prompts), bps_encode(td.shape, basis))
                for n, td in corpus.items()}  # fmt: skip
    like = next(iter(corpus.values())).train[0]
    shape = DitShape(samples[0].x.shape[1], tc.window.keys, tc.text.dim, tc.bps.points)
    names = {"joint_names": like.joint_names, "keypoint_names": like.keypoint_names}
    norm = Normalizer.fit(samples, tc.data.normalize)
    gen = HoiGenerator(tc.model, tc.diffusion, tc.window, shape, norm, contexts, basis, names)
    data_fp = [(s.task, float(np.round(s.x.sum(), 6))) for s in samples]
    # What a checkpoint depends on; more steps (or another cadence) resume the same run.
    trained = dataclasses.asdict(tc) | {"eval": None, "sampling": None, "postprocess": None}
    kept = ("batch_size", "lr", "weight_decay", "grad_clip", "ema_decay", "lr_schedule", "warmup_steps", "min_lr_ratio")
    trained["train"] = {k: v for k, v in trained["train"].items() if k in kept}
    fp = fingerprint(trained, data_fp, cfg.seed)
    result = train(gen, samples, tc.train, out.checkpoint, out.live, cfg.seed, fp)
    final = result.losses[-1][1] if result.losses else None
    print(f"train_dit: {result.steps} steps on {len(samples)} windows (resumed at {result.resumed_from}), loss {final}")
    train_info = {"steps": result.steps, "resumed_from": result.resumed_from, "windows": len(samples)}
    summary = {
        "train": {**train_info, "final_loss": final, "wall_s": result.wall_s, "total_wall_s": result.total_wall_s},
        "sampling": dataclasses.asdict(tc.sampling),
        "postprocess": dataclasses.asdict(tc.postprocess),
        "data": _data_summary(sources, corpus, data_fp),
        "tasks": {},
    }
    for name, td in corpus.items():
        task_metrics = _evaluate_task(gen, td, train_keys[name], tc, out, name)
        task_metrics["keyactions"] = _mean(reports[name])
        write_json_atomic(out.task_metrics(name), task_metrics)
        summary["tasks"][name] = {k: task_metrics[k] for k in ("model", "nearest_neighbour", "mean_trajectory")}
        summary["tasks"][name]["compression_ratio"] = task_metrics["keyactions"].get("compression_ratio")
    write_json_atomic(out.metrics, summary)


def _data_summary(sources, corpus, data_fp) -> dict:
    """What the model was trained on: sources, episode counts and a digest of the training
    windows (extra sources are no DVC dependencies: a change of their data shows here)."""
    return {
        "sources": [f"{s.task}/{s.stage}" for s in sources],
        "episodes": {n: {"train": len(td.train), "held_out": len(td.held_out)} for n, td in corpus.items()},
        "digest": hashlib.sha256(repr(data_fp).encode()).hexdigest()[:16],
    }


def _evaluate_task(gen: HoiGenerator, td, train_keys, tc, out, name: str) -> dict:
    """Model, both baselines and the ground truth's physical metrics on the held-out episodes
    (``train_keys``: the task's training key sequences, what retrieval-initialised sampling
    retrieves from)."""
    rows = {"model": [], "nearest_neighbour": [], "mean_trajectory": [], "ground_truth": []}
    wall, motion_s = 0.0, 0.0
    with atomic_path(out.samples(name)) as tmp:
        tmp.mkdir(parents=True)
        for j, (gt, meta) in enumerate(zip(td.held_out, td.held_out_meta, strict=True)):
            kin = Kinematics(td.scene, meta.extra.get("layout"), td.bodies.object_body)
            setup = EvalSetup(kin, td.shape, tc.data.hand_contact_m, tc.eval.ankle_height_m,
                              tc.eval.toe_height_m, tc.eval.penetration_m)  # fmt: skip
            gt_keys = key_sequence(gt, tc.keyactions, tc.window.keys)
            query = query_from_keys(gt_keys, name, td.prompts[j % len(td.prompts)], tc.window.waypoint_every)
            t0 = time.perf_counter()
            init = None
            if tc.sampling.init == "retrieval":
                init = retrieved_keys(train_keys, query, tc.sampling.retrieval_key_count_weight)
            post = KeyPostprocess(kin, td.bodies, tc.postprocess)
            _, dense = gen.generate_dense(query, tc.sampling, tc.eval.sample_seed + j, tc.keyactions.contact_mode,
                                          init, post)  # fmt: skip
            wall += time.perf_counter() - t0
            motion_s += dense.t[-1] - dense.t[0]
            slots = sorted(query.waypoints)
            wp_t, wp_xy = gt_keys.t[slots], np.array([query.waypoints[g] for g in slots]).reshape(-1, 2)
            rows["model"].append(evaluate_motion(dense, gt, wp_t, wp_xy, setup))
            baselines = {"nearest_neighbour": nearest_neighbour(td.train, gt, wp_t),
                         "mean_trajectory": mean_trajectory(td.train, gt)}  # fmt: skip
            for base, motion in baselines.items():
                rows[base].append(evaluate_motion(motion, gt, wp_t, wp_xy, setup))
            rows["ground_truth"].append(physical_metrics(gt, setup))
            if j < tc.eval.write_samples:
                sample_meta = copy.deepcopy(meta)
                sample_meta.extra = {**sample_meta.extra, "source": "train_dit", "prompt": query.prompt,
                                     "stage": "train_dit", "conditioned_on_seed": meta.seed}  # fmt: skip
                write_kinematic_episode(tmp / out.sample(name, j).name, kin, dense, sample_meta)
    return {
        "task": name,
        "held_out_episodes": len(td.held_out),
        "held_out_is_train": td.held_out_is_train,
        "generation_s_per_motion_s": wall / motion_s if motion_s > 0 else None,
        **{k: _mean(v) for k, v in rows.items()},
    }


if __name__ == "__main__":
    run_stage("train_dit", run)
