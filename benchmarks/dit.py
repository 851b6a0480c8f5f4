"""Key-action DiT vs the dense ablation (same code, key-action extraction off, same model
size), measured in the same run on the project's episodes (generate_demos by default: the
HumanoidMimicGen demos simulated in MuJoCo): key-action compression and reconstruction error
on every episode, generation wall time per second of motion (interpolation to the control
rate included) and held-out MPJPE of both models. Writes benchmarks/results/dit.json.

    python -m stages.generate_demos task=box_lift       # the episodes it reads
    python benchmarks/dit.py [--profile default] [--steps 1000] [--stage generate_demos]
                             [--tasks box_lift push_button]   # default: every task with episodes
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.hoi.bps import basis_points, bps_encode  # noqa: E402
from pipeline.hoi.config import EpisodeSource  # noqa: E402
from pipeline.hoi.corpus import load_corpus  # noqa: E402
from pipeline.hoi.dataset import Normalizer, TaskContext, key_sequence, samples_of  # noqa: E402
from pipeline.hoi.dit.configuration_dit import DitShape  # noqa: E402
from pipeline.hoi.generator import HoiGenerator, query_from_keys  # noqa: E402
from pipeline.hoi.interpolation import interpolate  # noqa: E402
from pipeline.hoi.keyactions import extract_key_actions, reconstruct, report  # noqa: E402
from pipeline.hoi.kinematics import Kinematics  # noqa: E402
from pipeline.hoi.retrieval import retrieved_keys  # noqa: E402
from pipeline.hoi.text import make_text_encoder  # noqa: E402
from pipeline.hoi.training import train  # noqa: E402
from pipeline.metrics.motion import mpjpe_mm, time_aligned  # noqa: E402
from pipeline.paths import TASKS_DIR  # noqa: E402


def _model(tc, corpus, keyactions, steps: int, seed: int, window=None):
    window = window or tc.window
    samples = []
    for name, td in corpus.items():
        for s in td.train:
            samples += samples_of(key_sequence(s, keyactions, window.keys), name, window)
    enc = make_text_encoder(tc.text.encoder, tc.text.dim)
    basis = basis_points(tc.bps.points, tc.bps.radius, tc.bps.seed)
    ctx = {
        n: TaskContext(n, td.prompts, enc.encode(td.prompts), bps_encode(td.shape, basis)) for n, td in corpus.items()
    }
    like = next(iter(corpus.values())).train[0]
    shape = DitShape(samples[0].x.shape[1], tc.window.keys, tc.text.dim, tc.bps.points)
    names = {"joint_names": like.joint_names, "keypoint_names": like.keypoint_names}
    norm = Normalizer.fit(samples, tc.data.normalize)
    gen = HoiGenerator(tc.model, tc.diffusion, window, shape, norm, ctx, basis, names)
    cfg = dataclasses.replace(tc.train, steps=steps, resume=False)
    with tempfile.TemporaryDirectory() as tmp:
        result = train(gen, samples, cfg, Path(tmp) / "ck.pt", None, seed, "bench")
    return gen, len(samples), result


def _generate(gen, tc, corpus, keyactions, seed: int) -> dict:
    wall, motion_s, errors = 0.0, 0.0, []
    for name, td in corpus.items():
        # What retrieval-initialised sampling retrieves from (the stage's training keys).
        train_keys = (
            [key_sequence(s, keyactions, tc.window.keys) for s in td.train] if tc.sampling.init == "retrieval" else []
        )
        for j, (gt, meta) in enumerate(zip(td.held_out, td.held_out_meta, strict=True)):
            gt_keys = key_sequence(gt, keyactions, tc.window.keys)
            q = query_from_keys(gt_keys, name, td.prompts[0], tc.window.waypoint_every)
            t0 = time.perf_counter()
            init = retrieved_keys(train_keys, q, tc.sampling.retrieval_key_count_weight) if train_keys else None
            _, dense = gen.generate_dense(q, tc.sampling, seed + j, tc.keyactions.contact_mode, init)
            wall += time.perf_counter() - t0
            motion_s += dense.t[-1] - dense.t[0]
            kin = Kinematics(td.scene, meta.extra.get("layout"), td.bodies.object_body)
            al = interpolate(dense, time_aligned(dense.t, gt.t))
            errors.append(mpjpe_mm(kin.robot_body_positions(al), kin.robot_body_positions(gt)))
    return {"wall_s_per_motion_s": wall / motion_s, "mpjpe_mm": float(np.mean(errors)), "motion_s": motion_s}


def available_tasks(root: Path, stage: str) -> list[str]:
    """The tasks whose ``stage`` has written episodes under ``root``."""
    out = []
    for task in sorted(p.stem for p in TASKS_DIR.glob("*.yaml")):
        folder = getattr(ArtifactPaths(root, task), stage).episodes
        if folder.is_dir() and any(folder.glob("*.mcap")):
            out.append(task)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="default", help="model sizes and sampler steps from this profile")
    parser.add_argument("--steps", type=int, default=2000, help="training steps of each model")
    parser.add_argument("--stage", default="generate_demos", help="the stage whose episodes are read")
    parser.add_argument("--tasks", nargs="+", default=None, help="tasks (default: every task with episodes)")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "dit.json"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg = validate(compose([f"profile={args.profile}"]), "conf/")
    tc = cfg.train_dit
    root = ROOT / cfg.artifacts_root
    tasks = args.tasks or available_tasks(root, args.stage)
    if not tasks:
        print(f"no {args.stage} episodes under {root}; run `python -m stages.{args.stage}` first", file=sys.stderr)
        return 1
    corpus = load_corpus(root, [EpisodeSource(t, args.stage) for t in tasks], tc.data, cfg.robot, cfg.sim)
    # Key-action compression and reconstruction on every episode (threshold-only extraction).
    ratios, recon, frames = [], [], 0
    for td in corpus.values():
        for seq, meta in zip(td.train + td.held_out, [None] * len(td.train) + td.held_out_meta, strict=True):
            idx = extract_key_actions(seq, tc.keyactions)
            ratios.append(report(seq, idx, tc.keyactions).compression_ratio)
            kin = Kinematics(td.scene, (meta.extra.get("layout") if meta else None), td.bodies.object_body)
            rec = reconstruct(seq, idx, tc.keyactions.contact_mode)
            recon.append(mpjpe_mm(kin.robot_body_positions(rec), kin.robot_body_positions(seq)))
            frames += len(seq)
    dense_cfg = dataclasses.replace(tc.keyactions, enabled=False)
    key_gen, key_windows, key_train = _model(tc, corpus, tc.keyactions, args.steps, cfg.seed)
    # Dense windows come from generation's plan only: strided ones over every frame would be
    # ~K/2 times the key model's data (and memory) without adding motion it has not seen.
    dense_window = dataclasses.replace(tc.window, train_stride=0)
    dense_gen, dense_windows, dense_train = _model(tc, corpus, dense_cfg, args.steps, cfg.seed, dense_window)
    key = _generate(key_gen, tc, corpus, tc.keyactions, cfg.seed)
    dense = _generate(dense_gen, tc, corpus, dense_cfg, cfg.seed)
    result = {
        "data": (
            f"{args.stage} episodes of tasks {sorted(corpus)} (MuJoCo-simulated; "
            f"{frames} frames at {cfg.sim.state_hz} Hz, {sum(len(td.train) for td in corpus.values())} "
            f"trained on, {sum(len(td.held_out) for td in corpus.values())} held out for MPJPE)"
        ),
        "episodes": {n: {"train": len(td.train), "held_out": len(td.held_out)} for n, td in corpus.items()},
        "profile": args.profile,
        "compression_ratio": float(np.mean(ratios)),
        "recon_mpjpe_mm": float(np.mean(recon)),
        "speedup_vs_dense": dense["wall_s_per_motion_s"] / key["wall_s_per_motion_s"],
        "key_model": {**key, "train_windows": key_windows, "final_loss": key_train.losses[-1][1]},
        "dense_model": {**dense, "train_windows": dense_windows, "final_loss": dense_train.losses[-1][1]},
        "model": dataclasses.asdict(tc.model),
        "window": dataclasses.asdict(tc.window),
        "dense_train_stride": dense_window.train_stride,
        "sampler": dataclasses.asdict(tc.sampling),
        "train_steps": args.steps,
        "threshold": tc.keyactions.threshold,
        "runtime": {"torch": torch.__version__, "threads": 1},
    }
    write_result(args.out, result)
    print(json.dumps({k: result[k] for k in ("compression_ratio", "recon_mpjpe_mm", "speedup_vs_dense")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
