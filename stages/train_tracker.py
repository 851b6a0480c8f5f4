"""train_tracker: a contact-aware whole-body tracker for the G1 that executes reference HOI
motions (generated demos; DiT samples as an extra evaluation set) in MuJoCo physics: a
distilled head start from the recorded whole-body controller, refined by PPO.

    python -m stages.train_tracker task=box_lift        # after generate_demos task=box_lift
    python -m stages.train_tracker profile=smoke train_tracker.contact_guidance=false

Outputs (artifacts/<task>/train_tracker/): checkpoint.pt (resume), dvclive/ (PPO curves),
metrics.json (training and per-set tracking metrics), episodes/*.mcap (tracked motion with
its reference as a second set of frames).
"""

from __future__ import annotations

import torch

from pipeline.artifacts.atomic import remove_path, write_json_atomic
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.config.schema import RootConfig
from pipeline.tracker.evaluate import evaluate_set
from pipeline.tracker.library import build_library, extra_set_folders
from pipeline.tracker.train import Trainer, checkpoint_fingerprint
from stages.runner import run_stage


def run(cfg: RootConfig, paths: ArtifactPaths) -> None:
    tc = cfg.train_tracker
    if tc.num_threads:
        torch.set_num_threads(tc.num_threads)
    out = paths.train_tracker
    source = ArtifactPaths(paths.root, cfg.task.name)
    episodes = getattr(source, tc.references.source_stage).episodes
    lib = build_library(cfg, episodes, extra_set_folders(tc, paths.root))
    fp = checkpoint_fingerprint(tc, lib, cfg.seed, cfg.task_digest)
    trainer = Trainer(lib, tc, cfg.seed, out.checkpoint, out.live, fp)
    distilled: dict = {}
    result = trainer.run(
        tc.resume, after_distill=lambda ac: distilled.update(evaluate_set(ac, lib, lib.sets["held_out"], tc))
    )
    remove_path(out.episodes)
    sets = {}
    for name, clips in lib.sets.items():
        sets[name] = evaluate_set(result.ac, lib, clips, tc, out.episodes, name, tc.eval.write_episodes)
    summary = {
        "clips": {k: len(v) for k, v in lib.sets.items()},
        "held_out_is_train": bool({c.name for c in lib.sets["train"]} & {c.name for c in lib.sets["held_out"]}),
        "distill": result.distill,
        "ppo": result.ppo,
        "resumed_from": result.resumed_from,
        "held_out_after_distill": {k: v for k, v in distilled.items() if k != "per_clip"} or None,
        "sets": sets,
    }
    write_json_atomic(out.metrics, summary)
    for name, m in sets.items():
        if m.get("clips"):
            print(f"train_tracker: {name}: {m['clips']} clips, success {m['success_rate']:.2f}, "
                  f"MPKPE {m['mpkpe_mm']:.0f} mm, object {m['object_pos_err_cm']:.1f} cm, "
                  f"contact F1 {m['contact_f1']:.2f}")  # fmt: skip


if __name__ == "__main__":
    run_stage("train_tracker", run)
