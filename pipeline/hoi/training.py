"""Training loop of the key-action DiT: L1 x0 loss, AdamW, an exponential moving average of
the weights (the model that samples), DVCLive curves, atomic checkpoints every
``checkpoint_every`` steps, and resume from the last checkpoint when the run's fingerprint
(config + data) matches."""

from __future__ import annotations

import copy
import hashlib
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from pipeline.artifacts.atomic import atomic_path
from pipeline.artifacts.live import open_live
from pipeline.hoi.config import LrSchedule, TrainConfig
from pipeline.hoi.dataset import Sample, make_batch
from pipeline.hoi.generator import HoiGenerator

__all__ = ["TrainConfig", "TrainResult", "train"]


@dataclass
class TrainResult:
    steps: int
    resumed_from: int  # step the run resumed at (0: fresh)
    losses: list[tuple[int, float]] = field(default_factory=list)  # (step, loss) logged
    wall_s: float = 0.0  # this run's training time
    total_wall_s: float = 0.0  # the checkpoint's: this run's plus the runs it resumed


def fingerprint(*parts) -> str:
    """A stable hash of JSON-able config and data descriptions."""
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:16]


def save_checkpoint(
    path: Path,
    gen: HoiGenerator,
    opt,
    step: int,
    fp: str,
    rng: np.random.Generator,
    ema: torch.nn.Module | None = None,
    wall_s: float = 0.0,
) -> None:
    """``generator`` holds the weights that sample (the EMA ones when ``ema``); ``trained`` the
    optimizer's own, which a resumed run continues from; ``wall_s`` the training time of its
    ``step`` steps."""
    state = {"generator": gen.state(), "optimizer": opt.state_dict(), "step": step, "fingerprint": fp,
             "torch_rng": torch.get_rng_state(), "numpy_rng": rng.bit_generator.state, "wall_s": wall_s}  # fmt: skip
    if ema is not None:
        state["trained"] = state["generator"]["model"]
        state["generator"]["model"] = ema.state_dict()
    with atomic_path(path) as tmp:
        torch.save(state, tmp)


@torch.no_grad()
def _ema_update(ema: torch.nn.Module, model: torch.nn.Module, decay: float, step: int) -> None:
    d = min(decay, (1.0 + step) / (10.0 + step))
    for e, p in zip(ema.parameters(), model.parameters(), strict=True):
        e.lerp_(p, 1.0 - d)


def lr_at(step: int, cfg: TrainConfig) -> float:
    """Learning rate of optimizer step ``step`` (1-based) under ``cfg.lr_schedule``."""
    if LrSchedule(cfg.lr_schedule) == LrSchedule.constant:
        return cfg.lr
    if step <= cfg.warmup_steps:
        return cfg.lr * step / max(cfg.warmup_steps, 1)
    u = min(1.0, (step - cfg.warmup_steps) / max(cfg.steps - cfg.warmup_steps, 1))
    return cfg.lr * (cfg.min_lr_ratio + (1.0 - cfg.min_lr_ratio) * 0.5 * (1.0 + math.cos(math.pi * u)))


def load_checkpoint(path: Path) -> dict:
    return torch.load(path, map_location="cpu", weights_only=False)


def train(
    gen: HoiGenerator,
    samples: list[Sample],
    cfg: TrainConfig,
    checkpoint: Path,
    live_dir: Path | None,
    seed: int,
    fp: str,
) -> TrainResult:
    """Train ``gen.model`` on ``samples``; resumes from ``checkpoint`` when allowed."""
    lr_at(1, cfg)  # an unknown schedule fails before any work
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    opt = torch.optim.AdamW(gen.model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    start, before_s = 0, 0.0
    ema = copy.deepcopy(gen.model) if cfg.ema_decay > 0 else None
    if cfg.resume and checkpoint.exists():
        state = load_checkpoint(checkpoint)
        if state.get("fingerprint") == fp:
            gen.model.load_state_dict(state.get("trained", state["generator"]["model"]))
            if ema is not None:
                ema.load_state_dict(state["generator"]["model"])
            opt.load_state_dict(state["optimizer"])
            start, before_s = int(state["step"]), float(state.get("wall_s", 0.0))
            torch.set_rng_state(state["torch_rng"])
            rng.bit_generator.state = state["numpy_rng"]
    live = open_live(live_dir, resume=start > 0)
    result = TrainResult(steps=start, resumed_from=start)
    t0 = time.perf_counter()
    gen.model.train()
    # Steps, the last logged loss and the ETA on stderr (tqdm: a bar on a terminal, lines in a log).
    bar = tqdm(total=cfg.steps, initial=start, desc="train_dit", unit="step", mininterval=5.0,
               disable=start >= cfg.steps)  # fmt: skip
    for step in range(start + 1, cfg.steps + 1):
        idx = rng.integers(len(samples), size=cfg.batch_size)
        batch = make_batch([samples[i] for i in idx], gen.contexts, gen.normalizer, rng)
        loss = gen.diffusion.loss(gen.model, batch, max_fraction=cfg.noise_max_fraction)
        for group in opt.param_groups:
            group["lr"] = lr_at(step, cfg)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if cfg.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(gen.model.parameters(), cfg.grad_clip)
        opt.step()
        if ema is not None:
            _ema_update(ema, gen.model, cfg.ema_decay, step)
        if step % cfg.log_every == 0 or step == cfg.steps:
            result.losses.append((step, loss.item()))
            bar.set_postfix(loss=f"{loss.item():.4f}", refresh=False)
            if live is not None:
                live.step = step
                live.log_metric("train/loss", loss.item())
                live.next_step()
        if step % cfg.checkpoint_every == 0 or step == cfg.steps:
            save_checkpoint(checkpoint, gen, opt, step, fp, rng, ema, before_s + time.perf_counter() - t0)
        result.steps = step
        bar.update(1)
    bar.close()
    if start >= cfg.steps and not checkpoint.exists():
        save_checkpoint(checkpoint, gen, opt, start, fp, rng, ema, before_s)
    if live is not None:
        live.end()
    result.wall_s = time.perf_counter() - t0
    result.total_wall_s = before_s + result.wall_s
    if ema is not None:  # the generator samples with the averaged weights
        gen.model.load_state_dict(ema.state_dict())
    gen.model.eval()
    return result
