"""Training samples: key-action windows of HOI sequences with their masked-motion condition,
per-task text and geometry conditions, and feature normalization."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from pipeline.hoi.config import Normalization
from pipeline.hoi.keyactions import KeyActionConfig, extract_key_actions
from pipeline.hoi.masks import condition_mask
from pipeline.hoi.representation import HoiSequence
from pipeline.hoi.windows import WindowConfig, pad_keys, training_windows, window_tokens


@dataclass
class TaskContext:
    """The per-task conditions: prompts with their embeddings, and the object's BPS."""

    name: str
    prompts: list[str]
    text: np.ndarray  # [P, text_dim]
    bps: np.ndarray  # [n_basis]


@dataclass
class Sample:
    x: np.ndarray  # [K, C] tokens, canonical frame
    mask: np.ndarray  # [K, C]
    task: str


def key_sequence(seq: HoiSequence, key_cfg: KeyActionConfig, min_keys: int) -> HoiSequence:
    """The key actions of ``seq``: at least ``min_keys`` of them (padded when the sequence is
    shorter)."""
    idx = extract_key_actions(seq, key_cfg, min_keys=min_keys)
    return pad_keys(seq.take(idx), min_keys)


def samples_of(keys: HoiSequence, task: str, win: WindowConfig) -> list[Sample]:
    """One sample per training window of a key sequence (:func:`training_windows`)."""
    out = []
    for w in training_windows(len(keys), win):
        x, _ = window_tokens(keys, w, win.keys)
        out.append(Sample(x.astype(np.float32), condition_mask(w, win.keys, keys.layout, win.waypoint_every), task))
    return out


@dataclass
class Normalizer:
    """Per-channel standardization, with statistics per task (std floored so constant channels
    stay finite). ``per_task``: each task's own, so a task whose motions vary little keeps its
    precision next to one that varies a lot (one shared set made box_lift's variation a small
    part of a scale set by push_button's walks); ``shared``: one set for every task."""

    mean: dict[str, np.ndarray]
    std: dict[str, np.ndarray]

    @classmethod
    def fit(cls, samples: list[Sample], mode: str = "per_task", floor: float = 1e-2) -> Normalizer:
        mode = Normalization(mode)
        tasks = list(dict.fromkeys(s.task for s in samples))

        def stats(xs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
            x = np.concatenate(xs, axis=0)
            return x.mean(axis=0).astype(np.float32), np.maximum(x.std(axis=0), floor).astype(np.float32)

        if mode == "shared":
            shared = stats([s.x for s in samples])
            fitted = dict.fromkeys(tasks, shared)
        else:
            fitted = {t: stats([s.x for s in samples if s.task == t]) for t in tasks}
        return cls({t: m for t, (m, _) in fitted.items()}, {t: sd for t, (_, sd) in fitted.items()})

    def norm(self, x, task: str):
        return (x - self.mean[task]) / self.std[task]

    def denorm(self, x, task: str):
        return x * self.std[task] + self.mean[task]

    def state(self) -> dict:
        return {"mean": {t: torch.as_tensor(v) for t, v in self.mean.items()},
                "std": {t: torch.as_tensor(v) for t, v in self.std.items()}}  # fmt: skip

    @classmethod
    def from_state(cls, state: dict) -> Normalizer:
        return cls({t: v.numpy() for t, v in state["mean"].items()}, {t: v.numpy() for t, v in state["std"].items()})


def make_batch(
    samples: list[Sample],
    contexts: dict[str, TaskContext],
    normalizer: Normalizer,
    rng: np.random.Generator,
) -> dict[str, torch.Tensor]:
    """Tensors for :meth:`~pipeline.hoi.diffusion.Diffusion.loss` (a random prompt per sample)."""
    x = np.stack([normalizer.norm(s.x, s.task) for s in samples])
    mask = np.stack([s.mask for s in samples])
    text = np.stack([contexts[s.task].text[rng.integers(len(contexts[s.task].prompts))] for s in samples])
    bps = np.stack([contexts[s.task].bps for s in samples])
    as_t = lambda a: torch.as_tensor(np.asarray(a, dtype=np.float32))  # noqa: E731
    return {"x": as_t(x), "cond": as_t(x * mask), "mask": as_t(mask), "text": as_t(text), "bps": as_t(bps)}
