"""Evaluation benchmark: the harness check and the harness's cost.

For one task: generation trials 0..N-1 (the stage's seeds, in a scratch artifacts root after its
scripted source demo and annotation, or those already under ``--artifacts-root``), then per
episode, interleaved so both run under the same load: the evaluation harness rolls out the
``replay`` policy for episode i (the task horizon, no videos: what ``evaluate`` does), and,
for an accepted trial, the bare controller replays the same recorded actions from the same
initial state (benchmarks/generate.py's ``BareController``: the facade alone, no
observations, recording or success checks; raw ``mj_step`` on its controls gives physics
throughput).

- ``replay_psr`` must equal ``generation_success`` (trials 0..N-1 accepted / N).
- ``rollout_rtf``: simulated s per wall s of the rollouts, policy inference and rendering
  excluded (the replay policy renders nothing); target >= 0.7 x ``bare_rtf``. Each rollout and
  the bare replay right after it are one pair (benchmarks/paired.py): ``rtf_ratio_paired`` is
  the median of the per-pair ratios (wall time; ``_cpu``: process CPU time).
Writes benchmarks/results/evaluate.json.

    python benchmarks/evaluate.py [--task box_lift] [--episodes 10] [--artifacts-root DIR]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a plain script from anywhere

from tqdm import tqdm  # noqa: E402

from benchmarks.generate import BareController, load  # noqa: E402
from benchmarks.paired import summarize_pairs  # noqa: E402
from benchmarks.report import write_result  # noqa: E402
from pipeline.artifacts.paths import ArtifactPaths, EvaluatePaths  # noqa: E402
from pipeline.config.compose import compose  # noqa: E402
from pipeline.config.validate import validate  # noqa: E402
from pipeline.evaluate.harness import Harness  # noqa: E402
from pipeline.generate.run import load_results, prepare_trials_dir, run_trials, trial_mcap  # noqa: E402
from pipeline.generate.runner import build_runner  # noqa: E402
from pipeline.skills.annotate import annotate_source  # noqa: E402
from pipeline.sources.demo import record_source_demo  # noqa: E402


def _config(task: str, profile: str, episodes: int, root: Path):
    overrides = [f"task={task}", f"profile={profile}", f"artifacts_root={root}", "evaluate.policy=replay",
                 f"evaluate.episodes={episodes}", "evaluate.video.count=0"]  # fmt: skip
    cfg, choices = compose(overrides, return_choices=True)
    return validate(cfg, "conf/", choices=choices, overrides=overrides)


def ensure_trials(task: str, profile: str, episodes: int, root: Path) -> dict:
    """Trials 0..episodes-1 under ``root`` (generated when absent); their results."""
    paths = ArtifactPaths(root, task)
    have = load_results(paths.generate_demos.trials) if paths.generate_demos.trials.exists() else {}
    if all(i in have for i in range(episodes)):
        return have
    cfg = load(task, profile, episodes)
    if not paths.annotate_skills.skills.exists():
        record_source_demo(cfg, paths)
        annotate_source(cfg, paths)
    prepare_trials_dir(paths.generate_demos.trials, "benchmark")

    def make():
        return build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))

    return run_trials(make, paths.generate_demos.trials, cfg.generate_demos)


def bench(task: str, profile: str, episodes: int, root: Path) -> dict:
    trials = ensure_trials(task, profile, episodes, root)
    cfg = _config(task, profile, episodes, root)
    paths = ArtifactPaths(root, task)
    harness = Harness(cfg, paths)
    bare = BareController(load(task, profile, episodes))
    with tempfile.TemporaryDirectory(prefix="hoiforge-eval-") as tmp:
        out = EvaluatePaths(Path(tmp))
        out.episodes.mkdir(parents=True)
        rows, wall0 = [], time.perf_counter()
        pairs: dict[str, list[float]] = {"roll": [], "bare": [], "roll_cpu": [], "bare_cpu": []}
        for i in tqdm(range(episodes), desc=f"benchmark evaluate {task}", unit="ep"):
            c0 = time.process_time()
            r = harness.run(i, out, video=False)
            cpu = time.process_time() - c0 - r.policy_s
            rows.append(r)
            if trials[i].accepted:  # one pair: this rollout and the bare replay of its actions
                sim, bare_wall, bare_cpu = bare.replay(trial_mcap(paths.generate_demos.trials, i))
                pairs["roll"].append(r.sim_s / (r.wall_s - r.policy_s - r.render_s))
                pairs["roll_cpu"].append(r.sim_s / cpu)
                pairs["bare"].append(sim / bare_wall)
                pairs["bare_cpu"].append(sim / bare_cpu)
        wall = time.perf_counter() - wall0
    paired = summarize_pairs(pairs["roll"], pairs["bare"], pairs["roll_cpu"], pairs["bare_cpu"])
    base = bare.summary()
    sim_s = sum(r.sim_s for r in rows)
    loop_s = sum(r.wall_s - r.policy_s - r.render_s for r in rows)
    rollout_rtf = sim_s / loop_s
    accepted = [trials[i].accepted for i in range(episodes)]
    return {
        "task": task,
        "episodes": episodes,
        "replay_psr": sum(r.success for r in rows) / episodes,
        "replay_psr_final": sum(r.success_final for r in rows) / episodes,
        "generation_success": sum(accepted) / episodes,
        "per_episode_match": all(r.success == a for r, a in zip(rows, accepted, strict=True)),
        "mismatched_episodes": [r.episode_ix for r, a in zip(rows, accepted, strict=True) if r.success != a],
        "rollout_rtf": rollout_rtf,
        "bare_rtf": base["rtf"],
        "raw_rtf": base["raw_rtf"],
        "rtf_ratio": rollout_rtf / base["rtf"] if base["rtf"] else None,
        # per episode: the rollout's real-time factor / its bare replay's (median, IQR, pairs)
        "rtf_ratio_paired": paired["ratio"],
        "rtf_ratio_paired_iqr": paired["ratio_iqr"],
        "rtf_ratio_paired_cpu": paired.get("ratio_cpu"),
        "pairs": paired["blocks"],
        "rollout_physics_share": sum(r.physics_wall_s for r in rows) / loop_s,
        "policy_s_per_step": sum(r.policy_s for r in rows) / max(1, sum(r.steps for r in rows)),
        "rollout_sim_s": sim_s,
        "rollout_wall_s": sum(r.wall_s for r in rows),
        "wall_s_total": wall,
        "bare_controller": base,
        "targets": {"replay_psr": "== generation_success", "rtf_ratio": 0.7},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="box_lift")
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--profile", default="default")
    ap.add_argument("--artifacts-root", default=None, help="reuse the generation trials under this root")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "evaluate.json"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="hoiforge-bench-") as tmp:
        root = Path(args.artifacts_root) if args.artifacts_root else Path(tmp)
        r = bench(args.task, args.profile, args.episodes, root)
    print(f"{args.task}: replay PSR {r['replay_psr']:.0%} vs generation success {r['generation_success']:.0%} "
          f"(per episode {'equal' if r['per_episode_match'] else r['mismatched_episodes']}); rollout RTF "
          f"{r['rollout_rtf']:.2f} vs bare controller {r['bare_rtf']:.2f} (ratio {r['rtf_ratio']:.2f}, paired median "
          f"{r['rtf_ratio_paired']:.2f}, CPU {r['rtf_ratio_paired_cpu']:.2f}), "
          f"raw physics {r['raw_rtf']:.1f}")  # fmt: skip
    path = write_result(args.out, {"benchmark": "evaluate", "profile": args.profile, **r})
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
