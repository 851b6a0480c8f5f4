"""Training samples: key-action windows of HOI sequences with their masked-motion condition,
per-task text and geometry conditions, and feature normalization."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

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
    """Per-channel standardization (std floored so constant channels stay finite)."""

    mean: np.ndarray
    std: np.ndarray

    @classmethod
    def fit(cls, samples: list[Sample], floor: float = 1e-2) -> Normalizer:
        x = np.concatenate([s.x for s in samples], axis=0)
        return cls(x.mean(axis=0).astype(np.float32), np.maximum(x.std(axis=0), floor).astype(np.float32))

    def norm(self, x):
        return (x - self.mean) / self.std

    def denorm(self, x):
        return x * self.std + self.mean

    def state(self) -> dict:
        return {"mean": torch.as_tensor(self.mean), "std": torch.as_tensor(self.std)}

    @classmethod
    def from_state(cls, state: dict) -> Normalizer:
        return cls(state["mean"].numpy(), state["std"].numpy())


def make_batch(
    samples: list[Sample],
    contexts: dict[str, TaskContext],
    normalizer: Normalizer,
    rng: np.random.Generator,
) -> dict[str, torch.Tensor]:
    """Tensors for :meth:`~pipeline.hoi.diffusion.Diffusion.loss` (a random prompt per sample)."""
    x = np.stack([normalizer.norm(s.x) for s in samples])
    mask = np.stack([s.mask for s in samples])
    text = np.stack([contexts[s.task].text[rng.integers(len(contexts[s.task].prompts))] for s in samples])
    bps = np.stack([contexts[s.task].bps for s in samples])
    as_t = lambda a: torch.as_tensor(np.asarray(a, dtype=np.float32))  # noqa: E731
    return {"x": as_t(x), "cond": as_t(x * mask), "mask": as_t(mask), "text": as_t(text), "bps": as_t(bps)}
