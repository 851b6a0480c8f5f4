"""Evaluation at scale: episodes over worker processes (each builds its own harness; an
episode depends only on its index, so any split gives the same rollouts), written into one
folder that appears whole (``eval_info.json``, ``metrics.json``, ``episodes/``, ``videos/``)."""

from __future__ import annotations

import dataclasses
import math
import multiprocessing as mp
import time
from collections import Counter
from pathlib import Path

from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path, write_json_atomic, write_text_atomic
from pipeline.artifacts.paths import ArtifactPaths, EvaluatePaths
from pipeline.errors import ConfigError
from pipeline.evaluate.harness import REASONS, EpisodeResult, Harness
from pipeline.evaluate.policies import EXECUTION_MODES

_WORKER: dict = {}


def check_config(cfg) -> None:
    """The evaluation settings that no rollout could recover from, before any work."""
    ev = cfg.evaluate
    if ev.episodes < 1:
        raise ConfigError(f"evaluate.episodes: {ev.episodes}, at least 1 episode is needed")
    if ev.first_episode < 0:
        raise ConfigError(f"evaluate.first_episode: {ev.first_episode} is negative")
    if ev.num_workers < 1:
        raise ConfigError(f"evaluate.num_workers: {ev.num_workers}, at least 1")
    if ev.horizon_s is not None and not ev.horizon_s > 0:
        raise ConfigError(f"evaluate.horizon_s: {ev.horizon_s}, must be positive (or null: the task's)")
    if ev.video.count < 0:
        raise ConfigError(f"evaluate.video.count: {ev.video.count} is negative")
    unknown = [c for c in ev.video.cameras if c not in cfg.robot.cameras]
    if unknown:
        raise ConfigError(f"evaluate.video.cameras: {unknown[0]} is not one of {sorted(cfg.robot.cameras)}")
    if ev.video.width % 2 or ev.video.height % 2:
        raise ConfigError("evaluate.video: width and height must be even (H.264)")
    if ev.execution.mode not in EXECUTION_MODES:
        raise ConfigError(f"evaluate.execution.mode: '{ev.execution.mode}' is not one of {list(EXECUTION_MODES)}")
    g = ev.execution.grasp_threshold
    if g is not None and not 0.0 < g <= 1.0:
        raise ConfigError(f"evaluate.execution.grasp_threshold: {g}, must be in (0, 1] (or null: as predicted)")
    st = ev.execution.stand_threshold
    if st is not None and st < 0:
        raise ConfigError(f"evaluate.execution.stand_threshold: {st} is negative (null: as predicted)")


def _init_worker(cfg, paths, staging: str) -> None:
    _WORKER.update(harness=Harness(cfg, paths), out=EvaluatePaths(Path(staging)))


def _worker_episode(job: tuple[int, bool]) -> EpisodeResult:
    return _WORKER["harness"].run(job[0], _WORKER["out"], job[1])


def evaluate(cfg, paths: ArtifactPaths, log=print) -> dict:
    """Roll out ``evaluate.policy`` for ``evaluate.episodes`` episodes; returns eval_info."""
    check_config(cfg)
    ev = cfg.evaluate
    harness = Harness(cfg, paths)  # bad inputs (checkpoint, policy type) fail here, before any file
    policy = harness.policy.describe()
    out = paths.evaluate(ev.policy)
    episodes = list(range(ev.first_episode, ev.first_episode + ev.episodes))
    jobs = [(i, k < ev.video.count) for k, i in enumerate(episodes)]
    t0 = time.perf_counter()
    with atomic_path(out.root) as tmp:
        staging = EvaluatePaths(tmp)
        staging.episodes.mkdir(parents=True)
        staging.videos.mkdir()
        bar = tqdm(total=len(jobs), desc=f"evaluate {ev.policy} on {cfg.task.name}", unit="ep")
        results: list[EpisodeResult] = []

        def seen(r: EpisodeResult) -> None:
            results.append(r)
            bar.update(1)
            bar.set_postfix(success=sum(x.success for x in results))

        if ev.num_workers <= 1 or len(jobs) == 1:
            for i, video in jobs:
                seen(harness.run(i, staging, video))
        else:
            del harness  # each worker builds its own
            ctx = mp.get_context("spawn")
            with ctx.Pool(min(ev.num_workers, len(jobs)), _init_worker, (cfg, paths, str(tmp))) as pool:
                for r in pool.imap(_worker_episode, jobs, chunksize=1):
                    seen(r)
        bar.close()
        info = eval_info(cfg, results, time.perf_counter() - t0, policy)
        write_json_atomic(staging.eval_info, info)
        write_json_atomic(staging.metrics, metrics(info))
        rows = ["episode,success,success_final,first_success_t,sum_reward"] + [
            f"{r.episode_ix},{int(r.success)},{int(r.success_final)},"
            f"{'' if r.first_success_t is None else f'{r.first_success_t:.2f}'},{r.sum_reward:g}"
            for r in results
        ]
        write_text_atomic(staging.plots, "\n".join(rows) + "\n")
    log(f"evaluate {ev.policy} on {cfg.task.name}: success {info['psr_ever']:.0%} ever, {info['psr_final']:.0%} "
        f"final over {len(results)} episodes ({dict(info['failures'])}) in {info['eval_s']:.0f} s")  # fmt: skip
    return info


def eval_info(cfg, results: list[EpisodeResult], eval_s: float, policy: dict) -> dict:
    """LeRobot's ``lerobot-eval`` keys (top level and under ``aggregated``), then this harness's."""
    n = len(results)
    per_episode = [dataclasses.asdict(r) for r in results]
    sim_s = sum(r.sim_s for r in results)
    loop_s = sum(r.wall_s - r.policy_s - r.render_s for r in results)
    policy_s = sum(r.policy_s for r in results)
    steps = sum(r.steps for r in results)
    aggregated = {
        "avg_sum_reward": sum(r.sum_reward for r in results) / n,
        "avg_max_reward": sum(r.max_reward for r in results) / n,
        "pc_success": 100.0 * sum(r.success for r in results) / n,
        "eval_s": eval_s,
        "eval_ep_s": eval_s / n,
    }
    failures = Counter(r.reason for r in results if r.reason)
    return {
        **aggregated,
        "aggregated": aggregated,
        "per_episode": per_episode,
        "video_paths": [p for r in results for p in r.video_paths],
        "psr_ever": sum(r.success for r in results) / n,
        "psr_final": sum(r.success_final for r in results) / n,
        "failures": {k: failures.get(k, 0) for k in REASONS},
        "failures_final": dict(Counter(r.reason_final for r in results if r.reason_final)),
        "episodes": n,
        "task": cfg.task.name,
        "policy": policy,
        "horizon_s": cfg.evaluate.horizon_s if cfg.evaluate.horizon_s is not None else cfg.task.horizon_s,
        "sim_s": sim_s,
        "rollout_rtf": sim_s / loop_s if loop_s > 0 else None,
        "policy_s_per_step": policy_s / steps if steps else None,
        "num_workers": cfg.evaluate.num_workers,
    }


def metrics(info: dict) -> dict:
    """``metrics.json`` for ``dvc metrics``: the scalars of eval_info."""
    keep = ("pc_success", "psr_ever", "psr_final", "avg_sum_reward", "avg_max_reward", "episodes", "eval_s",
            "eval_ep_s", "rollout_rtf", "policy_s_per_step", "failures")  # fmt: skip
    out = {k: info[k] for k in keep}
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in out.items()}
