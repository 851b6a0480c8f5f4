"""train_policy: train one visuomotor policy (``train_policy.policy``: flow, groot, act or
diffusion) on the task's LeRobot dataset (``train_policy.source_stage``, generate_demos by
default), through LeRobot's factory, and write it in LeRobot's format.

    python -m stages.train_policy task=box_lift train_policy.policy=flow

Outputs (artifacts/<task>/train_policy/<policy>/): pretrained_model/ (config.json,
model.safetensors, policy_preprocessor.json, policy_postprocessor.json + their state files),
best_model/ (lowest held-out loss), training_state.pt (resume), dvclive/, metrics.json (with
the open-loop check of the last model on the held-out episodes, pipeline/policy/open_loop.py).
"""

from __future__ import annotations

import dataclasses

import torch

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.lerobot_io import IMAGE_PREFIX, STATE_KEY
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.errors import HoiforgeError
from pipeline.policy.build import export, fingerprint, policy_config
from pipeline.policy.data import BatchSampler, load_policy_data
from pipeline.policy.factory import make_policy_and_processors, policy_type
from pipeline.policy.open_loop import open_loop
from pipeline.policy.runtime import CHUNK_FROM_OBSERVATION, LoadedPolicy
from pipeline.policy.training import TrainSettings, train
from pipeline.robot.action import ACTION_DIM
from stages.runner import run_stage

STATE_DIM = 70  # pipeline/robot/observation.py


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    tc = cfg.train_policy
    if tc.num_threads > 0:
        torch.set_num_threads(tc.num_threads)
    torch.manual_seed(cfg.seed)
    kind = policy_type(tc.policy)
    source = getattr(paths, tc.source_stage, None)
    if not hasattr(source, "dataset"):
        raise HoiforgeError(f"train_policy.source_stage: '{tc.source_stage}' writes no LeRobot dataset")
    out = paths.train_policy.policy(tc.policy)
    pcfg = policy_config(tc)
    data = load_policy_data(source.dataset, [tc.camera], paths.train_policy.frame_cache, STATE_DIM, ACTION_DIM)
    from lerobot.datasets.utils import dataset_to_policy_features

    feats = dataset_to_policy_features(data.meta.features)
    pcfg.input_features = {k: feats[k] for k in (STATE_KEY, IMAGE_PREFIX + tc.camera)}
    policy, pre, post = make_policy_and_processors(pcfg, data.meta)
    n_val = min(tc.val_episodes, data.num_episodes - 1)
    n_train = data.num_episodes - n_val
    deltas = (pcfg.observation_delta_indices, pcfg.action_delta_indices)
    sampler = BatchSampler(data, data.frames_of(list(range(n_train))), *deltas)
    val = BatchSampler(data, data.frames_of(list(range(n_train, data.num_episodes))), *deltas) if n_val else None
    settings = TrainSettings(**dataclasses.asdict(tc.train))
    fp = fingerprint(pcfg, tc, data.digest, cfg.seed, n_val)
    result = train(policy, pre, sampler, val, settings, out.training_state, out.live, cfg.seed, fp,
                   on_best=lambda step: export(policy, pre, post, out.best_model))  # fmt: skip
    export(policy, pre, post, out.pretrained_model)
    if result.best_step is None:  # no held-out episodes: the last model is the best known
        export(policy, pre, post, out.best_model)
    final = result.losses[-1][1] if result.losses else None
    check = None  # the last model's chunks against the held-out episodes' recorded actions
    if n_val and pcfg.type in CHUNK_FROM_OBSERVATION:
        policy.eval()
        check = open_loop(LoadedPolicy(policy, pre, post, out.pretrained_model), data,
                          list(range(n_train, data.num_episodes)), tc.camera, pcfg.n_action_steps,
                          seed=cfg.seed).as_dict()  # fmt: skip
    params = sum(p.numel() for p in policy.parameters())
    print(f"train_policy: {tc.policy} ({kind}, {params / 1e6:.2f} M parameters), {result.steps} steps "
          f"(resumed at {result.resumed_from}) in {result.wall_s:.0f} s, loss {final}")  # fmt: skip
    write_json_atomic(out.metrics, {
        "policy": tc.policy, "type": kind, "params": params,
        "data": {"dataset": str(source.dataset.relative_to(paths.root)), "digest": data.digest,
                 "episodes": {"train": n_train, "held_out": n_val}, "frames": len(sampler.frames)},
        "train": {"steps": result.steps, "resumed_from": result.resumed_from, "wall_s": result.wall_s,
                  "batch_size": tc.train.batch_size, "final_loss": final, "best_step": result.best_step,
                  "best_val_loss": result.best_val},
        "chunk": {"size": getattr(pcfg, "chunk_size", getattr(pcfg, "horizon", None)),
                  "executed": pcfg.n_action_steps},
        "open_loop": check,
    })  # fmt: skip


if __name__ == "__main__":
    run_stage("train_policy", run)
