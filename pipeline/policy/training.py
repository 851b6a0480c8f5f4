"""The training loop every policy type shares (what ``lerobot-train`` does per step: the
policy's optimizer and scheduler presets, preprocessor, ``forward`` -> loss, gradient clipping),
plus a resumable training state: ``training_state.pt`` holds the weights, optimizer, scheduler,
torch and numpy RNG states and the step, written atomically every ``checkpoint_every`` steps.
A run killed at any point resumes from the last one and ends with the same weights as an
uninterrupted run (tests/pipeline/policy/test_training.py kills one to check)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.live import open_live
from pipeline.errors import HoiforgeError
from pipeline.policy.data import BatchSampler


@dataclass
class TrainSettings:
    steps: int
    batch_size: int
    log_every: int
    checkpoint_every: int
    val_batches: int
    resume: bool


@dataclass
class TrainResult:
    steps: int
    resumed_from: int
    losses: list[tuple[int, float]] = field(default_factory=list)
    val: list[tuple[int, float]] = field(default_factory=list)
    best_step: int | None = None
    best_val: float | None = None
    wall_s: float = 0.0


def make_optimizer(policy, steps: int):
    """The policy's own presets, as ``lerobot-train --policy.use_policy_training_preset`` builds them."""
    opt_cfg = policy.config.get_optimizer_preset()
    opt = opt_cfg.build(policy.get_optim_params())
    sched_cfg = policy.config.get_scheduler_preset()
    sched = sched_cfg.build(opt, steps) if sched_cfg is not None else None
    return opt, sched, opt_cfg.grad_clip_norm


def _state(policy, opt, sched, step, rng, fp, best) -> dict:
    return {"model": policy.state_dict(), "optimizer": opt.state_dict(),
            "scheduler": sched.state_dict() if sched is not None else None, "step": step,
            "torch_rng": torch.get_rng_state(), "numpy_rng": rng.bit_generator.state, "fingerprint": fp,
            "best": best}  # fmt: skip


def save_state(path: Path, state: dict) -> None:
    with atomic_path(path) as tmp:
        torch.save(state, tmp)


def val_loss(policy, pre, sampler: BatchSampler | None, batches: int, batch_size: int, seed: int) -> float | None:
    """Mean training objective on held-out episodes: fixed frames and noise (its own RNG streams,
    so evaluating does not change what training draws next). In training mode: ACT's loss needs
    its VAE encoder, which runs in training mode only."""
    if sampler is None or batches <= 0:
        return None
    rng = np.random.default_rng(seed)
    losses = []
    with torch.random.fork_rng(), torch.no_grad():
        torch.manual_seed(seed)
        for _ in range(batches):
            loss, _ = policy.forward(pre(sampler.sample(rng, batch_size)))
            losses.append(float(loss))
    return float(np.mean(losses))


def train(policy, pre, sampler: BatchSampler, val_sampler: BatchSampler | None, s: TrainSettings,
          state_path: Path, live_dir: Path | None, seed: int, fp: str, on_best=None) -> TrainResult:  # fmt: skip
    """Train ``policy`` for ``s.steps`` optimizer steps (resuming from ``state_path``).

    ``on_best(step)`` is called whenever the held-out loss improves (to save that model).

    Raises:
        HoiforgeError: ``state_path`` holds a run of another config or dataset.
    """
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    opt, sched, clip = make_optimizer(policy, s.steps)
    start, best = 0, {"step": None, "val": None}
    if s.resume and state_path.exists():
        state = torch.load(state_path, map_location="cpu", weights_only=False)
        if state.get("fingerprint") != fp:
            raise HoiforgeError(f"{state_path}: training state of another config or dataset "
                                f"(fingerprint {state.get('fingerprint')}, this run {fp}); delete it or set "
                                "train_policy.train.resume=false")  # fmt: skip
        policy.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        if sched is not None and state["scheduler"] is not None:
            sched.load_state_dict(state["scheduler"])
        torch.set_rng_state(state["torch_rng"])
        rng.bit_generator.state = state["numpy_rng"]
        start, best = int(state["step"]), state["best"]
    live = open_live(live_dir, resume=start > 0)
    result = TrainResult(steps=start, resumed_from=start, best_step=best["step"], best_val=best["val"])
    t0 = time.perf_counter()
    policy.train()
    bar = tqdm(range(start + 1, s.steps + 1), initial=start, total=s.steps, desc=f"train {policy.config.type}",
               unit="step")  # fmt: skip
    for step in bar:
        loss, _ = policy.forward(pre(sampler.sample(rng, s.batch_size)))
        if not math.isfinite(loss.item()):
            raise HoiforgeError(f"train_policy: loss is {loss.item()} at step {step}")
        loss.backward()
        if clip and clip > 0:
            torch.nn.utils.clip_grad_norm_(policy.parameters(), clip)
        opt.step()
        opt.zero_grad(set_to_none=True)
        if sched is not None:
            sched.step()
        if step % s.log_every == 0 or step == s.steps:
            result.losses.append((step, loss.item()))
            bar.set_postfix(loss=f"{loss.item():.4f}")
            if live is not None:
                live.step = step
                live.log_metric("train/loss", loss.item())
                live.log_metric("train/lr", opt.param_groups[0]["lr"])
        if step % s.checkpoint_every == 0 or step == s.steps:
            v = val_loss(policy, pre, val_sampler, s.val_batches, s.batch_size, seed + 1)
            if v is not None:
                result.val.append((step, v))
                if live is not None:
                    live.step = step
                    live.log_metric("val/loss", v)
                if best["val"] is None or v < best["val"]:
                    best = {"step": step, "val": v}
                    if on_best is not None:
                        on_best(step)
            save_state(state_path, _state(policy, opt, sched, step, rng, fp, best))
        if live is not None and (step % s.log_every == 0 or step % s.checkpoint_every == 0 or step == s.steps):
            live.next_step()
        result.steps = step
    bar.close()
    if live is not None:
        live.end()
    result.best_step, result.best_val = best["step"], best["val"]
    result.wall_s = time.perf_counter() - t0
    policy.eval()
    return result
