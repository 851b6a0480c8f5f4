"""Key-action DiT vs the dense ablation (same code, key-action extraction off, same model
size), measured in the same run on the project's episodes (generate_demos by default: the
HumanoidMimicGen demos simulated in MuJoCo): key-action compression and reconstruction error
on every episode, generation wall time per second of motion (interpolation to the control
rate included; the two models generate each held-out episode back to back, alternating which
goes first, and the key-vs-dense speedup is the median over episodes with its IQR) and
held-out MPJPE of both models. Writes benchmarks/results/dit.json.

``--default-run`` instead runs the ``train_dit`` stage as a user's ``dvc repro`` does (profile
default, task box_lift) on a fresh artifacts root that links the episodes in, and records its
model and baselines (measured in that one run) with the commit as ``default_run`` in the same
file, keeping its other results; ``benchmarks/tables.py`` writes the README's table from it.

    python -m stages.generate_demos task=box_lift       # the episodes it reads
    python benchmarks/dit.py [--profile default] [--steps 2000] [--stage generate_demos]
                             [--tasks box_lift push_button]   # default: every task with episodes
                             [--artifacts-root artifacts]
    python benchmarks/dit.py --default-run [--task box_lift] [--profile default]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks.paired import summarize_pairs  # noqa: E402
from benchmarks.provenance import provenance  # noqa: E402
from benchmarks.report import environment, write_result  # noqa: E402
from benchmarks.tables import DIT_COLUMNS, DIT_METHODS  # noqa: E402
from pipeline.artifacts.atomic import write_json_atomic  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.hoi.bps import basis_points, bps_encode  # noqa: E402
from pipeline.hoi.config import EpisodeSource  # noqa: E402
from pipeline.hoi.corpus import load_corpus  # noqa: E402
from pipeline.hoi.dataset import Normalizer, TaskContext, key_sequence, samples_of  # noqa: E402
from pipeline.hoi.dit.configuration_dit import DitShape  # noqa: E402
from pipeline.hoi.generator import HoiGenerator  # noqa: E402
from pipeline.hoi.interpolation import interpolate  # noqa: E402
from pipeline.hoi.keyactions import extract_key_actions, reconstruct, report  # noqa: E402
from pipeline.hoi.kinematics import Kinematics  # noqa: E402
from pipeline.hoi.query import query_from_keys  # noqa: E402
from pipeline.hoi.retrieval import sampling_init  # noqa: E402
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


def _generate_paired(models: dict, tc, corpus, seed: int) -> tuple[dict, dict]:
    """Held-out generation with both models, interleaved per episode (key then dense, then
    dense then key, ...: ``benchmarks/paired.py``'s blocks): per model the wall time per second
    of motion and MPJPE, and the paired key-vs-dense speedup (median over episodes, IQR)."""
    acc = {name: {"wall": 0.0, "motion_s": 0.0, "errors": []} for name in models}
    rates: dict[str, list[float]] = {name: [] for name in models}
    cpu_rates: dict[str, list[float]] = {name: [] for name in models}
    names = list(models)
    block = 0
    for task, td in corpus.items():
        # What retrieval-initialised sampling retrieves from (the stage's training keys).
        train_keys = {
            name: [key_sequence(s, ka, tc.window.keys) for s in td.train] if tc.sampling.init == "retrieval" else []
            for name, (_, ka) in models.items()
        }
        for j, (gt, meta) in enumerate(zip(td.held_out, td.held_out_meta, strict=True)):
            kin = Kinematics(td.scene, meta.extra.get("layout"), td.bodies.object_body)
            for name in names if block % 2 == 0 else names[::-1]:
                gen, keyactions = models[name]
                gt_keys = key_sequence(gt, keyactions, tc.window.keys)
                q = query_from_keys(gt_keys, task, td.prompts[0], tc.window.waypoint_every)
                t0, c0 = time.perf_counter(), time.process_time()
                keys = train_keys[name]
                init = sampling_init(keys, q, tc.sampling) if keys else None
                _, dense = gen.generate_dense(q, tc.sampling, seed + j, tc.keyactions.contact_mode, init)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                motion = dense.t[-1] - dense.t[0]
                a = acc[name]
                a["wall"] += wall
                a["motion_s"] += motion
                rates[name].append(motion / wall)
                cpu_rates[name].append(motion / cpu)
                al = interpolate(dense, time_aligned(dense.t, gt.t))
                a["errors"].append(mpjpe_mm(kin.robot_body_positions(al), kin.robot_body_positions(gt)))
            block += 1
    out = {}
    for name, a in acc.items():
        out[name] = {"wall_s_per_motion_s": a["wall"] / a["motion_s"], "mpjpe_mm": float(np.mean(a["errors"])),
                     "motion_s": a["motion_s"]}  # fmt: skip
    key, dense = names
    return out, summarize_pairs(rates[key], rates[dense], cpu_rates[key], cpu_rates[dense])


def available_tasks(root: Path, stage: str) -> list[str]:
    """The tasks whose ``stage`` has written episodes under ``root``."""
    out = []
    for task in sorted(p.stem for p in TASKS_DIR.glob("*.yaml")):
        folder = getattr(ArtifactPaths(root, task), stage).episodes
        if folder.is_dir() and any(folder.glob("*.mcap")):
            out.append(task)
    return out


def _commit() -> str:
    """HEAD's hash, with ``-dirty`` when tracked files differ from it."""
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT, capture_output=True,
                           text=True).stdout.strip()  # fmt: skip
    return head + ("-dirty" if dirty else "")


def default_run(task: str, profile: str, src_root: Path, stage: str, run_root: Path | None = None) -> dict:
    """``python -m stages.train_dit`` (profile ``profile``) on a fresh artifacts root holding a
    link to ``src_root``'s ``stage`` episodes of ``task``; its metrics as ``default_run``.
    ``run_root``: that root, kept (a temporary one otherwise); a second call with the same one
    resumes its checkpoint, as ``dvc repro`` would after a sampling-only change."""
    threads = torch.get_num_threads()  # before main() sets 1: what the stage's process gets
    commit = _commit()  # the code the stage starts with (HEAD may move during a long run)
    src = getattr(ArtifactPaths(src_root, task), stage).episodes
    if not src.is_dir():
        raise SystemExit(f"no {stage} episodes at {src}; run `python -m stages.{stage} task={task}` first")
    with tempfile.TemporaryDirectory(prefix="dit-default-run-") as tmp:
        root = Path(run_root or tmp)
        dst = getattr(ArtifactPaths(root, task), stage).episodes
        if not dst.exists():
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.symlink_to(src.resolve(), target_is_directory=True)
        t0 = time.perf_counter()
        cmd = [sys.executable, "-m", "stages.train_dit", f"task={task}", f"profile={profile}", f"artifacts_root={root}",
               f"train_dit.source_stage={stage}"]  # fmt: skip
        subprocess.run(cmd, cwd=ROOT, check=True)  # torch's default threads, as a user's run
        stage_wall = time.perf_counter() - t0
        out = ArtifactPaths(root, task).train_dit
        summary = json.loads(out.metrics.read_text())
        per_task = json.loads(out.task_metrics(task).read_text())
    rows = {m: {key: per_task[m][key] for _, key, _, _ in DIT_COLUMNS} for m in DIT_METHODS if per_task.get(m)}
    return {
        "commit": commit,
        "profile": profile,
        "task": task,
        "command": " ".join(["python -m stages.train_dit", f"task={task}", f"profile={profile}"]),
        "episodes": summary["data"]["episodes"][task],
        "data_digest": summary["data"]["digest"],
        "train_steps": summary["train"]["steps"],
        "resumed_from": summary["train"]["resumed_from"],
        "final_loss": summary["train"]["final_loss"],
        "train_wall_s": summary["train"]["total_wall_s"],
        "stage_wall_s": stage_wall,
        "threads": threads,
        "sampling": summary["sampling"],
        "postprocess": summary.get("postprocess"),
        "dit_mpjpe_mm": rows["model"]["mpjpe_mm"],
        "nn_mpjpe_mm": rows["nearest_neighbour"]["mpjpe_mm"],
        "mean_mpjpe_mm": rows["mean_trajectory"]["mpjpe_mm"],
        "dit_obj_pos_error_m": rows["model"]["obj_pos_error_m"],
        "nn_obj_pos_error_m": rows["nearest_neighbour"]["obj_pos_error_m"],
        "init_mpjpe_mm": rows.get("retrieved_init", {}).get("mpjpe_mm"),
        "init_obj_pos_error_m": rows.get("retrieved_init", {}).get("obj_pos_error_m"),
        "dit_foot_sliding": rows["model"]["foot_sliding"],
        "nn_foot_sliding": rows["nearest_neighbour"]["foot_sliding"],
        "gt_foot_sliding": per_task["ground_truth"]["foot_sliding"],
        "methods": rows,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="default", help="model sizes and sampler steps from this profile")
    parser.add_argument("--steps", type=int, default=2000, help="training steps of each model")
    parser.add_argument("--stage", default="generate_demos", help="the stage whose episodes are read")
    parser.add_argument("--tasks", nargs="+", default=None, help="tasks (default: every task with episodes)")
    parser.add_argument("--artifacts-root", default=None, help="where the episodes are (default: the config's)")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "dit.json"))
    parser.add_argument("--default-run", action="store_true", help="record the default profile's stage run only")
    parser.add_argument("--task", default="box_lift", help="--default-run: the task (dvc repro's default)")
    parser.add_argument("--run-root", default=None, help="--default-run: keep the stage's artifacts root here")
    args = parser.parse_args()
    if not args.default_run:
        torch.set_num_threads(1)
    cfg = validate(compose([f"profile={args.profile}"]), "conf/")
    tc = cfg.train_dit
    root = ROOT / (args.artifacts_root or cfg.artifacts_root)  # an absolute one stays as it is
    if args.default_run:
        previous = json.loads(Path(args.out).read_text()) if Path(args.out).is_file() else {}
        run = default_run(args.task, args.profile, root, args.stage, args.run_root and Path(args.run_root))
        # The file's other results keep their own provenance; this run carries its own.
        run |= environment() | {"provenance": provenance(__file__)}
        write_json_atomic(args.out, previous | {"default_run": run})
        print(json.dumps({k: v for k, v in run.items() if k.endswith(("_mm", "_sliding", "_wall_s"))}))
        return 0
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
    models = {"key": (key_gen, tc.keyactions), "dense": (dense_gen, dense_cfg)}
    gen_out, pairs = _generate_paired(models, tc, corpus, cfg.seed)
    key, dense = gen_out["key"], gen_out["dense"]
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
        # per held-out episode, key and dense generated back to back: median, IQR, episodes
        "speedup_vs_dense_paired": pairs["ratio"],
        "speedup_vs_dense_paired_iqr": pairs["ratio_iqr"],
        "speedup_vs_dense_paired_cpu": pairs["ratio_cpu"],
        "speedup_vs_dense_paired_cpu_iqr": pairs["ratio_cpu_iqr"],
        "paired_episodes": pairs["blocks"],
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
    if Path(args.out).is_file():  # the default-profile stage run is recorded by --default-run
        result |= {k: v for k, v in json.loads(Path(args.out).read_text()).items() if k == "default_run"}
    write_result(args.out, result)
    keys = ("compression_ratio", "recon_mpjpe_mm", "speedup_vs_dense", "speedup_vs_dense_paired_iqr")
    print(json.dumps({k: result[k] for k in keys}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
