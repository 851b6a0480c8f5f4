"""Policy inference on this CPU, all four policy types in one run: milliseconds per chunk
(one ``predict_action_chunk`` at batch 1 on a dataset-sized ego frame, the flow policies' 4
Euler steps included; wall and process CPU time) and per control step amortised over the
executed part of the chunk;
with each trained policy's training steps, wall time, parameters and, where the evaluate stage
has measured it, its closed-loop success. The policies are timed round-robin (one call each
per round), so a slow spell of the shared machine hits all of them alike. Writes
benchmarks/results/policy.json.

    python -m stages.train_policy task=box_lift train_policy.policy=flow   # (and the others)
    python benchmarks/policy.py [--task box_lift] [--artifacts-root artifacts] [--rounds 40]

A policy that has not been trained is timed with fresh weights of its configured size (the
timing does not depend on the weights; ``trained: false`` says so).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

import numpy as np  # noqa: E402
import torch  # noqa: E402

from benchmarks.paired import spread  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.policy.runtime import LoadedPolicy, load_policy  # noqa: E402

CHOICES = ("flow", "groot", "act", "diffusion")


def _fresh(cfg, paths: ArtifactPaths, choice: str) -> LoadedPolicy:
    from dataclasses import replace

    from lerobot.datasets.lerobot_dataset import LeRobotDatasetMetadata
    from lerobot.datasets.utils import dataset_to_policy_features

    from pipeline.policy.build import policy_config
    from pipeline.policy.factory import make_policy_and_processors

    tc = replace(cfg.train_policy, policy=choice)
    meta = LeRobotDatasetMetadata("local/bench", root=paths.generate_demos.dataset)
    pcfg = policy_config(tc)
    feats = dataset_to_policy_features(meta.features)
    pcfg.input_features = {k: feats[k] for k in ("observation.state", f"observation.images.{tc.camera}")}
    policy, pre, post = make_policy_and_processors(pcfg, meta)
    policy.eval()
    return LoadedPolicy(policy, pre, post, paths.generate_demos.dataset)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="box_lift")
    ap.add_argument("--artifacts-root", default="artifacts")
    ap.add_argument("--policies", nargs="+", default=list(CHOICES), choices=CHOICES)
    ap.add_argument("--rounds", type=int, default=40)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "policy.json"))
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    overrides = [f"task={args.task}", f"artifacts_root={args.artifacts_root}"]
    cfg, choices = compose(overrides, return_choices=True)
    cfg = validate(cfg, "conf/", choices=choices, overrides=overrides)
    paths = ArtifactPaths.from_config(cfg.artifacts_root, cfg.task.name)
    info = json.loads((paths.generate_demos.dataset / "meta" / "info.json").read_text())
    h, w, _ = info["features"]["observation.images.ego"]["shape"]
    loaded, rows = {}, {}
    for choice in args.policies:
        out = paths.train_policy.policy(choice)
        trained = (out.pretrained_model / "config.json").is_file()
        loaded[choice] = load_policy(out.pretrained_model) if trained else _fresh(cfg, paths, choice)
        train = json.loads(out.metrics.read_text())["train"] if trained and out.metrics.is_file() else {}
        evaluation = paths.task_root / "evaluate" / choice / "metrics.json"
        psr = None
        if evaluation.is_file():
            ev = json.loads(evaluation.read_text())
            psr = ev.get("success_rate", ev.get("psr"))
        rows[choice] = {"trained": trained, "psr": psr, "train_steps": train.get("steps"),
                        "train_wall_s": train.get("wall_s"),
                        "params": sum(p.numel() for p in loaded[choice].policy.parameters()),
                        "n_action_steps": loaded[choice].config.n_action_steps}  # fmt: skip
    rng = np.random.default_rng(0)
    obs = {"observation.state": torch.from_numpy(rng.standard_normal((1, 70)).astype(np.float32)),
           "observation.images.ego": torch.rand(1, 3, h, w), "task": ["Lift the box from the table."]}  # fmt: skip
    times: dict[str, list[float]] = {c: [] for c in loaded}
    cpu: dict[str, list[float]] = {c: [] for c in loaded}
    for r in range(args.rounds + 1):  # round 0: warm-up (lazy initialisation, text encoder)
        for choice, p in loaded.items():
            p.reset()  # the next call predicts a new chunk
            t0, c0 = time.perf_counter(), time.process_time()
            p.select_action(obs)
            if r:
                times[choice].append((time.perf_counter() - t0) * 1000.0)
                cpu[choice].append((time.process_time() - c0) * 1000.0)
    for choice, row in rows.items():
        chunk = spread(times[choice])
        row["ms_per_chunk"] = chunk["median"]
        row["ms_per_chunk_iqr"] = chunk["iqr"]
        row["ms_per_step"] = chunk["median"] / row["n_action_steps"]
        # Process CPU time: what the call costs when the (shared) cores are not contended.
        row["cpu_ms_per_chunk"] = spread(cpu[choice])["median"]
        row["cpu_ms_per_step"] = row["cpu_ms_per_chunk"] / row["n_action_steps"]
    demos = info["total_episodes"]
    write_result(args.out, {"task": args.task, "demos": demos, "image": [h, w], "threads": args.threads,
                            "rounds": args.rounds, "policies": rows})  # fmt: skip
    for choice, row in rows.items():
        print(f"{choice}: {row['ms_per_chunk']:.1f} ms per chunk (CPU {row['cpu_ms_per_chunk']:.1f}), "
              f"{row['ms_per_step']:.1f} ms per step (CPU {row['cpu_ms_per_step']:.1f}) "
              f"({row['params'] / 1e6:.2f} M parameters, trained: {row['trained']}, psr {row['psr']})")  # fmt: skip


if __name__ == "__main__":
    main()
