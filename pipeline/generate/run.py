"""Generation at scale: trials in index order over worker processes, one result file per
trial (resumable: a killed run continues where it stopped, nothing lost or duplicated), and
the merge that keeps the first ``num_demos`` accepted trials in trial-index order.

Trial files live in ``trials/``: ``trial_NNNNNN.mcap`` (the recorded episode; rejected ones
only with ``keep_rejected``) is written before ``trial_NNNNNN.json`` (the result), both
atomically, so a result file always has its episode. ``trials/config.json`` records a digest
of everything that shapes a trial; a different digest starts over.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import multiprocessing as mp
import time
from pathlib import Path

from omegaconf import OmegaConf
from tqdm import tqdm

from pipeline.artifacts.atomic import remove_path, write_json_atomic
from pipeline.generate.config import shaping_settings
from pipeline.generate.seeds import shard_trials
from pipeline.generate.trial import TrialResult, TrialRunner
from pipeline.sim.scene import build_scene

_WORKER: dict = {}


def config_digest(parts: dict) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:16]


def trial_digest(cfg, skills: Path) -> str:
    """The digest of everything that shapes a trial: the shaping settings, the task, robot, sim
    and control config, the skill annotation (``skills``, its file) and the compiled model."""
    full = OmegaConf.to_container(OmegaConf.structured(cfg))
    model_hash = build_scene(cfg.robot, cfg.task, cfg.sim).model_hash
    skills_hash = hashlib.sha256(Path(skills).read_bytes()).hexdigest()
    return config_digest({"generate": shaping_settings(cfg.generate_demos),
                          **{k: full[k] for k in ("task", "robot", "sim", "control")},
                          "skills": skills_hash, "model": model_hash})  # fmt: skip


def prepare_trials_dir(trials: Path, digest: str) -> None:
    """Keep finished trials only if they were made with the same settings."""
    marker = trials / "config.json"
    if trials.exists() and (not marker.exists() or json.loads(marker.read_text()).get("digest") != digest):
        remove_path(trials)
    trials.mkdir(parents=True, exist_ok=True)
    for stale in trials.glob(".*.tmp-*"):  # left by a killed run
        remove_path(stale)
    if not marker.exists():
        write_json_atomic(marker, {"digest": digest})


def trial_json(trials: Path, i: int) -> Path:
    return trials / f"trial_{i:06d}.json"


def trial_mcap(trials: Path, i: int) -> Path:
    return trials / f"trial_{i:06d}.mcap"


def load_results(trials: Path) -> dict[int, TrialResult]:
    out = {}
    for p in sorted(trials.glob("trial_*.json")):
        d = json.loads(p.read_text())
        out[d["trial"]] = TrialResult(**d)
    return out


def run_one(runner: TrialRunner, trials: Path, i: int, keep_rejected: bool) -> TrialResult:
    """Run trial ``i`` into ``trials`` (its MCAP, deleted if rejected and not kept, and its result
    file); the result carries its wall and physics seconds."""
    t0 = time.perf_counter()
    physics0 = runner.env.physics_wall_s
    result = runner.run(i, trial_mcap(trials, i))  # the episode writer is atomic itself
    if not (result.accepted or keep_rejected):
        trial_mcap(trials, i).unlink()
    result.physics_wall_s = runner.env.physics_wall_s - physics0
    d = dataclasses.asdict(result) | {"wall_s": time.perf_counter() - t0}
    write_json_atomic(trial_json(trials, i), d)
    return result


def _init_worker(make_runner, trials: str, keep_rejected: bool) -> None:
    _WORKER.update(runner=make_runner(), trials=Path(trials), keep=keep_rejected)


def _worker_trial(i: int) -> TrialResult:
    return run_one(_WORKER["runner"], _WORKER["trials"], i, _WORKER["keep"])


def run_trials(make_runner, trials: Path, gen, log=print) -> dict[int, TrialResult]:
    """Run this shard's trials in index order until ``num_demos`` are accepted (or
    ``max_trials`` are spent). Finished trials (result files) are skipped.

    ``make_runner`` builds a ``TrialRunner`` (called once per worker process).
    """
    todo = shard_trials(gen.max_trials, gen.shard, gen.num_shards)
    done = load_results(trials)
    accepted = sum(1 for i in todo if i in done and done[i].accepted)
    pending = [i for i in todo if i not in done]
    bar = tqdm(total=gen.num_demos, initial=min(accepted, gen.num_demos), unit="demo",
               desc=f"generate shard {gen.shard}/{gen.num_shards}")  # fmt: skip

    def enough() -> bool:
        return accepted >= gen.num_demos

    def seen(r: TrialResult) -> None:
        nonlocal accepted
        done[r.trial] = r
        if r.accepted:
            accepted += 1
            bar.update(1)
        bar.set_postfix(accepted=accepted, attempted=len([i for i in todo if i in done]))

    if not enough() and pending:
        if gen.num_workers <= 1:
            runner = make_runner()
            for i in pending:
                seen(run_one(runner, trials, i, gen.keep_rejected))
                if enough():
                    break
        else:
            ctx = mp.get_context("spawn")
            with ctx.Pool(gen.num_workers, _init_worker, (make_runner, str(trials), gen.keep_rejected)) as pool:
                for r in pool.imap(_worker_trial, pending, chunksize=1):
                    seen(r)
                    if enough():
                        pool.terminate()
                        break
    bar.close()
    if not enough():
        log(f"generate: only {accepted} of {gen.num_demos} demos accepted in {gen.max_trials} trials")
    return load_results(trials)


def select_accepted(results: dict[int, TrialResult], num_demos: int) -> tuple[list[int], list[int]]:
    """(the first ``num_demos`` accepted trials, every trial up to the last of them)."""
    order = sorted(results)
    chosen = [i for i in order if results[i].accepted][:num_demos]
    last = chosen[-1] if len(chosen) == num_demos else order[-1] if order else -1
    return chosen, [i for i in order if i <= last]
