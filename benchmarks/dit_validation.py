"""Sampling and training choices of train_dit on a validation split, never on the held-out
episodes the README reports: of the task's training episodes (the stage's split,
``train_dit.data.holdout_every``) every ``--validation-every``-th is set aside, the model is
trained on the rest with the profile's settings (plus any overrides) and each sampling variant
(``train_dit.sampling`` / ``train_dit.postprocess`` fields) is measured on the validation
episodes against nearest-neighbour retrieval from the same training episodes. Writes
benchmarks/results/dit_validation.json.

    python benchmarks/dit_validation.py --checkpoint /tmp/val.pt \\
        --variants '[{}, {"sampling": {"init_strength": 0.5}}, {"postprocess": {"foot_lock": false}}]' \\
        [train_dit.train.steps=3000 ...]   # Hydra overrides of the composed config
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks.dit import _commit  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from benchmarks.tables import DIT_COLUMNS  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.hoi.bps import basis_points, bps_encode  # noqa: E402
from pipeline.hoi.config import EpisodeSource  # noqa: E402
from pipeline.hoi.corpus import load_corpus  # noqa: E402
from pipeline.hoi.dataset import Normalizer, TaskContext, key_sequence, samples_of  # noqa: E402
from pipeline.hoi.dit.configuration_dit import DitShape  # noqa: E402
from pipeline.hoi.evaluate import EvalSetup, evaluate_motion, mean_trajectory, nearest_neighbour  # noqa: E402
from pipeline.hoi.generator import HoiGenerator  # noqa: E402
from pipeline.hoi.heldout import init_motion  # noqa: E402
from pipeline.hoi.kinematics import Kinematics  # noqa: E402
from pipeline.hoi.postprocess import KeyPostprocess  # noqa: E402
from pipeline.hoi.query import query_from_keys  # noqa: E402
from pipeline.hoi.retrieval import sampling_init  # noqa: E402
from pipeline.hoi.text import make_text_encoder  # noqa: E402
from pipeline.hoi.training import train  # noqa: E402
from pipeline.hoi.trainset import checkpoint_fingerprint  # noqa: E402

KEYS = tuple(key for _, key, _, _ in DIT_COLUMNS)


def validation_split(train: list, every: int) -> tuple[list, list]:
    """(kept for training, validation): every ``every``-th of ``train`` is validation."""
    return ([s for i, s in enumerate(train) if i % every != every - 1],
            [s for i, s in enumerate(train) if i % every == every - 1])  # fmt: skip


def _mean(rows: list[dict]) -> dict:
    return {k: float(np.nanmean([r[k] for r in rows])) for k in KEYS}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--artifacts-root", default=None, help="where the episodes are (default: the config's)")
    parser.add_argument("--task", default="box_lift")
    parser.add_argument("--stage", default="generate_demos")
    parser.add_argument("--validation-every", type=int, default=5)
    parser.add_argument("--checkpoint", required=True, help="trained here (resumed when it matches)")
    parser.add_argument("--variants", default="[{}]", help="JSON list of {sampling: {...}, postprocess: {...}}")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "dit_validation.json"))
    parser.add_argument("overrides", nargs="*", help="Hydra overrides (profile=..., train_dit.train.steps=...)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg = validate(compose([f"task={args.task}", *args.overrides]), "conf/")
    tc, name = cfg.train_dit, args.task
    torch.manual_seed(cfg.seed)
    root = Path(args.artifacts_root) if args.artifacts_root else ROOT / cfg.artifacts_root
    td = load_corpus(root, [EpisodeSource(name, args.stage)], tc.data, cfg.robot, cfg.sim)[name]
    train_seqs, val_seqs = validation_split(td.train, args.validation_every)
    train_keys = [key_sequence(s, tc.keyactions, tc.window.keys) for s in train_seqs]
    samples = [x for k in train_keys for x in samples_of(k, name, tc.window)]
    enc = make_text_encoder(tc.text.encoder, tc.text.dim)
    basis = basis_points(tc.bps.points, tc.bps.radius, tc.bps.seed)
    ctx = {name: TaskContext(name, td.prompts, enc.encode(td.prompts), bps_encode(td.shape, basis))}
    shape = DitShape(samples[0].x.shape[1], tc.window.keys, tc.text.dim, tc.bps.points)
    names = {"joint_names": train_seqs[0].joint_names, "keypoint_names": train_seqs[0].keypoint_names}
    gen = HoiGenerator(tc.model, tc.diffusion, tc.window, shape, Normalizer.fit(samples, tc.data.normalize), ctx,
                       basis, names)  # fmt: skip
    # The stage's fingerprint (the step count is not in it: more steps resume the same run).
    fp = checkpoint_fingerprint(tc, [(s.task, float(np.round(s.x.sum(), 6))) for s in samples], cfg.seed)
    result = train(gen, samples, tc.train, Path(args.checkpoint), None, cfg.seed, fp)
    variants = json.loads(args.variants)
    rows = {"nearest_neighbour": [], "mean_trajectory": [], **{str(i): [] for i in range(len(variants))},
            **{f"init{i}": [] for i in range(len(variants))}}  # fmt: skip
    wall = [0.0] * len(variants)
    for j, gt in enumerate(val_seqs):
        # Training episodes keep no layout metadata here; box_lift's object is free (qpos).
        kin = Kinematics(td.scene, None, td.bodies.object_body)
        setup = EvalSetup(kin, td.shape, tc.data.hand_contact_m, tc.eval.ankle_height_m, tc.eval.toe_height_m,
                          tc.eval.penetration_m)  # fmt: skip
        gt_keys = key_sequence(gt, tc.keyactions, tc.window.keys)
        query = query_from_keys(gt_keys, name, td.prompts[j % len(td.prompts)], tc.window.waypoint_every)
        slots = sorted(query.waypoints)
        wp_t, wp_xy = gt_keys.t[slots], np.array([query.waypoints[g] for g in slots]).reshape(-1, 2)
        rows["nearest_neighbour"].append(evaluate_motion(nearest_neighbour(train_seqs, gt, wp_t), gt, wp_t, wp_xy,
                                                         setup))  # fmt: skip
        rows["mean_trajectory"].append(evaluate_motion(mean_trajectory(train_seqs, gt), gt, wp_t, wp_xy, setup))
        for i, v in enumerate(variants):
            sampling = dataclasses.replace(tc.sampling, **v.get("sampling", {}))
            post = KeyPostprocess(kin, td.bodies, dataclasses.replace(tc.postprocess, **v.get("postprocess", {})))
            t0 = time.perf_counter()
            init = sampling_init(train_keys, query, sampling)
            _, dense = gen.generate_dense(query, sampling, tc.eval.sample_seed + j, tc.keyactions.contact_mode, init,
                                          post)  # fmt: skip
            wall[i] += time.perf_counter() - t0
            rows[str(i)].append(evaluate_motion(dense, gt, wp_t, wp_xy, setup))
            if init is not None:  # what the sampler starts from, scored alone
                start = init_motion(init, sampling, tc.keyactions.contact_mode)
                rows[f"init{i}"].append(evaluate_motion(start, gt, wp_t, wp_xy, setup))
    nn = _mean(rows["nearest_neighbour"])
    out = {
        "commit": _commit(),
        "task": name,
        "overrides": args.overrides,
        "episodes": {"train": len(train_seqs), "validation": len(val_seqs), "held_out_unused": len(td.held_out)},
        "train": {
            "steps": result.steps,
            "final_loss": result.losses[-1][1] if result.losses else None,
            "wall_s": result.total_wall_s,
        },
        "nearest_neighbour": nn,
        "mean_trajectory": _mean(rows["mean_trajectory"]),
        "variants": [],
    }
    for i, v in enumerate(variants):
        m = _mean(rows[str(i)])
        ratio = {k: m[k] / nn[k] for k in ("mpjpe_mm", "obj_pos_error_m", "foot_sliding") if nn[k]}
        init = _mean(rows[f"init{i}"]) if rows[f"init{i}"] else None
        out["variants"].append({"variant": v, "model": m, "retrieved_init": init, "vs_nearest_neighbour": ratio,
                                "generation_s": wall[i]})  # fmt: skip
        rounded = json.dumps({k: round(r, 3) for k, r in ratio.items()})
        print(f"{json.dumps(v)}: mpjpe {m['mpjpe_mm']:.1f} obj {m['obj_pos_error_m'] * 100:.2f} cm slide "
              f"{m['foot_sliding']:.2f} | x NN {rounded}", flush=True)  # fmt: skip
        if init is not None:
            print(f"  its retrieved init alone: mpjpe {init['mpjpe_mm']:.1f} obj {init['obj_pos_error_m'] * 100:.2f} "
                  f"cm slide {init['foot_sliding']:.2f}", flush=True)  # fmt: skip
    print(f"NN: mpjpe {nn['mpjpe_mm']:.1f} obj {nn['obj_pos_error_m'] * 100:.2f} cm slide {nn['foot_sliding']:.2f}")
    write_result(args.out, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
